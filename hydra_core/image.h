// Float images and output. Writing is atomic: the image goes to a temporary file next to <path> and
// is renamed over it only after a complete, successful write (a failed render never damages a good
// file; hydra_core/output_files.h).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "error.h"
#include "math.h"

namespace hf {

struct Image {
  int width = 0, height = 0, channels = 0;
  std::vector<float> data;  // row-major, interleaved channels, row 0 at the top
  std::vector<std::string> channelNames;  // optional (EXR), e.g. {"R","G","B"} or {"c0",...}
  std::vector<std::pair<std::string, std::string>> attributes;  // optional EXR header strings
  Image() = default;
  Image(int w, int h, int c) : width(w), height(h), channels(c), data(size_t(w) * h * c, 0.0f) {}
  float* at(int x, int y) { return &data[(size_t(y) * width + x) * channels]; }
  const float* at(int x, int y) const { return &data[(size_t(y) * width + x) * channels]; }
};

// By extension: .exr (linear float, all channels, names/attributes kept), .png/.jpg/.bmp
// (first 3 channels, sRGB-encoded or gamma 'gamma' if > 0, clamped to [0,1], 8 bit).
// Atomic (one file of hydra_core/output_files.h; write several files together with OutputFiles).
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
