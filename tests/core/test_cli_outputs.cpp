// What the executable writes and says, sub-command by sub-command: every output of a command is
// committed together or not at all (a failing output leaves every existing file byte-identical and
// no temporary behind); exit statuses (--help: 0 and stdout; a bad command line: 2; an error: 1);
// messages name options as typed and locations once; summary paths are absolute.
#include <gtest/gtest.h>

#include <regex>

#include "hydra_core/film/image.h"
#include "tests/core/cli_util.h"

using namespace hf::test;

namespace {

const std::string kTiny = " -spp 1 -width 8 -height 8 ";

// Files in dir whose name marks a temporary of scene_io/image/output_files.h.
size_t temporaries(const fs::path& dir) {
  size_t n = 0;
  for (auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp-") != std::string::npos) ++n;
  return n;
}

void writeText(const fs::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

// A chart CSV: header, wavelengths 400..700 every 50 nm, `columns` patch columns.
std::string chartCsv(int columns, double base = 0.1) {
  std::string s = "lambda";
  for (int c = 0; c < columns; ++c) s += ",p" + std::to_string(c);
  s += "\n";
  for (int l = 400; l <= 700; l += 50) {
    s += std::to_string(l);
    for (int c = 0; c < columns; ++c) s += "," + std::to_string(base + 0.03 * c);
    s += "\n";
  }
  return s;
}

}  // namespace

// The render: a failing extra output (the Fourier integrator's .spectral.exr is a directory) fails
// the render and leaves the main image and the other extra output as they were.
TEST_F(CliTest, RenderCommitsAllOutputsOrNone) {
  REQUIRE_PLUGIN("fourier");
  const std::string args = "-integrator fourier -D write_coefficients=true -out wc.exr --quiet" + kTiny;
  ASSERT_EQ(run(args + "--seed 1").status, 0);
  const std::string main = slurp(dir_ / "wc.exr"), coeffs = slurp(dir_ / "wc.coeffs.exr");
  ASSERT_FALSE(main.empty());
  ASSERT_FALSE(coeffs.empty());
  fs::remove(dir_ / "wc.spectral.exr");
  fs::create_directories(dir_ / "wc.spectral.exr" / "inside");
  Result r = run(args + "--seed 2");  // another seed: a different image, were it written
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("wc.spectral.exr"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(dir_ / "wc.exr"), main);
  EXPECT_EQ(slurp(dir_ / "wc.coeffs.exr"), coeffs);
  EXPECT_TRUE(fs::is_directory(dir_ / "wc.spectral.exr" / "inside"));
  EXPECT_EQ(temporaries(dir_), 0u);
}

// The summary names every output by its absolute path.
TEST_F(CliTest, SummaryPathsAreAbsolute) {
  REQUIRE_PLUGIN("fourier");
  fs::create_directories(dir_ / "sub");
  Result r = run("-integrator fourier -D write_coefficients=true -out sub/../sub/s.exr" + kTiny);
  ASSERT_EQ(r.status, 0) << r.err;
  std::smatch m;
  int outputs = 0;
  std::string text = r.out;
  std::regex line(R"(^(output|extra output) +(.*)$)", std::regex::multiline);
  for (std::sregex_iterator it(text.begin(), text.end(), line), end; it != end; ++it) {
    ++outputs;
    const std::string p = (*it)[2];
    EXPECT_TRUE(fs::path(p).is_absolute()) << p;
    EXPECT_EQ(p.find(".."), std::string::npos) << p;
    EXPECT_TRUE(fs::exists(p)) << p;
  }
  EXPECT_EQ(outputs, 3) << r.out;
}

// make-spectral-texture: a PNG cannot hold the bands (a usage error before anything is written);
// a band file that cannot be written leaves the texture and the mesh as they were.
TEST_F(CliTest, MakeSpectralTextureCommitsAllOutputsOrNone) {
  REQUIRE_PLUGIN("make-spectral-texture");
  writeText(dir_ / "chart.csv", chartCsv(24));
  writeText(dir_ / "keep.png", "an existing file");
  Result r = run("make-spectral-texture chart.csv --out keep.png --size 12x8");
  EXPECT_EQ(r.status, 2) << r.out << r.err;
  EXPECT_NE(r.err.find(".exr"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(dir_ / "keep.png"), "an existing file");

  const std::string args = "make-spectral-texture chart.csv --out t.exr --size 12x8 --bands-dir bands --plane-mesh q.vsgf";
  ASSERT_EQ(run(args).status, 0);
  ASSERT_TRUE(fs::exists(dir_ / "bands" / "band_550nm.exr"));
  const std::string tex = slurp(dir_ / "t.exr"), mesh = slurp(dir_ / "q.vsgf"), band = slurp(dir_ / "bands/band_400nm.exr");
  writeText(dir_ / "chart.csv", chartCsv(24, 0.2));  // other data
  fs::remove(dir_ / "bands" / "band_700nm.exr");
  fs::create_directories(dir_ / "bands" / "band_700nm.exr" / "inside");
  r = run(args);
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("band_700nm.exr"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(dir_ / "t.exr"), tex);
  EXPECT_EQ(slurp(dir_ / "q.vsgf"), mesh);
  EXPECT_EQ(slurp(dir_ / "bands/band_400nm.exr"), band);
  EXPECT_EQ(temporaries(dir_), 0u);
  EXPECT_EQ(r.out.find("wrote"), std::string::npos) << "nothing was written: " << r.out;
}

// --grid must match the CSV: 5x4 = 20 patches from 24 columns is an error like 7x4.
TEST_F(CliTest, MakeSpectralTextureGridMustMatchTheColumns) {
  REQUIRE_PLUGIN("make-spectral-texture");
  writeText(dir_ / "chart.csv", chartCsv(24));
  for (const char* grid : {"5x4", "7x4"}) {
    Result r = run(std::string("make-spectral-texture chart.csv --out g.exr --grid ") + grid);
    EXPECT_EQ(r.status, 1) << grid;
    EXPECT_NE(r.err.find("chart.csv:2"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("24"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "g.exr"));
  }
  EXPECT_EQ(run("make-spectral-texture chart.csv --out g.exr --grid 6x4 --size 6x4").status, 0);
  EXPECT_EQ(run("make-spectral-texture chart.csv --out g.exr --grid 4x6 --size 6x4").status, 0);
}

// convert: an unknown output format is a usage error; an output that cannot be replaced leaves
// what is there.
TEST_F(CliTest, ConvertWritesAtomically) {
  REQUIRE_PLUGIN("fourier");
  REQUIRE_PLUGIN("convert");
  ASSERT_EQ(run("-integrator fourier -D write_coefficients=true -out c.exr --quiet" + kTiny).status, 0);
  writeText(dir_ / "keep.tiff", "existing");
  Result r = run("convert c.coeffs.exr keep.tiff");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(slurp(dir_ / "keep.tiff"), "existing");
  fs::create_directories(dir_ / "o.png" / "inside");
  r = run("convert c.coeffs.exr o.png");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("o.png"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_directory(dir_ / "o.png" / "inside"));
  EXPECT_EQ(temporaries(dir_), 0u);
  EXPECT_EQ(run("convert c.coeffs.exr ok.png").status, 0);
  EXPECT_TRUE(fs::exists(dir_ / "ok.png"));
}

// compare --heatmap: a heat map that cannot be written fails before any result is printed.
TEST_F(CliTest, CompareHeatmapWritesAtomically) {
  REQUIRE_PLUGIN("compare");
  ASSERT_EQ(run("-out a.exr --quiet" + kTiny + "--seed 1").status, 0);
  ASSERT_EQ(run("-out b.exr --quiet" + kTiny + "--seed 2").status, 0);
  fs::create_directories(dir_ / "h.png" / "inside");
  Result r = run("compare a.exr b.exr --heatmap h.png");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_TRUE(fs::is_directory(dir_ / "h.png" / "inside"));
  writeText(dir_ / "keep.tiff", "existing");
  r = run("compare a.exr b.exr --heatmap keep.tiff");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(slurp(dir_ / "keep.tiff"), "existing");
  EXPECT_EQ(temporaries(dir_), 0u);
  EXPECT_EQ(run("compare a.exr b.exr --heatmap ok.png").status, 0);
  EXPECT_TRUE(fs::exists(dir_ / "ok.png"));
}

// spectrum --plot: a plot that cannot be written (missing folder, a directory in the way) fails
// before the results are printed, with exit status 1; an existing plot is left as it was.
TEST_F(CliTest, SpectrumPlotFailsBeforePrinting) {
  REQUIRE_PLUGIN("spectrum");
  const std::string spd = quote(kSrc + "/scenes/fourier/spd/cie_fl12.spd");
  Result r = run("spectrum " + spd + " --coeffs 8 --plot nodir/p.png");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("nodir"), std::string::npos) << r.err;
  fs::create_directories(dir_ / "p.png" / "inside");
  r = run("spectrum " + spd + " --coeffs 8 --plot p.png");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(temporaries(dir_), 0u);
}

// --help: exit 0, the usage on stdout, nothing on stderr — for the program and every command.
TEST_F(CliTest, HelpExitsZeroOnStdoutEverywhere) {
  for (const char* c : {"", "validate ", "convert ", "compare ", "spectrum ", "make-spectral-texture ",
                        "spectral-texture-table "}) {
    if (*c && !hasPlugin(std::string(c).substr(0, std::string(c).size() - 1))) continue;
    for (const char* h : {"--help", "-h"}) {
      Result r = run(std::string(c) + h);
      EXPECT_EQ(r.status, 0) << c << h << ": " << r.err;
      EXPECT_NE(r.out.find("usage"), std::string::npos) << c << h << ": " << r.out;
      EXPECT_EQ(r.err, "") << c << h;
    }
  }
}

// A bad command line: exit 2 and a message on stderr, for every command.
TEST_F(CliTest, BadCommandLinesExitTwoEverywhere) {
  writeText(dir_ / "chart.csv", chartCsv(24));
  const std::vector<std::string> bad = {
      "validate",
      "validate --bogus x.xml",
      "validate a.xml b.xml",
      "spectral-texture-table x.exr --coeffs 0",
      "spectral-texture-table x.exr --coeffs 8,x",
      "spectral-texture-table",
      "make-spectral-texture chart.csv --out t.exr --range 700 400",
      "make-spectral-texture chart.csv --out t.exr --range 400 abc",
      "make-spectral-texture chart.csv --out t.exr --grid 5x",
      "make-spectral-texture chart.csv --out t.exr --size 0x4",
      "make-spectral-texture chart.csv",
      "convert only_one.exr",
      "convert a.exr b.png --color nope",
      "convert a.exr b.png -gamma x",
      "compare a.exr",
      "spectrum x.spd --coefficients 65",
      "spectrum x.spd --coeffs 0",
      "-spp 0",
      "--threads=x",
      "-nosuchoption",
  };
  for (const auto& c : bad) {
    std::string cmd = c.substr(0, c.find(' '));
    if (cmd[0] != '-' && !hasPlugin(cmd)) continue;
    Result r = run(c);
    EXPECT_EQ(r.status, 2) << c << "\n" << r.out << r.err;
    EXPECT_FALSE(r.err.empty()) << c;
  }
  EXPECT_FALSE(fs::exists(dir_ / "t.exr"));
}

// Messages name an option as it was typed.
TEST_F(CliTest, MessagesNameOptionsAsTyped) {
  struct Case {
    const char* args;
    const char* named;
  };
  for (const Case& c : {Case{"--threads 0", "--threads"}, Case{"-threads 0", "-threads"}, Case{"--seed=-1", "--seed"},
                        Case{"--spp x", "--spp"}, Case{"--channels 2", "--channels"}, Case{"--cam_id 1", "--cam_id"},
                        Case{"--gamma 0", "--gamma"}}) {
    Result r = run(std::string(c.args) + " -out x.png --quiet");
    EXPECT_EQ(r.status, 2) << c.args;
    EXPECT_NE(r.err.find(std::string(c.named) + " "), std::string::npos) << c.args << ": " << r.err;
    if (std::string(c.named).rfind("--", 0) == 0)
      EXPECT_EQ(r.err.find(" " + std::string(c.named).substr(1) + " "), std::string::npos) << c.args << ": " << r.err;
  }
}

// A location is named once ("a.xml:1: ...", not "a.xml:1: a.xml:1: ...").
TEST_F(CliTest, LocationsAreNotRepeated) {
  REQUIRE_PLUGIN("validate");
  writeText(dir_ / "a.xml", "<spectra_lib><spectrum id=\"0\" name=\"s\" value=\"500 1 400 2\"/></spectra_lib>\n");
  Result r = run("validate a.xml");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("a.xml:1: spectrum wavelengths"), std::string::npos) << r.err;
  EXPECT_FALSE(std::regex_search(r.err, std::regex(R"(([^ :]+:[0-9]+): .*\1: )"))) << r.err;
}

// A damaged PNG texture: one message, no raw library line.
TEST_F(CliTest, DamagedPngIsOneMessage) {
  REQUIRE_PLUGIN("compare");
  ASSERT_EQ(run("-out good.png --quiet -spp 1 -width 32 -height 32").status, 0);
  std::string png = slurp(dir_ / "good.png");
  ASSERT_GT(png.size(), 200u);
  png[100] = char(png[100] ^ 0xff), png[150] = char(png[150] ^ 0xff);
  writeText(dir_ / "bad.png", png);
  // (read by `compare`: unused scene textures are not loaded since the loader became lenient)
  Result r = run("compare bad.png good.png");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err.find("libpng error"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bad.png: cannot"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

// validate prints the integrator as a render of the scene uses it (the Fourier M+1, explicit or
// automatic), not its defaults before preparation.
TEST_F(CliTest, ValidatePrintsTheCoefficientsTheRenderUses) {
  REQUIRE_PLUGIN("fourier");
  REQUIRE_PLUGIN("validate");
  std::string xml = slurp(kSrc + "/scenes/cornell/cornell.xml");
  const std::string old = "<integrator type=\"spectral\" />";
  ASSERT_NE(xml.find(old), std::string::npos);
  std::error_code ec;
  fs::copy(kSrc + "/scenes/cornell/spd", dir_ / "spd", fs::copy_options::recursive, ec);
  fs::copy(kSrc + "/scenes/cornell/meshes", dir_ / "meshes", fs::copy_options::recursive, ec);
  for (const char* coeffs : {"<coefficients val=\"5\"/>", ""}) {
    std::string x = xml;
    x.replace(x.find(old), old.size(), std::string("<integrator type=\"fourier\">") + coeffs + "</integrator>");
    writeText(dir_ / "f.xml", x);
    Result v = run("validate f.xml");
    ASSERT_EQ(v.status, 0) << v.err;
    Result rr = run("-in f.xml -out f.png" + kTiny);
    ASSERT_EQ(rr.status, 0) << rr.err;
    std::smatch mv, mr;
    ASSERT_TRUE(std::regex_search(v.out, mv, std::regex("M\\+1 = ([0-9]+)"))) << v.out;
    ASSERT_TRUE(std::regex_search(rr.out, mr, std::regex("M\\+1 = ([0-9]+)"))) << rr.out;
    EXPECT_EQ(mv[1], mr[1]) << "validate: " << v.out << "\nrender: " << rr.out;
    if (*coeffs) EXPECT_EQ(mv[1], "5");
  }
}

// train-fresnel --plot draws the loss curve with the project's scripts/plot_fresnel_loss.py (a PNG
// titled by the material) and leaves no temporary CSV; with --loss-csv the CSV stays.
TEST_F(CliTest, TrainFresnelPlotsTheLossWithTheProjectScript) {
  REQUIRE_PLUGIN("train-fresnel");
  if (std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "needs /usr/bin/python3 with matplotlib";
  const std::string train = "train-fresnel --scene " + quote(kSrc + "/scenes/materials/neural_thin_film.xml") +
                            " --material gold --hidden 4 --steps 20 --samples 64 --held-out 16 --batch 16"
                            " --log-every 10 --quiet -out g.hfnn --plot loss.png";
  Result r = run(train);
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_EQ(slurp(dir_ / "loss.png").substr(0, 8), "\x89PNG\r\n\x1a\n");
  EXPECT_NE(r.out.find("loss curve: loss.png"), std::string::npos) << r.out;
  size_t files = 0;
  for (auto& e : fs::directory_iterator(dir_)) files += e.path().extension() != ".txt";
  EXPECT_EQ(files, 2u) << "g.hfnn and loss.png, nothing else";
  r = run(train + " --loss-csv loss.csv");
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_EQ(slurp(dir_ / "loss.csv").rfind("step,lr,train_rms,heldout_rms,heldout_max,seconds\n", 0), 0u);
}
