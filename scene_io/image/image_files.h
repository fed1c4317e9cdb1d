// Image files through OpenImageIO. Writing is atomic: the image goes to a temporary file next to
// <path> and is renamed over it only after a complete, successful write (a failed render never
// damages a good file; scene_io/image/output_files.h).
#pragma once
#include <string>

#include "hydra_core/base/error.h"
#include "hydra_core/film/image.h"

namespace hf {

// By extension: .exr (linear float, all channels, names/attributes kept), .png/.jpg/.bmp
// (first 3 channels, sRGB-encoded or gamma 'gamma' if > 0, clamped to [0,1], 8 bit).
// Atomic (one file of scene_io/image/output_files.h; write several files together with OutputFiles).
void writeImage(const std::string& path, const Image& img, float gamma = 0);
// The same written directly to `file` (not atomically), in the format of `path`'s extension,
// errors named after `path`: what OutputFiles uses for its temporary files.
void writeImageFile(const std::string& file, const std::string& path, const Image& img, float gamma = 0);
Image readImage(const std::string& path);  // float, linear as stored (EXR), decoded (PNG: sRGB -> linear)

// A folder is not an image: fails "loc: path: is a folder, not an image file".
void checkImageFile(const std::string& path, const SourceLoc& loc = {});
// Third-party decoders (libpng, libjpeg) print their own diagnostics on stderr, which OpenImageIO
// also returns through geterror(). While a QuietStderr lives, fd 2 goes to /dev/null, so that a
// damaged image is reported once, in hydra-fourier's own located message (the readers hold one
// around their OpenImageIO calls; they run on one thread). oneLine() joins a multi-line library
// message with "; ".
class QuietStderr {
 public:
  QuietStderr();
  ~QuietStderr();
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  int saved_ = -1;
};
std::string oneLine(std::string s);

}  // namespace hf
