// Output files written together or not at all: every writer of the program (the render's image and
// its extra outputs, and every sub-command) goes through this class.
//
//   hf::OutputFiles out;
//   out.addImage("a.exr", img);                 // written now, to a temporary file next to a.exr
//   out.addImage("a.coeffs.exr", coeffs);
//   out.commit();                               // renames both over their targets
//
// Each add writes a temporary file "<stem>.tmp-<pid>-<n><ext>" in the target's folder (same file
// system, so that the final rename is atomic); a target that is a directory or cannot be written is
// an error before anything is replaced. commit() replaces the targets one by one, keeping a backup
// of each existing target; if one rename fails, the targets already replaced are restored from their
// backups (or removed if they did not exist) and hf::Error is thrown. On any failure, and when the
// object is destroyed without commit(), every temporary file is removed and every existing target
// is left byte-identical. The temporaries are registered with interrupt.h, so that an immediate exit
// (a second SIGINT) removes them too.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "hydra_core/film/image.h"
#include "hydra_core/film/film_interface.h"
#include "scene_io/image/image_files.h"

namespace hf {

class OutputFiles {
 public:
  OutputFiles() = default;
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;
  ~OutputFiles();  // discards what was not committed

  // An image by the target's extension (see writeImage). Throws hf::Error "path: what is wrong"
  // (after discarding every temporary of this set).
  void addImage(const std::string& path, const Image& img, float gamma = 0);
  // Raw bytes (meshes, text).
  void addBytes(const std::string& path, const std::string& bytes);
  // A file produced by a callback that writes the given temporary path (keeps the target's
  // extension, e.g. for an external plotting program); the callback throws on failure.
  void addWith(const std::string& path, const std::function<void(const std::string& tmp)>& write);

  // Replaces every target; returns their paths as given. Throws hf::Error if one cannot be
  // replaced (then nothing is).
  std::vector<std::string> commit();
  // Removes every temporary (nothing is replaced).
  void discard();
  size_t size() const { return files_.size(); }

 private:
  std::string reserve(const std::string& path);  // checks the target, returns its temporary name
  void abandon();                                // discard after a failure: commit() then fails
  bool failed_ = false;
  struct File {
    std::string target, tmp;
    int slot = -1;  // interrupt.h: an immediate exit (second signal) removes the temporary
  };
  std::vector<File> files_;
};

// A film's extraOutputs() written together (all or none); returns their paths.
std::vector<std::string> writeExtraOutputs(const Film& film, const std::string& outPath,
                                           const ExtraOutputOptions& o = {});

}  // namespace hf
