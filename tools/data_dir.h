// Where the commands find the project's files, never relative to the current directory.
//
// The data/ folder (measured spectra, lamps, the ColorChecker; cv-chart):
//   1. the folder given on the command line (--data DIR);
//   2. the environment variable HF_DATA_DIR;
//   3. <executable's folder>/../share/hydra-fourier/data (an installed layout);
//   4. the data/ folder of the source tree the executable was built from.
// A script of scripts/ (train-fresnel's loss plot): 3 and 4 with scripts/ for data/.
#pragma once
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "hydra_core/base/error.h"

namespace hf {

// The project folder `sub` ("data", "scripts") of an installed layout, then of the source tree.
inline std::vector<std::filesystem::path> projectDirCandidates(const std::string& sub) {
  namespace fs = std::filesystem;
  std::vector<fs::path> dirs;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) dirs.push_back((exe.parent_path() / ".." / "share" / "hydra-fourier" / sub).lexically_normal());
  dirs.push_back(fs::path(HF_SOURCE_DIR) / sub);
  return dirs;
}

inline std::string findDataDir(const std::string& given, const std::string& mustContain) {
  namespace fs = std::filesystem;
  auto ok = [&](const fs::path& d) {
    std::error_code ec;
    return fs::is_regular_file(d / mustContain, ec);
  };
  if (!given.empty()) {
    if (!ok(given)) fail("--data " + given + ": no " + mustContain + " in it (the project's data/ folder is needed)");
    return given;
  }
  std::string tried;
  if (const char* env = std::getenv("HF_DATA_DIR")) {
    if (ok(env)) return env;
    tried += std::string(" HF_DATA_DIR=") + env + ",";
  }
  for (const fs::path& d : projectDirCandidates("data")) {
    if (ok(d)) return d.string();
    tried += " " + d.string() + ",";
  }
  tried.pop_back();
  fail("cannot find the project's data folder (" + mustContain + ") in:" + tried + "; give --data DIR");
}

// The path of scripts/NAME.
inline std::string findScript(const std::string& name) {
  namespace fs = std::filesystem;
  std::string tried;
  for (const fs::path& d : projectDirCandidates("scripts")) {
    std::error_code ec;
    if (fs::is_regular_file(d / name, ec)) return (d / name).string();
    tried += " " + (d / name).string() + ",";
  }
  tried.pop_back();
  fail("cannot find the project's script " + name + " in:" + tried);
}

}  // namespace hf
