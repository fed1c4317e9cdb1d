// Every input a fuzzer found (tests/data/fuzz_regressions/<target>/, scripts/fuzz.sh) is replayed
// through the same reader entry as the fuzz target (fuzz/fuzz_entries.h): it must be handled (accepted,
// or rejected with one located hf::Error line), never crash or throw anything else. An input may
// carry "<file>.expect": the substring its error message must contain ("ACCEPTED" if it must load).
// The entries themselves are checked on the shipped files (accepted) and on garbage (rejected).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <set>
#include <sstream>

#include "fuzz/fuzz_entries.h"

namespace fs = std::filesystem;

namespace {

const fs::path kRegressions = fs::path(HF_SOURCE_DIR) / "tests" / "data" / "fuzz_regressions";

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  return s;
}

// Runs one input; returns a description of what went wrong ("" = handled).
std::string replay(const hf::fuzz::Target& t, const std::string& bytes, hf::fuzz::Outcome* out = nullptr) {
  try {
    hf::fuzz::Outcome o = t.run(bytes);
    if (out) *out = o;
    if (!o.violation.empty()) return "contract violation: " + o.violation;
    return {};
  } catch (const std::exception& e) {
    return std::string("escaped a non-hf::Error exception: ") + e.what();
  } catch (...) {
    return "escaped an unknown exception";
  }
}

}  // namespace

TEST(FuzzRegressions, EveryKeptInputIsHandled) {
  ASSERT_TRUE(fs::is_directory(kRegressions)) << kRegressions;
  int inputs = 0;
  for (const auto& dir : fs::directory_iterator(kRegressions)) {
    if (!dir.is_directory()) continue;
    const hf::fuzz::Target* t = hf::fuzz::findTarget(dir.path().filename().string());
    ASSERT_NE(t, nullptr) << dir.path() << " is not named after a fuzz target (fuzz/fuzz_entries.h)";
    for (const auto& f : fs::directory_iterator(dir.path())) {
      if (!f.is_regular_file() || f.path().extension() == ".expect" || f.path().filename() == "README.md") continue;
      ++inputs;
      SCOPED_TRACE(f.path().string());
      hf::fuzz::Outcome o;
      std::string problem = replay(*t, slurp(f.path()), &o);
      EXPECT_EQ(problem, "");
      std::cout << dir.path().filename().string() << "/" << f.path().filename().string() << ": "
                << (o.accepted ? std::string("accepted") : "rejected: " + o.error) << "\n";
      fs::path expect = f.path();
      expect += ".expect";
      if (problem.empty() && fs::exists(expect)) {
        const std::string want = trimmed(slurp(expect));
        if (want == "ACCEPTED") {
          EXPECT_TRUE(o.accepted) << o.error;
        } else {
          EXPECT_FALSE(o.accepted) << "expected an error containing '" << want << "'";
          EXPECT_NE(o.error.find(want), std::string::npos) << o.error;
        }
      }
    }
  }
  EXPECT_GT(inputs, 0);
}

// The entries accept what the project ships (so a regression run means something).
TEST(FuzzRegressions, ShippedFilesAreAccepted) {
  hf::setTextureMemoryLog(nullptr);
  const fs::path scenes = fs::path(HF_SOURCE_DIR) / "scenes";
  struct Case {
    const char* target;
    std::string ext;
  };
  std::map<std::string, int> accepted;
  for (const auto& e : fs::recursive_directory_iterator(scenes)) {
    if (!e.is_regular_file() || e.file_size() > (4u << 20)) continue;
    const std::string ext = e.path().extension().string();
    const char* target = ext == ".vsgf" ? "vsgf" : ext == ".spd" ? "spd" : ext == ".image4ub" ? "image4ub" : ext == ".ies" ? "ies"
                         : ext == ".gltf" || ext == ".glb" ? "gltf" : nullptr;
    std::string bytes = slurp(e.path());
    if (ext == ".xml") {
      std::string folder = fs::relative(e.path().parent_path(), scenes).generic_string();
      if (folder == "hydracore3/test_spectral") folder = "hydracore3";  // rendered with -scn_dir scenes/hydracore3
      if (folder == "textures") continue;  // its spectral EXR texture is read from disk only
      bytes = "<!--hf-fuzz-root:" + folder + "-->" + bytes;
      target = "scene_xml";
    }
    if (!target) continue;
    SCOPED_TRACE(e.path().string());
    hf::fuzz::Outcome o;
    ASSERT_EQ(replay(*hf::fuzz::findTarget(target), bytes, &o), "");
    EXPECT_TRUE(o.accepted) << o.error;
    ++accepted[target];
  }
  for (const char* t : {"scene_xml", "vsgf", "spd", "image4ub", "ies", "gltf"}) EXPECT_GT(accepted[t], 0) << t;
  // The glTF test files (with an external buffer and image, and a GLB).
  for (const char* f : {"textured_box.gltf", "embedded.glb", "hierarchy.gltf"}) {
    SCOPED_TRACE(f);
    hf::fuzz::Outcome g;
    ASSERT_EQ(replay(*hf::fuzz::findTarget("gltf"), slurp(fs::path(HF_SOURCE_DIR) / "tests/data/gltf" / f), &g), "");
    EXPECT_TRUE(g.accepted) << g.error;
  }
  // CSV and a coefficient EXR written by the project's own writer.
  hf::fuzz::Outcome o;
  ASSERT_EQ(replay(*hf::fuzz::findTarget("csv"), slurp(fs::path(HF_SOURCE_DIR) / "fuzz/seeds/csv/quoted_named_column.csv"), &o), "");
  EXPECT_TRUE(o.accepted) << o.error;
  hf::fourier::CoeffFramebuffer fb(3, 2, 5);
  const fs::path tmp = fs::temp_directory_path() / ("hf_fuzzreg_" + std::to_string(::getpid()) + ".exr");
  auto written = hf::writeCoefficientOutputs(fb, tmp.string());
  ASSERT_EQ(written.size(), 2u);
  ASSERT_EQ(replay(*hf::fuzz::findTarget("exr_coeffs"), slurp(written[0]), &o), "");
  EXPECT_TRUE(o.accepted) << o.error;
  ASSERT_EQ(replay(*hf::fuzz::findTarget("spectral_exr"), slurp(written[1]), &o), "");
  EXPECT_TRUE(o.accepted) << o.error;
  for (const auto& w : written) fs::remove(w);
}

// Random bytes: every reader rejects them with a located message (and survives).
TEST(FuzzRegressions, GarbageIsRejectedWithALocatedMessage) {
  std::mt19937 rng(12345);
  for (const auto& t : hf::fuzz::targets()) {
    for (int i = 0; i < 20; ++i) {
      std::string bytes(size_t(rng() % 300), '\0');
      for (char& c : bytes) c = char(rng() & 0xff);
      SCOPED_TRACE(std::string(t.name) + " input " + std::to_string(i));
      hf::fuzz::Outcome o;
      ASSERT_EQ(replay(t, bytes, &o), "");
      EXPECT_FALSE(o.accepted);
    }
  }
}

// The contract check itself: an unlocated or multi-line message is a violation.
TEST(FuzzRegressions, ContractRejectsUnlocatedMessages) {
  hf::fuzz::Outcome o;
  o.error = "something is wrong";
  hf::fuzz::detail::checkMessage(o, "file.spd");
  EXPECT_NE(o.violation, "");
  o = {};
  o.error = "file.spd:3: bad number";
  hf::fuzz::detail::checkMessage(o, "file.spd");
  EXPECT_EQ(o.violation, "");
  // A scene's message may name a file the loader read outside the scene folder ("/x.spd:1: ..."),
  // but no other file, and not a prefix of the read one without its ':'.
  o = {};
  o.error = "/x.spd:1: spectrum file has no samples";
  hf::fuzz::detail::checkMessage(o, "<fuzz>/", {"/x.spd"});
  EXPECT_EQ(o.violation, "");
  hf::fuzz::detail::checkMessage(o, "<fuzz>/", {"/y.spd", "/x.sp"});
  EXPECT_NE(o.violation, "");
  o.violation.clear();
  hf::fuzz::detail::checkMessage(o, "<fuzz>/");
  EXPECT_NE(o.violation, "");
  // hf::Error keeps messages on one printable line.
  hf::Error e("a\nb\xff\xc3\xa9");
  EXPECT_EQ(std::string(e.what()), "a\\x0ab\\xff\xc3\xa9");
}
