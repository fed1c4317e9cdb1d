// The command line as a render farm uses it (docs/cli.md "Progressive rendering, interrupts, time limits, checkpoints"
// and "Split renders and merging"): --spp-range parts merge into the unsplit render bit for bit (RGB
// and coefficient framebuffers, also with -channels 1 and 4), `merge` refuses what does not belong
// together and averages renders without exact sums by their sample counts, SIGINT/SIGTERM write a
// uniform partial image (exit 3), a second signal exits at once leaving the earlier file untouched,
// --time-limit and --checkpoint, and the memory estimate refuses a render before allocating.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include "cli_util.h"
#include "hydra_core/film/image.h"
#include "scene_io/image/image_files.h"

extern char** environ;
using namespace hf::test;

namespace {

const std::string* attribute(const hf::Image& img, const std::string& name) {
  for (const auto& kv : img.attributes)
    if (kv.first == name) return &kv.second;
  return nullptr;
}

// The CLI fixture of cli_util.h (temporary folder, run()) plus background renders for the signal tests.
class RenderControlTest : public CliTest {
 protected:
  // Starts the renderer in the background (sh -c 'cd dir && exec hydra-fourier args').
  pid_t start(const std::string& args) {
    const std::string cmd = "cd " + quote(dir_.string()) + " && exec " + quote(kExe) + " " + args + " >" +
                            quote((dir_ / "bg_out.txt").string()) + " 2>" + quote((dir_ / "bg_err.txt").string());
    const char* argv[] = {"/bin/sh", "-c", cmd.c_str(), nullptr};
    pid_t pid = -1;
    if (posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char* const*>(argv), environ) != 0) return -1;
    return pid;
  }
  // Waits for a background render; its exit status (128 + signal if a signal killed it).
  static int finish(pid_t pid) {
    int s = 0;
    waitpid(pid, &s, 0);
    return WIFEXITED(s) ? WEXITSTATUS(s) : 128 + WTERMSIG(s);
  }
  Result exact(const std::string& a, const std::string& b) { return run("compare " + a + " " + b + " --exact"); }
};

const std::string kScene2 = quote(kSrc + "/scenes/fourier/scene2_peaks.xml");

}  // namespace

// RGB films (spectral, rgb, fourier with framebuffer=rgb): three parts with other thread counts
// merge into the unsplit render's pixels bit for bit.
TEST_F(RenderControlTest, SplitRenderMergesIntoTheUnsplitImageBitForBit) {
  struct Case {
    std::string args, tag;
  };
  const std::vector<Case> cases = {
      {"-integrator spectral", "spectral"},
      {"-integrator rgb -channels 1", "rgb_y"},
      {"-in " + kScene2 + " -integrator fourier -D framebuffer=rgb -D coefficients=9 -channels 4", "fourier_rgb"},
  };
  for (const Case& c : cases) {
    const std::string common = c.args + " -width 24 -height 16 -spp 11 --seed 3 --quiet";
    ASSERT_EQ(run(common + " -out full_" + c.tag + ".exr").status, 0) << c.tag;
    const char* ranges[] = {"0:4", "4:5", "5:11"};
    std::string parts;
    for (int i = 0; i < 3; ++i) {
      const std::string p = "part" + std::to_string(i) + "_" + c.tag + ".exr";
      Result r = run(common + " --spp-range " + ranges[i] + " --threads " + std::to_string(1 + i % 2) + " -out " + p);
      ASSERT_EQ(r.status, 0) << c.tag << ": " << r.err;
      parts += " " + p;
    }
    Result m = run("merge" + parts + " -out merged_" + c.tag + ".exr");
    ASSERT_EQ(m.status, 0) << c.tag << ": " << m.err;
    EXPECT_NE(m.out.find("exact"), std::string::npos) << m.out;
    Result e = exact("full_" + c.tag + ".exr", "merged_" + c.tag + ".exr");
    EXPECT_EQ(e.status, 0) << c.tag << ": " << e.out;
    // The merged file says what it holds.
    hf::Image merged = hf::readImage((dir_ / ("merged_" + c.tag + ".exr")).string());
    ASSERT_NE(attribute(merged, "hydra_fourier:spp"), nullptr);
    EXPECT_EQ(*attribute(merged, "hydra_fourier:spp"), "11");
    EXPECT_EQ(*attribute(merged, "hydra_fourier:sppRange"), "0:11");
    // A part alone is not the full image (the check can fail).
    EXPECT_NE(exact("full_" + c.tag + ".exr", "part2_" + c.tag + ".exr").status, 0);
  }
}

// The coefficient framebuffer: the parts' coefficient EXRs merge into the unsplit coefficient EXR
// bit for bit, and its conversion is the unsplit render's image by any colour method.
TEST_F(RenderControlTest, SplitCoefficientRenderMergesBitForBit) {
  const std::string common = "-in " + kScene2 + " -integrator fourier -D write_coefficients=true -D color=mese "
                             "-width 20 -height 12 -spp 9 --quiet";
  ASSERT_EQ(run(common + " -out full.exr").status, 0);
  std::string parts;
  for (const char* r : {"0:2", "2:9"}) {
    const std::string p = std::string("p") + r[0] + ".exr";
    Result res = run(common + " --spp-range " + r + " -out " + p);
    ASSERT_EQ(res.status, 0) << res.err;
    parts += " " + std::string("p") + r[0] + ".coeffs.exr";
  }
  Result m = run("merge" + parts + " -out merged.coeffs.exr");
  ASSERT_EQ(m.status, 0) << m.err;
  EXPECT_EQ(exact("full.coeffs.exr", "merged.coeffs.exr").status, 0) << exact("full.coeffs.exr", "merged.coeffs.exr").out;
  ASSERT_EQ(run("convert merged.coeffs.exr merged_rgb.exr --color mese").status, 0);
  EXPECT_EQ(exact("full.exr", "merged_rgb.exr").status, 0) << exact("full.exr", "merged_rgb.exr").out;
  // The RGB images of coefficient renders carry no exact sums: merged as a weighted mean, with a note.
  Result rgb = run("merge p0.exr p2.exr -out rgbmean.exr");
  ASSERT_EQ(rgb.status, 0) << rgb.err;
  EXPECT_NE(rgb.err.find(".coeffs.exr"), std::string::npos) << rgb.err;
}

// Renders without exact sums (other seeds) are averaged by their sample counts.
TEST_F(RenderControlTest, MergeWithoutSumsIsTheSampleWeightedMean) {
  const std::string common = "-width 8 -height 6 --quiet";
  ASSERT_EQ(run(common + " -spp 3 --seed 1 -out a.exr").status, 0);
  ASSERT_EQ(run(common + " -spp 5 --seed 2 -out b.exr").status, 0);
  Result m = run("merge a.exr b.exr -out m.exr");
  ASSERT_EQ(m.status, 0) << m.err;
  EXPECT_NE(m.err.find("weighted mean"), std::string::npos) << m.err;
  hf::Image a = hf::readImage((dir_ / "a.exr").string()), b = hf::readImage((dir_ / "b.exr").string()),
            c = hf::readImage((dir_ / "m.exr").string());
  ASSERT_EQ(c.data.size(), a.data.size());
  for (size_t i = 0; i < a.data.size(); ++i)
    EXPECT_FLOAT_EQ(c.data[i], float((3.0 * a.data[i] + 5.0 * b.data[i]) / 8.0)) << i;
  EXPECT_EQ(*attribute(c, "hydra_fourier:spp"), "8");
}

TEST_F(RenderControlTest, MergeRefusesWhatDoesNotBelongTogether) {
  const std::string small = " -width 8 -height 6 --quiet";
  ASSERT_EQ(run("-out a.exr --spp-range 0:2" + small).status, 0);
  ASSERT_EQ(run("-out b.exr --spp-range 2:4" + small).status, 0);
  ASSERT_EQ(run("-out overlap.exr --spp-range 1:3" + small).status, 0);
  ASSERT_EQ(run("-out size.exr --spp-range 2:4 -width 9 -height 6 --quiet").status, 0);
  ASSERT_EQ(run("-in " + kScene2 + " -out scene.exr --spp-range 2:4" + small).status, 0);
  ASSERT_EQ(run("-integrator spec32 -out integ.exr --spp-range 2:4" + small).status, 0);
  ASSERT_EQ(run("-in " + kScene2 + " -integrator fourier -D write_coefficients=true -D coefficients=8 -out f8.exr -spp 2" + small).status, 0);
  ASSERT_EQ(run("-in " + kScene2 + " -integrator fourier -D write_coefficients=true -D coefficients=9 -out f9.exr -spp 2 --seed 1" + small).status, 0);
  std::ofstream(dir_ / "notexr.txt") << "x";
  struct Case {
    std::string args;
    std::vector<std::string> say;
  };
  const std::vector<Case> cases = {
      {"a.exr overlap.exr", {"a.exr", "overlap.exr", "samples 1..1", "twice"}},
      {"a.exr size.exr", {"size", "8x6", "9x6"}},
      {"a.exr scene.exr", {"different scenes", "scene2_peaks.xml"}},
      {"a.exr integ.exr", {"rendered differently", "spec32"}},
      {"f8.coeffs.exr f9.coeffs.exr", {"M+1", "8", "9"}},
      {"a.exr f8.coeffs.exr", {"coefficient image", "RGB image"}},
      {"f8.coeffs.exr f8.spectral.exr", {"spectral EXR"}},
      {"a.exr notexr.txt", {"notexr.txt"}},
  };
  for (const Case& c : cases) {
    Result r = run("merge " + c.args + " -out out.exr");
    EXPECT_EQ(r.status, 1) << c.args << ": " << r.err;
    for (const auto& s : c.say) EXPECT_NE(r.err.find(s), std::string::npos) << c.args << ": '" << s << "' in " << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "out.exr")) << c.args;
  }
  // A file without a sample count (not a hydra-fourier render).
  hf::Image plain(8, 6, 3);
  plain.channelNames = {"R", "G", "B"};
  hf::writeImage((dir_ / "plain.exr").string(), plain);
  Result r = run("merge a.exr plain.exr -out out.exr");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("sample count"), std::string::npos) << r.err;
  EXPECT_EQ(run("merge a.exr -out out.exr").status, 2);
  EXPECT_EQ(run("merge a.exr b.exr").status, 2);
  EXPECT_EQ(run("merge a.exr b.exr -out out.png").status, 2);
  // What does belong together merges.
  EXPECT_EQ(run("merge a.exr b.exr -out out.exr").status, 0);
}

TEST_F(RenderControlTest, BadValuesAreUsageErrors) {
  for (const char* a : {"--spp-range 5:3", "--spp-range 4", "--spp-range a:b", "--spp-range 0:99999999",
                        "--time-limit -1", "--time-limit x", "--checkpoint 0", "--max-memory lots", "--max-memory -5G",
                        "-spp 8 --spp-range 0:16"}) {
    Result r = run(std::string(a) + " -out x.exr -width 4 -height 4 --quiet");
    EXPECT_EQ(r.status, 2) << a << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "x.exr")) << a;
  }
}

// Tests never assert time, nor rely on a wait being long enough: the signals are raised by the
// renderer itself at a chosen pass (HF_TEST_RAISE), and the time limit and checkpoint interval are
// measured on a clock that counts a fixed time per pass (HF_TEST_SECONDS_PER_PASS); both hooks are
// described in docs/contributing.md. One test still sends a real signal from outside.

// SIGINT/SIGTERM: the passes done are written, marked partial, with a uniform sample count; exit 3.
TEST_F(RenderControlTest, InterruptWritesTheUniformPartialImage) {
  for (int sig : {SIGINT, SIGTERM}) {
    const std::string out = sig == SIGINT ? "int.exr" : "term.exr";
    // Three passes of 1, 2 and 4 spp (the pass clock doubles the pass size at 1 s per pass for an image
    // this size is never limited by the rate), then the signal before the fourth.
    Result r = run("-width 24 -height 16 -spp 16000000 --spp-range 0:16000000 --quiet -out " + out,
                   std::string("HF_TEST_SECONDS_PER_PASS=1e-9 HF_TEST_RAISE=4:") + (sig == SIGINT ? "INT" : "TERM"));
    EXPECT_EQ(r.status, 3) << r.err;
    EXPECT_NE(r.err.find("partial"), std::string::npos) << r.err;
    ASSERT_TRUE(fs::exists(dir_ / out)) << r.err;
    hf::Image img = hf::readImage((dir_ / out).string());
    ASSERT_NE(attribute(img, "hydra_fourier:partial"), nullptr);
    EXPECT_NE(attribute(img, "hydra_fourier:partial")->find(sig == SIGINT ? "SIGINT" : "SIGTERM"), std::string::npos);
    const long spp = std::atol(attribute(img, "hydra_fourier:spp")->c_str());
    EXPECT_EQ(spp, 1 + 2 + 4);
    EXPECT_NE(r.err.find(std::to_string(spp) + " of 16000000"), std::string::npos) << r.err;
    // Every pixel has exactly `spp` samples (the sum layer's count channel): a uniform image.
    int countChannel = -1;
    for (int c = 0; c < img.channels; ++c)
      if (img.channelNames[c] == "hf_sum.count") countChannel = c;
    ASSERT_GE(countChannel, 0);
    for (size_t p = 0; p < size_t(img.width) * img.height; ++p)
      ASSERT_EQ(img.data[p * img.channels + countChannel], float(spp)) << "pixel " << p;
  }
}

// A signal from another process (not raised by the renderer itself) is caught the same way. The
// signal is sent once the process is the renderer (its /proc/PID/exe, not the shell that starts it)
// and catches SIGINT (SigCgt in /proc), and the render cannot end before it arrives (16 million spp),
// so the test holds however slow the machine is.
TEST_F(RenderControlTest, ExternalSignalIsCaught) {
  pid_t pid = start("-width 8 -height 8 -spp 16000000 --spp-range 0:16000000 --quiet -out ext.exr");
  ASSERT_GT(pid, 0);
  auto catchesSigint = [&]() {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/" + std::to_string(pid) + "/exe", ec);
    if (ec || exe.filename() != "hydra-fourier") return 0ull;  // still the shell before its exec
    std::ifstream in("/proc/" + std::to_string(pid) + "/status");
    for (std::string line; std::getline(in, line);)
      if (line.rfind("SigCgt:", 0) == 0) return (std::stoull(line.substr(7), nullptr, 16) >> (SIGINT - 1)) & 1;
    return 0ull;
  };
  for (int i = 0; i < 6000 && !catchesSigint(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(catchesSigint()) << slurp(dir_ / "bg_err.txt");
  kill(pid, SIGINT);
  const int status = finish(pid);
  const std::string err = slurp(dir_ / "bg_err.txt");
  // Caught before the first pass finished (nothing written, 130) or after it (partial image, 3).
  if (status == 3) {
    ASSERT_TRUE(fs::exists(dir_ / "ext.exr")) << err;
    EXPECT_NE(attribute(hf::readImage((dir_ / "ext.exr").string()), "hydra_fourier:partial")->find("SIGINT"),
              std::string::npos);
  } else {
    EXPECT_EQ(status, 128 + SIGINT) << err;
    EXPECT_NE(err.find("nothing written"), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(dir_ / "ext.exr"));
  }
}

// A second signal exits at once (128 + signal); the previous file stays as it was, no temporary
// file is left behind.
TEST_F(RenderControlTest, SecondSignalExitsAtOnceLeavingThePreviousFile) {
  std::ofstream(dir_ / "keep.exr") << "previous image";
  // Both signals arrive before pass 3, with no checkpoint: nothing may have replaced keep.exr.
  Result r = run("-width 16 -height 16 -spp 1000 --quiet -out keep.exr", "HF_TEST_RAISE=3:INT,3:INT");
  EXPECT_EQ(r.status, 128 + SIGINT) << r.err;
  EXPECT_NE(r.err.find("at once"), std::string::npos) << r.err;
  EXPECT_TRUE(slurp(dir_ / "keep.exr") == "previous image") << "keep.exr was replaced";
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  // With a checkpoint written before the signals, the file is that checkpoint, whole and readable.
  std::ofstream(dir_ / "keep2.exr") << "previous image";
  r = run("-width 16 -height 16 -spp 1000 --checkpoint 1 --quiet -out keep2.exr",
          "HF_TEST_SECONDS_PER_PASS=1 HF_TEST_RAISE=3:INT,3:INT");
  EXPECT_EQ(r.status, 128 + SIGINT) << r.err;
  hf::Image img = hf::readImage((dir_ / "keep2.exr").string());
  EXPECT_NE(attribute(img, "hydra_fourier:partial")->find("checkpoint"), std::string::npos);
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

// The time limit, on a clock of 1 s per pass: passes of 1 spp each (the measured rate is one image
// per second), so --time-limit 3.5 stops after 3 passes with 3 spp.
TEST_F(RenderControlTest, TimeLimitWritesTheSamplesReached) {
  Result r = run("-width 16 -height 16 -spp 16000000 --time-limit 3.5 -out t.exr", "HF_TEST_SECONDS_PER_PASS=1");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("time limit"), std::string::npos) << r.err;
  hf::Image img = hf::readImage((dir_ / "t.exr").string());
  const std::string* partial = attribute(img, "hydra_fourier:partial");
  ASSERT_NE(partial, nullptr);
  EXPECT_NE(partial->find("time limit"), std::string::npos) << *partial;
  const long spp = std::atol(attribute(img, "hydra_fourier:spp")->c_str());
  EXPECT_EQ(spp, 3);
  EXPECT_NE(r.out.find("(16 x 16, 3 spp)"), std::string::npos) << r.out;
  // A render that finishes within its limit is complete.
  r = run("-width 8 -height 8 -spp 4 --time-limit 1000 -out done.exr");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(*attribute(hf::readImage((dir_ / "done.exr").string()), "hydra_fourier:partial"), "no");
}

// Checkpoints are written between passes, every 2 s on a clock of 1 s per pass: 40 spp in passes of
// 1 spp are 40 passes, with a checkpoint after passes 2, 4, ..., 38 (none after the last one: the
// final image follows), each with the coefficient EXR; the final files are complete.
TEST_F(RenderControlTest, CheckpointsBetweenPasses) {
  Result r = run("-in " + kScene2 + " -integrator fourier -D write_coefficients=true -width 16 -height 8 -spp 40 "
                 "--checkpoint 2 -out c.exr", "HF_TEST_SECONDS_PER_PASS=1");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("checkpoint: 2 spp -> c.exr"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("checkpoint: 38 spp -> c.exr"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("checkpoint: 3 spp"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("checkpoints  19"), std::string::npos) << r.out;
  EXPECT_EQ(*attribute(hf::readImage((dir_ / "c.exr").string()), "hydra_fourier:partial"), "no");
  EXPECT_EQ(*attribute(hf::readImage((dir_ / "c.coeffs.exr").string()), "hydra_fourier:spp"), "40");
}

// The memory estimate refuses before allocating, naming the estimate and what dominates it; no file.
TEST_F(RenderControlTest, MemoryEstimateRefusesTooLargeRenders) {
  Result r = run("-integrator fourier -D coefficients=32 -width 4096 -height 4096 --max-memory 256M -out big.exr");
  EXPECT_EQ(r.status, 1) << r.err;
  for (const char* s : {"estimated", "256.0 MiB", "--max-memory", "framebuffer 4096x4096 x 32 coefficients", "GiB"})
    EXPECT_NE(r.err.find(s), std::string::npos) << s << " in " << r.err;
  // The itemised estimate is printed on lines of its own, not as escaped control characters.
  EXPECT_EQ(r.err.find("\\x0a"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("\n  "), std::string::npos) << r.err;
  EXPECT_GE(std::count(r.err.begin(), r.err.end(), '\n'), 4) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "big.exr"));
  // Under an address-space limit (ulimit -v), without --max-memory. AddressSanitizer cannot start
  // under ulimit -v (it reserves terabytes of shadow address space): left out in the sanitizer build.
#if !defined(__SANITIZE_ADDRESS__)
  const std::string cmd = "cd " + quote(dir_.string()) + " && ulimit -v 1500000 && " + quote(kExe) +
                          " -width 16384 -height 16384 -out big.exr 2>err.txt";
  int s = std::system(cmd.c_str());
  EXPECT_TRUE(WIFEXITED(s) && WEXITSTATUS(s) == 1) << slurp(dir_ / "err.txt");
  EXPECT_NE(slurp(dir_ / "err.txt").find("RLIMIT_AS"), std::string::npos) << slurp(dir_ / "err.txt");
  EXPECT_FALSE(fs::exists(dir_ / "big.exr"));
#endif
  // What fits renders.
  EXPECT_EQ(run("-width 16 -height 16 -spp 1 --max-memory 1G --quiet -out ok.exr").status, 0);
}

// `merge` never damages its output: a merge that fails on its third input (a mismatched size, a
// truncated file, a sample range given twice, a missing file) leaves the earlier -out file byte for
// byte as it was and no temporary file beside it; a merge that succeeds replaces it.
TEST_F(RenderControlTest, FailedMergeLeavesThePreviousOutputUntouched) {
  const std::string small = " -width 8 -height 6 --quiet";
  ASSERT_EQ(run("-out a.exr --spp-range 0:2" + small).status, 0);
  ASSERT_EQ(run("-out b.exr --spp-range 2:4" + small).status, 0);
  ASSERT_EQ(run("-out c.exr --spp-range 4:6" + small).status, 0);
  ASSERT_EQ(run("-out size.exr --spp-range 4:6 -width 9 -height 6 --quiet").status, 0);
  const std::string full = slurp(dir_ / "c.exr");
  ASSERT_GT(full.size(), 64u);
  std::ofstream(dir_ / "truncated.exr", std::ios::binary) << full.substr(0, full.size() * 2 / 3);
  const std::string kf = " -in " + kScene2 + " -integrator fourier -D write_coefficients=true" + small;
  ASSERT_EQ(run("-out f0.exr --spp-range 0:1 -D coefficients=6" + kf).status, 0);
  ASSERT_EQ(run("-out f1.exr --spp-range 1:2 -D coefficients=6" + kf).status, 0);
  ASSERT_EQ(run("-out f2.exr --spp-range 2:3 -D coefficients=7" + kf).status, 0);
  // The earlier results, made by merges that succeed.
  ASSERT_EQ(run("merge a.exr b.exr -out out.exr").status, 0);
  ASSERT_EQ(run("merge f0.coeffs.exr f1.coeffs.exr -out out.coeffs.exr").status, 0);
  const std::string before = slurp(dir_ / "out.exr"), beforeCoeffs = slurp(dir_ / "out.coeffs.exr");
  ASSERT_FALSE(before.empty());
  ASSERT_FALSE(beforeCoeffs.empty());
  auto listing = [&] {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_))
      if (e.path().filename() != "stdout.txt" && e.path().filename() != "stderr.txt") names.insert(e.path().filename().string());
    return names;
  };
  const std::set<std::string> files = listing();
  struct Case {
    std::string inputs, out, say;
  };
  const std::vector<Case> cases = {
      {"a.exr b.exr size.exr", "out.exr", "9x6"},
      {"a.exr b.exr truncated.exr", "out.exr", "truncated.exr"},
      {"a.exr b.exr a.exr", "out.exr", "twice"},
      {"a.exr b.exr missing.exr", "out.exr", "missing.exr"},
      {"f0.coeffs.exr f1.coeffs.exr f2.coeffs.exr", "out.coeffs.exr", "M+1"},
  };
  for (const Case& c : cases) {
    Result r = run("merge " + c.inputs + " -out " + c.out);
    EXPECT_EQ(r.status, 1) << c.inputs << ": " << r.err;
    EXPECT_NE(r.err.find(c.say), std::string::npos) << c.inputs << ": '" << c.say << "' in " << r.err;
    EXPECT_TRUE(slurp(dir_ / "out.exr") == before) << c.inputs << ": the earlier out.exr changed";
    EXPECT_TRUE(slurp(dir_ / "out.coeffs.exr") == beforeCoeffs) << c.inputs << ": the earlier out.coeffs.exr changed";
    EXPECT_EQ(listing(), files) << c.inputs << ": files were added or removed";
  }
  // A merge that succeeds replaces the file (6 samples instead of 4) and leaves nothing else.
  Result ok = run("merge a.exr b.exr c.exr -out out.exr");
  ASSERT_EQ(ok.status, 0) << ok.err;
  EXPECT_FALSE(slurp(dir_ / "out.exr") == before);
  EXPECT_EQ(*attribute(hf::readImage((dir_ / "out.exr").string()), "hydra_fourier:spp"), "6");
  EXPECT_EQ(listing(), files);
}
