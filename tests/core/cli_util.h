// Helpers for tests that run the hydra-fourier executable as a user would (std::system) in a
// temporary folder of their own (tests/core/test_cli*.cpp).
#pragma once
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace hf::test {

namespace fs = std::filesystem;

inline const std::string kExe = HF_BINARY_DIR "/tools/hydra-fourier";
inline const std::string kSrc = HF_SOURCE_DIR;

struct Result {
  int status = -1;  // exit status
  std::string out, err;
};

inline std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

inline std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kExe)) GTEST_SKIP() << "hydra-fourier is not built (" << kExe << ")";
    dir_ = fs::temp_directory_path() / ("hf_test_cli_" + std::to_string(getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    if (!dir_.empty()) fs::remove_all(dir_, ec);
  }
  // Runs the executable with args (already shell-quoted where needed) in the temporary folder.
  // env: "NAME=value" assignments put before the command ("" for none).
  Result run(const std::string& args, const std::string& env = "") {
    Result r;
    std::string cmd = "cd " + quote(dir_.string()) + " && " + env + (env.empty() ? "" : " ") + quote(kExe) + " " + args + " >" +
                      quote((dir_ / "stdout.txt").string()) + " 2>" + quote((dir_ / "stderr.txt").string());
    int s = std::system(cmd.c_str());
    r.status = WIFEXITED(s) ? WEXITSTATUS(s) : -1;
    r.out = slurp(dir_ / "stdout.txt");
    r.err = slurp(dir_ / "stderr.txt");
    return r;
  }
  // Whether --list-plugins names `name` (an integrator, material, light or command).
  bool hasPlugin(const std::string& name) {
    static std::string listing;
    if (listing.empty()) listing = run("--list-plugins").out;
    return listing.find("\n  " + name + " ") != std::string::npos;
  }
  fs::path dir_;
};

}  // namespace hf::test

#define REQUIRE_PLUGIN(name)                                                                   \
  do {                                                                                         \
    if (!hasPlugin(name)) GTEST_SKIP() << "'" << name << "' is not registered yet (skipping)"; \
  } while (0)
