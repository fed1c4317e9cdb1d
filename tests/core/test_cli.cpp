// The hydra-fourier executable, run as a user would (std::system): plugin listing, HydraCore3 command
// lines, errors with exit status and message, no output written on failure, the embedded scene.
// Tests that need a component which is not registered yet (per --list-plugins) skip with a message.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "hydra_core/film/image.h"
#include "scene_io/image/image_files.h"
#include "tests/core/cli_util.h"

namespace fs = std::filesystem;
using namespace hf::test;

namespace {

const std::string kSmall = " -spp 1 -width 16 -height 12 --quiet ";

}  // namespace

TEST_F(CliTest, ListPluginsPrintsEveryRegistry) {
  Result r = run("--list-plugins");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* section : {"integrators:", "materials:", "lights:", "commands:"})
    EXPECT_NE(r.out.find(section), std::string::npos) << section << "\n" << r.out;
  for (const char* name : {"rgb", "spectral", "spec32", "diffuse", "area", "point", "sky"})
    if (hasPlugin(name)) SUCCEED();
    else ADD_FAILURE() << "'" << name << "' missing from --list-plugins:\n" << r.out;
}

TEST_F(CliTest, HelpListsOptionsAndCommands) {
  Result r = run("--help");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* s : {"-in FILE", "-out FILE", "-spp N", "-integrator NAME", "-D name=value", "--spectral",
                        "-scn_dir", "-gamma", "--threads", "commands:"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
}

TEST_F(CliTest, UnknownIntegratorFailsNamingTheChoices) {
  Result r = run("-integrator no_such_integrator -out x.png" + kSmall);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("unknown integrator 'no_such_integrator'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("mispt"), std::string::npos) << r.err;
  if (hasPlugin("spectral")) EXPECT_NE(r.err.find("spectral"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "x.png"));
}

TEST_F(CliTest, UnknownParameterFailsNamingTheValidOnes) {
  REQUIRE_PLUGIN("spectral");
  Result r = run("-D no_such_param=3 -out x.png" + kSmall);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("command line: unknown parameter 'no_such_param' for integrator 'spectral'"),
            std::string::npos) << r.err;
  EXPECT_NE(r.err.find("mode"), std::string::npos) << r.err;  // the valid names are listed
  EXPECT_FALSE(fs::exists(dir_ / "x.png"));
  // A bad value of a known parameter fails too, naming the choices.
  r = run("-D mode=bogus -out x.png" + kSmall);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("naivept"), std::string::npos) << r.err;
}

TEST_F(CliTest, MissingSceneFailsAndLeavesExistingOutputUntouched) {
  {
    std::ofstream f(dir_ / "keep.png");
    f << "previous image";
  }
  Result r = run("-in no_such_scene.xml -out keep.png" + kSmall);
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err.rfind("hydra-fourier: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("no_such_scene.xml"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(dir_ / "keep.png"), "previous image");
}

TEST_F(CliTest, BadCommandLinesAreUsageErrors) {
  for (const char* args : {"-spp", "-spp abc", "-spp 0", "--no-such-option", "-out x.tiff", "-D novalue",
                           "-channels 7", "-gamma dark", "a.xml b.xml", "no_such_command"}) {
    Result r = run(args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find("--help"), std::string::npos) << args << ": " << r.err;
  }
}

TEST_F(CliTest, RendersTheEmbeddedSceneIntoTheWorkingFolder) {
  REQUIRE_PLUGIN("spectral");
  // No -in: the built-in scene, default output name in the current folder (the source tree is not read).
  Result r = run("-spp 1 -width 16 -height 12");
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_TRUE(fs::exists(dir_ / "hydra_fourier_default.png")) << r.out;
  EXPECT_NE(r.out.find("hydra_fourier_default.png"), std::string::npos) << r.out;  // says where
  for (const char* s : {"samples/s", "rays/s", "peak memory", "integrator"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
  hf::Image img = hf::readImage((dir_ / "hydra_fourier_default.png").string());
  EXPECT_EQ(img.width, 16);
  EXPECT_EQ(img.height, 12);
  // The same scene by its virtual path, to EXR.
  r = run("-in '<embedded>/cornell/cornell.xml' -out e.exr" + kSmall);
  ASSERT_EQ(r.status, 0) << r.err;
  img = hf::readImage((dir_ / "e.exr").string());
  EXPECT_EQ(img.width, 16);
  EXPECT_EQ(img.height, 12);
  EXPECT_GE(img.channels, 3);
}

TEST_F(CliTest, HydraCore3CommandLineWorksUnchanged) {
  REQUIRE_PLUGIN("spectral");
  REQUIRE_PLUGIN("rough_conductor");
  const std::string scene = kSrc + "/scenes/hydracore3/test_spectral/spectral_cornell_conductor.xml";
  Result r = run("-in " + quote(scene) + " -out z_out.png -integrator mispt -spp 1 -width 16 -height 16 " +
              "-scn_dir " + quote(kSrc + "/scenes/hydracore3") + " --spectral -gamma 2.2");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "z_out.png"));
  EXPECT_NE(r.out.find("mispt"), std::string::npos) << r.out;
}

TEST_F(CliTest, IntegratorOptionReplacesTheSceneType) {
  REQUIRE_PLUGIN("rgb");
  Result r = run("-integrator rgb -spp 1 -width 8 -height 8 -out r.exr --threads 1 --seed 7");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("integrator   rgb"), std::string::npos) << r.out;
  r = run("-integrator naivept -spp 1 -width 8 -height 8 -out n.exr");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("naivept"), std::string::npos) << r.out;
}

TEST_F(CliTest, ValidateAcceptsAGoodSceneAndRejectsABrokenOne) {
  REQUIRE_PLUGIN("validate");
  Result r = run("validate " + quote(kSrc + "/scenes/cornell/cornell.xml"));
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  // Broken: a copy of the scene whose mesh file does not exist.
  std::string xml = slurp(kSrc + "/scenes/cornell/cornell.xml");
  size_t at = xml.find("meshes/boxes.vsgf");
  ASSERT_NE(at, std::string::npos);
  xml.replace(at, std::string("meshes/boxes.vsgf").size(), "meshes/missing.vsgf");
  fs::copy(kSrc + "/scenes/cornell/spd", dir_ / "spd");
  fs::copy(kSrc + "/scenes/cornell/meshes", dir_ / "meshes");
  {
    std::ofstream f(dir_ / "broken.xml");
    f << xml;
  }
  r = run("validate broken.xml");
  EXPECT_NE(r.status, 0);
  EXPECT_NE((r.out + r.err).find("missing.vsgf"), std::string::npos) << r.out << r.err;
  EXPECT_NE((r.out + r.err).find("broken.xml:"), std::string::npos) << "file:line expected: " << r.out << r.err;
}

namespace {
// The embedded Cornell scene with its <integrator type="spectral" /> replaced by `element`,
// written into dir (with its meshes and spectra).
fs::path writeCornellWith(const fs::path& dir, const std::string& name, const std::string& element) {
  std::string xml = slurp(kSrc + "/scenes/cornell/cornell.xml");
  const std::string old = "<integrator type=\"spectral\" />";
  size_t at = xml.find(old);
  if (at == std::string::npos) return {};
  xml.replace(at, old.size(), element);
  std::error_code ec;
  fs::copy(kSrc + "/scenes/cornell/spd", dir / "spd", fs::copy_options::recursive | fs::copy_options::skip_existing, ec);
  fs::copy(kSrc + "/scenes/cornell/meshes", dir / "meshes", fs::copy_options::recursive | fs::copy_options::skip_existing, ec);
  std::ofstream(dir / name) << xml;
  return dir / name;
}
}  // namespace

TEST_F(CliTest, SceneIntegratorElementAndItsOverrides) {
  REQUIRE_PLUGIN("spectral");
  REQUIRE_PLUGIN("rgb");
  // Unknown type in the scene: the scene's file:line and the registered names.
  ASSERT_FALSE(writeCornellWith(dir_, "badtype.xml", "<integrator type=\"nope\" />").empty());
  Result r = run("-in badtype.xml -out x.png" + kSmall);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("badtype.xml:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("unknown integrator 'nope'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("spectral"), std::string::npos) << r.err;
  // Unknown parameter in the scene: where it was written.
  writeCornellWith(dir_, "badparam.xml", "<integrator type=\"spectral\"><no_such val=\"1\"/></integrator>");
  r = run("-in badparam.xml -out x.png" + kSmall);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("badparam.xml:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("unknown parameter 'no_such'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "x.png"));
  // A scene parameter is overridden by -D and by a HydraCore3 mode name.
  writeCornellWith(dir_, "mode.xml", "<integrator type=\"spectral\"><mode val=\"shadowpt\"/></integrator>");
  r = run("-in mode.xml -out m.exr -spp 1 -width 8 -height 8");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("shadowpt"), std::string::npos) << r.out;
  r = run("-in mode.xml -out m.exr -spp 1 -width 8 -height 8 -D mode=naivept");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("naivept"), std::string::npos) << r.out;
  r = run("-in mode.xml -out m.exr -spp 1 -width 8 -height 8 -integrator mispt");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("mispt"), std::string::npos) << r.out;
  // Another type drops the scene's parameters, with a note.
  r = run("-in mode.xml -out m.exr -spp 1 -width 8 -height 8 -integrator rgb");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("parameters are ignored: mode"), std::string::npos) << r.err;
  // --spectral turns an rgb scene spectral.
  writeCornellWith(dir_, "rgb.xml", "<integrator type=\"rgb\" />");
  r = run("-in rgb.xml -out s.exr -spp 1 -width 8 -height 8 --spectral");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("integrator   spectral"), std::string::npos) << r.out;
}

TEST_F(CliTest, SeedMakesRendersReproducible) {
  REQUIRE_PLUGIN("spectral");
  for (const char* o : {"a.exr", "b.exr"}) ASSERT_EQ(run(std::string("-out ") + o + kSmall + "--seed 5").status, 0);
  ASSERT_EQ(run("-out c.exr" + kSmall + "--seed 6").status, 0);
  ASSERT_EQ(run("-out d.exr" + kSmall + "--seed 5 --threads 1").status, 0);
  hf::Image a = hf::readImage((dir_ / "a.exr").string()), b = hf::readImage((dir_ / "b.exr").string()),
            c = hf::readImage((dir_ / "c.exr").string()), d = hf::readImage((dir_ / "d.exr").string());
  EXPECT_EQ(a.data, b.data);
  EXPECT_NE(a.data, c.data);
  EXPECT_EQ(a.data, d.data) << "the image must not depend on the thread count";
}

// `spectrum`: coefficients and XYZ of a spectrum file; the three linear colour methods agree, and
// the colour error shrinks with more coefficients.
TEST_F(CliTest, SpectrumCommandPrintsCoefficientsAndColours) {
  REQUIRE_PLUGIN("spectrum");
  const std::string spd = quote(kSrc + "/scenes/fourier/spd/cie_fl12.spd");
  Result r8 = run("spectrum " + spd + " --coeffs 8 --json");
  ASSERT_EQ(r8.status, 0) << r8.err;
  EXPECT_NE(r8.out.find("\"convention\": \"P\""), std::string::npos) << r8.out;
  EXPECT_NE(r8.out.find("\"zeroth\""), std::string::npos);
  EXPECT_NE(r8.out.find("\"mese\""), std::string::npos);
  Result bad = run("spectrum no_such.spd --coeffs 8");
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.err.find("no_such.spd"), std::string::npos) << bad.err;
  std::ofstream(dir_ / "dup.spd") << "400 1\n500 2\n500 3\n";
  Result dup = run("spectrum dup.spd --coeffs 4");
  EXPECT_NE(dup.status, 0);
  EXPECT_NE(dup.err.find("dup.spd:3"), std::string::npos) << dup.err;
}

// One fourier render with write_coefficients serves every conversion: `convert` of the coefficient
// EXR reproduces the render's own image bit for bit, by every method, also for M+1 > 10 (the issue's
// case: scene 2 with its automatic M+1 = 21, whose channels OpenEXR lists alphabetically).
TEST_F(CliTest, ConvertReproducesTheFourierImageByEveryMethod) {
  REQUIRE_PLUGIN("convert");
  const std::string scene = quote(kSrc + "/scenes/fourier/scene2_peaks.xml");
  for (const char* m : {"zeroth", "series", "lut", "mese"}) {
    Result r = run("-in " + scene + " -integrator fourier -D write_coefficients=true -D color=" + m + " -out f.exr" +
                   kSmall);
    ASSERT_EQ(r.status, 0) << r.err;
    ASSERT_TRUE(fs::exists(dir_ / "f.coeffs.exr"));
    ASSERT_TRUE(fs::exists(dir_ / "f.spectral.exr"));
    Result c = run(std::string("convert f.coeffs.exr c_") + m + ".exr --color " + m);
    ASSERT_EQ(c.status, 0) << c.err;
    EXPECT_NE(c.out.find("M+1 = 21"), std::string::npos) << c.out;
    hf::Image a = hf::readImage((dir_ / "f.exr").string()), b = hf::readImage((dir_ / ("c_" + std::string(m) + ".exr")).string());
    ASSERT_EQ(a.data.size(), b.data.size());
    EXPECT_TRUE(a.data == b.data) << m << ": the converted image differs from the render";
  }
  // A spectral EXR (bands S0.<λ>nm) is neither a coefficient image nor RGB: refused, nothing written.
  Result bad = run("convert f.spectral.exr x.png");
  EXPECT_EQ(bad.status, 1) << bad.err;
  EXPECT_NE(bad.err.find("nothing to convert"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "x.png"));
}

// --cpu-features names the level in use; HF_SIMD forces the baseline (and any lower level) and a
// render's summary (and the fourier integrator's description) says which kernels ran; a bad
// HF_SIMD value is a warning, not an error.
TEST_F(CliTest, CpuFeaturesAndForcedKernelLevel) {
  Result r = run("--cpu-features");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("in use        "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("sse2 yes"), std::string::npos) << r.out;
  Result forced = run("--cpu-features", "HF_SIMD=sse2");
  ASSERT_EQ(forced.status, 0) << forced.err;
  EXPECT_NE(forced.out.find("in use        sse2 (kernels sse2)"), std::string::npos) << forced.out;
  EXPECT_NE(forced.out.find("HF_SIMD       sse2"), std::string::npos) << forced.out;
  // The film's exact sums follow HF_SIMD too: scalar at the baseline, at most avx2 under avx2.
  EXPECT_NE(forced.out.find("exact sums    scalar"), std::string::npos) << forced.out;
  EXPECT_NE(r.out.find("exact sums    "), std::string::npos) << r.out;
  Result avx2 = run("--cpu-features", "HF_SIMD=avx2");
  ASSERT_EQ(avx2.status, 0) << avx2.err;
  EXPECT_EQ(avx2.out.find("exact sums    avx512"), std::string::npos) << avx2.out;
  if (r.out.find("avx2 yes") != std::string::npos) {
    EXPECT_NE(avx2.out.find("exact sums    avx2"), std::string::npos) << avx2.out;
  }

  const std::string small = " -spp 1 -width 16 -height 12 ";  // with the summary
  Result base = run("-integrator fourier -D coefficients=8 -out f.png" + small, "HF_SIMD=sse2");
  ASSERT_EQ(base.status, 0) << base.err;
  EXPECT_NE(base.out.find("kernels      sse2 (HF_SIMD=sse2"), std::string::npos) << base.out;
  EXPECT_NE(base.out.find("kernels sse2"), std::string::npos) << base.out;  // integrator line

  Result bogus = run("-integrator fourier -D coefficients=8 -out h.png" + small, "HF_SIMD=bogus");
  EXPECT_EQ(bogus.status, 0) << bogus.err;
  EXPECT_NE(bogus.err.find("warning: HF_SIMD='bogus' not understood"), std::string::npos) << bogus.err;
}

// -width or -height alone keeps the scene's aspect ratio; both set the size as written.
TEST_F(CliTest, OneImageDimensionKeepsTheScenesAspectRatio) {
  const std::string hydra = quote(kSrc + "/scenes/hydracore3/test_035/statex_00001.xml");  // 1024 x 768
  const std::string gltf = quote(kSrc + "/tests/data/gltf/hierarchy.gltf");                // camera aspect 1.5
  struct Case {
    std::string args;
    int w, h;
  };
  for (const Case& c : {Case{"-in " + hydra + " -width 64", 64, 48}, Case{"-in " + hydra + " -height 30", 40, 30},
                        Case{"-in " + hydra + " -width 20 -height 20", 20, 20}, Case{"-in " + gltf + " -width 33", 33, 22},
                        Case{"-in " + gltf + " -height 10", 15, 10}}) {
    Result r = run(c.args + " -spp 1 --quiet -out size.exr");
    ASSERT_EQ(r.status, 0) << c.args << ": " << r.err;
    hf::Image img = hf::readImage((dir_ / "size.exr").string());
    EXPECT_EQ(img.width, c.w) << c.args;
    EXPECT_EQ(img.height, c.h) << c.args;
  }
}

// `convert` of a render's own EXR (RGB, RGBA or Y, with its exact-sum layer) writes the image the
// render writes directly: the same pixels as `-out x.png`.
TEST_F(CliTest, ConvertTurnsARendersExrIntoThePngItWouldHaveWritten) {
  for (const char* ch : {"3", "4", "1"}) {
    const std::string common = std::string(" -width 12 -height 8 -spp 2 --quiet -channels ") + ch;
    ASSERT_EQ(run("-out direct.png" + common).status, 0) << ch;
    ASSERT_EQ(run("-out render.exr --spp-range 0:2" + common).status, 0) << ch;
    Result r = run("convert render.exr converted.png");
    ASSERT_EQ(r.status, 0) << ch << ": " << r.err;
    EXPECT_NE(r.out.find("image ("), std::string::npos) << r.out;
    Result same = run("compare direct.png converted.png --exact");
    EXPECT_EQ(same.status, 0) << ch << ": " << same.out << same.err;
  }
  // --color does not apply to an ordinary image: said, not an error.
  Result r = run("convert render.exr c2.png --color mese");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("not a coefficient image"), std::string::npos) << r.err;
}

// compare: the clamped metrics are said to be clamped, the unclamped mean ratio is reported, and
// thresholds give exit status 3 naming what broke (0 when every one holds).
TEST_F(CliTest, CompareReportsUnclampedBiasAndThresholdsExitThree) {
  hf::Image a(8, 4, 3), b(8, 4, 3);
  for (size_t i = 0; i < a.data.size(); ++i) {
    a.data[i] = (i / 3) % 2 ? 0.95f : 0.5f;
    b.data[i] = a.data[i] * 1.1f;  // B is 10 % brighter: half of its pixels above 1
  }
  a.channelNames = b.channelNames = {"R", "G", "B"};
  hf::writeImage((dir_ / "a.exr").string(), a);
  hf::writeImage((dir_ / "b.exr").string(), b);
  Result r = run("compare b.exr a.exr");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("unclamped  mean ratio 1.1000 1.1000 1.1000"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("16 pixels of A and 0 of B have a channel outside [0, 1]"), std::string::npos) << r.out;
  Result j = run("compare b.exr a.exr --json --max-bias 0.05");
  EXPECT_EQ(j.status, 3) << j.out << j.err;
  EXPECT_NE(j.out.find("\"pass\": false"), std::string::npos) << j.out;
  EXPECT_NE(j.out.find("\"mean_ratio_unclamped\": [1.1, 1.1, 1.1]"), std::string::npos) << j.out;
  Result f = run("compare b.exr a.exr --max-bias 0.05 --max-de 0.1 --min-psnr 100");
  EXPECT_EQ(f.status, 3);
  for (const char* s : {"FAIL: channel R mean ratio 1.1000", "FAIL: mean dE76", "FAIL: PSNR"})
    EXPECT_NE(f.out.find(s), std::string::npos) << s << " in " << f.out;
  Result p = run("compare b.exr a.exr --max-bias 0.2 --max-de 50 --min-psnr 5");
  EXPECT_EQ(p.status, 0) << p.out;
  EXPECT_NE(p.out.find("pass: every threshold holds"), std::string::npos) << p.out;
  EXPECT_EQ(run("compare a.exr a.exr --max-de 0").status, 0);
  EXPECT_EQ(run("compare a.exr b.exr --max-bias x").status, 2);
}

// cv-chart finds the project's data folder without --data from any working directory (the test's
// temporary folder has none), and labels its second column with the n it really used.
TEST_F(CliTest, CvChartFindsItsDataOutsideTheRepositoryAndLabelsItsColumns) {
  Result r = run("cv-chart --trials 1 --max-spp 2 -out chart");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "chart" / "cv_chart.csv"));
  EXPECT_NE(r.out.find("meanDE n=2"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("n=16"), std::string::npos) << r.out;
  Result bad = run("cv-chart --trials 1 --max-spp 2 --data nowhere -out chart2");
  EXPECT_EQ(bad.status, 1) << bad.err;
  EXPECT_NE(bad.err.find("--data nowhere"), std::string::npos) << bad.err;
}

// --version names the program and its version, exit 0.
TEST_F(CliTest, VersionPrintsTheVersion) {
  Result r = run("--version");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.rfind("hydra-fourier 0.", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("coefficient kernels"), std::string::npos) << r.out;
  EXPECT_NE(run("--help").out.find("--version"), std::string::npos);
}

// The default-environment note says why it was added: no light at all, or emissive surfaces only.
TEST_F(CliTest, GltfDefaultLightNoteSaysWhatTheFileHas) {
  Result none = run("-in " + quote(kSrc + "/tests/data/gltf/textured_box.gltf") + " -width 4 -height 4 -spp 1 -out a.png");
  ASSERT_EQ(none.status, 0) << none.err;
  EXPECT_NE(none.err.find("the file has no light:"), std::string::npos) << none.err;
  Result emissive =
      run("-in " + quote(kSrc + "/tests/data/gltf/emissive_quad.gltf") + " -width 4 -height 4 -spp 1 -out b.png");
  ASSERT_EQ(emissive.status, 0) << emissive.err;
  EXPECT_NE(emissive.err.find("no punctual light (only emissive surfaces)"), std::string::npos) << emissive.err;
}

// spectrum prints the luminance a spectrum has as a light, so that a CIE table used as a lamp
// (normalised to 100 at 560 nm) shows as about 100 x RGB white; --coefficients is optional.
TEST_F(CliTest, SpectrumPrintsItsLuminanceAsALight) {
  Result r = run("spectrum " + quote(kSrc + "/data/spectra/illuminants/cie_std_illum_D65_1nm.csv") + ":D65");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("16 coefficients"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("as a light   luminance 98.8"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("multiplier 0.0101"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("98.9 x as bright as RGB white"), std::string::npos) << r.out;
  Result j = run("spectrum " + quote(kSrc + "/data/spectra/illuminants/cie_std_illum_D65_1nm.csv") + ":D65 --coefficients 4 --json");
  ASSERT_EQ(j.status, 0) << j.err;
  EXPECT_NE(j.out.find("\"as_light\": {\"luminance\": 98.8"), std::string::npos) << j.out;
}
