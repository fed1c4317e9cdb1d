// A folder of this test process for the files its tests write: <system temp>/<prefix>_<pid>,
// created on first use (the same folder for every call with the same prefix).
#pragma once
#include <unistd.h>

#include <filesystem>
#include <string>

namespace hf::test {

inline std::filesystem::path processTempDir(const std::string& prefix) {
  const std::filesystem::path p = std::filesystem::temp_directory_path() / (prefix + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(p);
  return p;
}

}  // namespace hf::test
