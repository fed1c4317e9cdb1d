// TabulatedSpectrum and the .spd / .csv readers, including every error case (file:line).
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "hydra_core/spectra/spectrum.h"
#include "tests/core/temp_dir.h"
#include "scene_io/hydra/spectrum_files.h"

using namespace hf;
namespace fs = std::filesystem;

namespace {
fs::path tmpDir() {
  static const fs::path d = test::processTempDir("hf_test_spectrum");
  return d;
}
std::string writeFile(const std::string& name, const std::string& text) {
  fs::path p = tmpDir() / name;
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}
// Expects loading to throw hf::Error whose message contains 'needle'.
template <class F>
void expectError(F f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no error; expected '" << needle << "'";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what() << "  (expected '" << needle << "')";
  }
}
}  // namespace

TEST(Spectrum, EvalLerpAndHold) {
  TabulatedSpectrum s({400, 500, 600}, {1, 3, 2});
  EXPECT_FLOAT_EQ(s.eval(400), 1);
  EXPECT_FLOAT_EQ(s.eval(450), 2);
  EXPECT_FLOAT_EQ(s.eval(500), 3);
  EXPECT_FLOAT_EQ(s.eval(575), 2.25f);
  EXPECT_FLOAT_EQ(s.eval(600), 2);
  EXPECT_FLOAT_EQ(s.eval(300), 1);  // outermost value held
  EXPECT_FLOAT_EQ(s.eval(900), 2);
  EXPECT_FLOAT_EQ(s.maxValue(), 3);
  TabulatedSpectrum c = TabulatedSpectrum::constant(0.7f);
  EXPECT_FLOAT_EQ(c.eval(360), 0.7f);
  EXPECT_FLOAT_EQ(c.eval(830), 0.7f);
  // Many samples: binary search agrees with a linear scan.
  std::vector<float> l, v;
  for (int i = 0; i < 100; ++i) {
    l.push_back(350.0f + 5.0f * i);
    v.push_back(float(i * i));
  }
  TabulatedSpectrum big(l, v);
  for (float x = 352.5f; x < 840; x += 5) {
    int i = int((x - 350) / 5);
    EXPECT_NEAR(big.eval(x), 0.5f * (v[i] + v[i + 1]), 1e-3) << x;
  }
}

TEST(Spectrum, ConstructorValidates) {
  expectError([] { TabulatedSpectrum({400, 500}, {1}); }, "wavelengths but");
  expectError([] { TabulatedSpectrum({}, {}); }, "no samples");
  expectError([] { TabulatedSpectrum({400, 400}, {1, 2}); }, "ascending");
  expectError([] { TabulatedSpectrum({500, 400}, {1, 2}); }, "ascending");
  expectError([] { TabulatedSpectrum({400, 500}, {1, NAN}); }, "finite");
  expectError([] { TabulatedSpectrum({400, INFINITY}, {1, 1}); }, "finite");
  expectError([] { TabulatedSpectrum({400, 400}, {1, 2}, SourceLoc{"x.spd", 7}); }, "x.spd:7:");
}

TEST(Spectrum, LoadSpd) {
  std::string p = writeFile("a.spd",
                            "# comment line\r\n"
                            "  400.0   0.5 # trailing comment\r\n"
                            "\r\n"
                            "4.5e2\t1e-1\r\n"
                            "500 +2.5E0\r\n");
  TabulatedSpectrum s = loadSpd(p);
  ASSERT_EQ(s.lambdas().size(), 3u);
  EXPECT_FLOAT_EQ(s.lambdas()[1], 450);
  EXPECT_FLOAT_EQ(s.values()[1], 0.1f);
  EXPECT_FLOAT_EQ(s.values()[2], 2.5f);
  EXPECT_EQ(s.name, "a.spd");
  EXPECT_FLOAT_EQ(loadSpectrumFile(p).eval(425), 0.3f);
}

TEST(Spectrum, LoadSpdHydraScenes) {
  TabulatedSpectrum s = loadSpd(std::string(HF_SOURCE_DIR) + "/scenes/hydracore3/data/spd/cornell_red.spd");
  EXPECT_EQ(s.lambdas().front(), 400.0f);
  EXPECT_NEAR(s.values().front(), 0.040f, 1e-6);
  TabulatedSpectrum au = loadSpectrumFile(std::string(HF_SOURCE_DIR) + "/scenes/hydracore3/data/spd/Au.eta.spd");
  EXPECT_GT(au.lambdas().size(), 50u);
}

TEST(Spectrum, LoadSpdErrors) {
  expectError([&] { loadSpd(writeFile("e1.spd", "400 1\n500 abc\n")); }, "e1.spd:2:");
  expectError([&] { loadSpd(writeFile("e1b.spd", "400 1\n500 abc\n")); }, "not a number");
  expectError([&] { loadSpd(writeFile("e2.spd", "400 1\n500 nan\n")); }, "e2.spd:2:");
  expectError([&] { loadSpd(writeFile("e3.spd", "# x\n400 1\n500 inf\n")); }, "e3.spd:3:");
  expectError([&] { loadSpd(writeFile("e4.spd", "400 1\n500 2\n450 3\n")); }, "e4.spd:3:");
  expectError([&] { loadSpd(writeFile("e4b.spd", "400 1\n500 2\n450 3\n")); }, "ascending");
  expectError([&] { loadSpd(writeFile("e5.spd", "400 1\n400 2\n")); }, "e5.spd:2: duplicate wavelength");
  expectError([&] { loadSpd(writeFile("e6.spd", "")); }, "e6.spd:1: spectrum file has no samples");
  expectError([&] { loadSpd(writeFile("e7.spd", "# only\n\n# comments\n")); }, "e7.spd:3:");
  expectError([&] { loadSpd(writeFile("e8.spd", "400 1\n500\n")); }, "e8.spd:2:");
  expectError([&] { loadSpd(writeFile("e9.spd", "400 1 2\n")); }, "e9.spd:1:");
  expectError([&] { loadSpd(writeFile("e10.spd", "400 1e999\n")); }, "e10.spd:1:");
  expectError([&] { loadSpd(writeFile("e11.spd", "400x 1\n")); }, "e11.spd:1:");
  expectError([&] { loadSpd((tmpDir() / "missing.spd").string()); }, "missing.spd: cannot open");
}

TEST(Spectrum, LoadCsv) {
  std::string p = writeFile("b.csv",
                            "wavelength_nm,first,\"second, quoted\",\"th\"\"ird\"\r\n"
                            "400,1,10,100\r\n"
                            "500, 2 ,20,2e2\r\n");
  TabulatedSpectrum a = loadCsvSpectrum(p);
  EXPECT_FLOAT_EQ(a.eval(450), 1.5f);
  EXPECT_EQ(a.name, "b.csv:first");
  EXPECT_FLOAT_EQ(loadCsvSpectrum(p, "second, quoted").eval(500), 20);
  EXPECT_FLOAT_EQ(loadCsvSpectrum(p, "th\"ird").eval(500), 200);
  EXPECT_FLOAT_EQ(loadSpectrumFile(p + ":second, quoted").eval(400), 10);
  EXPECT_FLOAT_EQ(loadSpectrumFile(p).eval(400), 1);
  // Real data: ColorChecker column with spaces in its name.
  TabulatedSpectrum cc = loadSpectrumFile(std::string(HF_SOURCE_DIR) +
                                          "/data/spectra/reflectances/colorchecker_classic_ohta1997_5nm.csv:dark skin");
  EXPECT_NEAR(cc.eval(380), 0.048f, 1e-6);
}

TEST(Spectrum, LoadCsvErrors) {
  expectError([&] { loadCsvSpectrum(writeFile("c1.csv", "")); }, "c1.csv:1: CSV file is empty");
  expectError([&] { loadCsvSpectrum(writeFile("c2.csv", "wavelength_nm,a\n")); }, "c2.csv:1: spectrum file has no samples");
  expectError([&] { loadCsvSpectrum(writeFile("c3.csv", "wavelength_nm,a\n400,1\n500,x\n")); }, "c3.csv:3:");
  expectError([&] { loadCsvSpectrum(writeFile("c4.csv", "wavelength_nm,a\n400,1\n500,NaN\n")); }, "c4.csv:3:");
  expectError([&] { loadCsvSpectrum(writeFile("c5.csv", "wavelength_nm,a\n400,1\n400,2\n")); }, "c5.csv:3: duplicate");
  expectError([&] { loadCsvSpectrum(writeFile("c6.csv", "wavelength_nm,a\n500,1\n400,2\n")); }, "c6.csv:3:");
  expectError([&] { loadCsvSpectrum(writeFile("c7.csv", "wavelength_nm,a,b\n400,1\n")); }, "c7.csv:2:");
  expectError([&] { loadCsvSpectrum(writeFile("c7b.csv", "wavelength_nm,a,b\n400,1\n"), "b"); }, "c7b.csv:2:");
  expectError([&] { loadCsvSpectrum(writeFile("c8.csv", "wavelength_nm,a\n400,1\n"), "zz"); }, "c8.csv:1: no column 'zz'");
  expectError([&] { loadCsvSpectrum(writeFile("c9.csv", "wavelength_nm\n400\n")); }, "c9.csv:1:");
  expectError([&] { loadCsvSpectrum(writeFile("c10.csv", "wavelength_nm,\"a\n400,1\n")); }, "c10.csv:1: unterminated");
  expectError([&] { loadCsvSpectrum(writeFile("c11.csv", "wavelength_nm,a\n400,\n")); }, "c11.csv:2:");
  expectError([&] { loadCsvSpectrum(writeFile("c12.csv", "wavelength_nm,a\n-inf,1\n")); }, "c12.csv:2:");
  expectError([&] { loadSpectrumFile(writeFile("c13.xyz", "1 2\n")); }, "unknown spectrum file type");
}
