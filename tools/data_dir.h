// Where the project's data/ folder (measured spectra, lamps, the ColorChecker) is found by the
// commands that need it (cv-chart), never relative to the current directory:
//   1. the folder given on the command line (--data DIR);
//   2. the environment variable HF_DATA_DIR;
//   3. <executable's folder>/../share/hydra-fourier/data (an installed layout);
//   4. the data/ folder of the source tree the executable was built from.
#pragma once
#include <unistd.h>

#include <filesystem>
#include <string>

#include "hydra_core/base/error.h"

namespace hf {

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
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path() / ".." / "share" / "hydra-fourier" / "data";
    if (ok(installed)) return installed.lexically_normal().string();
    tried += " " + installed.lexically_normal().string() + ",";
  }
  const fs::path source = fs::path(HF_SOURCE_DIR) / "data";
  if (ok(source)) return source.string();
  tried += " " + source.string();
  fail("cannot find the project's data folder (" + mustContain + ") in:" + tried + "; give --data DIR");
}

}  // namespace hf
