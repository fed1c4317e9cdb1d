// MESE on smooth spectra (docs/fourier.md, "MESE on smooth spectra"): the colour of smooth emitters
// (CIE A, D65, blackbodies 2700-6500 K, the CIE phosphor LEDs) and of fluorescent lamps times each of
// the 24 ColorChecker patches, for every M+1 from 4 to 64, against the exact 1 nm colour; MESE's
// colour and the zeroth colour of the same coefficients, with the moments of the exact product and
// with the truncated product of the two projections (what a first bounce computes). HF_PRINT=1
// prints the whole table.
#include <cstdio>

#include "fourier_test_util.h"

using namespace hft;

namespace {

enum class Kind { Smooth, Led, Fluorescent };  // incandescent-like / phosphor LED / with lines

struct Emitter {
  std::string name;
  std::vector<double> g;  // 471 values, 360..830
  Kind kind = Kind::Smooth;
};

std::vector<double> planck(double T) {
  std::vector<double> g(kGridCount);
  for (int i = 0; i < kGridCount; ++i) {
    const double l = (360.0 + i) * 1e-9;
    g[i] = 1.0 / (std::pow(l, 5) * (std::exp(1.4387769e-2 / (l * T)) - 1));
  }
  const double s = g[200];
  for (double& v : g) v /= s;
  return g;
}

std::vector<Emitter> emitters() {
  std::vector<Emitter> r;
  Csv a = readCsv("illuminants/cie_std_illum_A_1nm.csv");
  r.push_back({"CIE A", onGrid(a.lambda, a.cols[0])});
  Csv d = readCsv("illuminants/cie_std_illum_D65_1nm.csv");
  r.push_back({"D65", onGrid(d.lambda, d.cols[0])});
  for (int T : {2700, 3000, 4000, 5000, 6500}) r.push_back({"blackbody " + std::to_string(T) + " K", planck(T)});
  Csv led = readCsv("illuminants/cie_illum_LED_1nm.csv");
  for (const char* n : {"LED-B1", "LED-B2", "LED-B3", "LED-B4", "LED-B5", "LED-BH1", "LED-V1"})
    r.push_back({n, onGrid(led.lambda, led.col(n)), Kind::Led});
  Csv fl = readCsv("illuminants/cie_illum_FL_1nm.csv");
  for (const char* n : {"FL2", "FL7", "FL10", "FL11", "FL12"}) r.push_back({n, onGrid(fl.lambda, fl.col(n)), Kind::Fluorescent});
  return r;
}

// One row of the table: one emitter at one n over the 24 patches.
struct Row {
  double dzMean = 0, dzMax = 0, dmMean = 0, dmMax = 0;  // ΔE76 of zeroth / MESE (relative to the lamp's white)
  double z[3] = {1, 1, 1}, m[3] = {1, 1, 1};           // Σ X, Σ Y, Σ Z over the patches / exact (zeroth, MESE)
  int shrunk = 0, fallback = 0;
  double maxBeta = 0;
};

struct Table {
  std::vector<Emitter> lamps;
  // rows[mode][lamp][n]: mode 0 = moments of the exact product, 1 = truncated product.
  std::vector<std::vector<Row>> rows[2];
  double closedVsGrid = 0;  // largest |closed form − 1 nm integral of the density| / Y, exact moments
};

const Table& table() {
  static const Table t = [] {
    Table t;
    t.lamps = emitters();
    Csv cc = readCsv("reflectances/colorchecker_classic_ohta1997_5nm.csv");
    std::vector<std::vector<double>> patches;
    std::vector<CoeffsD> patchC;
    for (size_t j = 0; j < cc.names.size(); ++j) {
      patches.push_back(onGrid(cc.lambda, cc.cols[j]));
      patchC.push_back(projectGrid(patches.back().data(), kMaxCoeffs));
    }
    for (auto& rs : t.rows) rs.assign(t.lamps.size(), std::vector<Row>(kMaxCoeffs + 1));
    for (size_t li = 0; li < t.lamps.size(); ++li) {
      const Emitter& e = t.lamps[li];
      const XYZ wE = cie().xyzOfGrid(e.g.data());
      const XYZ white{wE.x / wE.y, 1.0, wE.z / wE.y};
      std::vector<double> eg(kGridCount);
      for (int i = 0; i < kGridCount; ++i) eg[i] = e.g[i] / wE.y;
      const CoeffsD ce = projectGrid(eg.data(), kMaxCoeffs);
      std::vector<XYZ> exact;
      std::vector<CoeffsD> prodC;
      for (size_t p = 0; p < patches.size(); ++p) {
        std::vector<double> prod(kGridCount);
        for (int i = 0; i < kGridCount; ++i) prod[i] = eg[i] * patches[p][i];
        exact.push_back(cie().xyzOfGrid(prod.data()));
        prodC.push_back(projectGrid(prod.data(), kMaxCoeffs));
      }
      for (int n = 4; n <= kMaxCoeffs; ++n)
        for (int mode = 0; mode < 2; ++mode) {
          Row& r = t.rows[mode][li][n];
          double sz[3] = {}, sm[3] = {}, sx[3] = {};
          for (size_t p = 0; p < patches.size(); ++p) {
            CoeffsD c(n);
            if (mode == 0) {
              for (int k = 0; k < n; ++k) c.c[k] = prodC[p].c[k];
            } else {
              CoeffsD a(n), b(n);
              for (int k = 0; k < n; ++k) a.c[k] = ce.c[k], b.c[k] = patchC[p].c[k];
              c = product(a, b);
            }
            const XYZ z = cie().xyzZeroth(c);
            MeseOutcome o;
            double beta = 0;
            const XYZ m = cie().xyzMese(c, &o, &beta);
            r.shrunk += o == MeseOutcome::Shrunk;
            r.fallback += o == MeseOutcome::Fallback;
            r.maxBeta = std::max(r.maxBeta, beta);
            const double ez = deltaE76(xyzToLab(z, white), xyzToLab(exact[p], white));
            const double em = deltaE76(xyzToLab(m, white), xyzToLab(exact[p], white));
            r.dzMean += ez / double(patches.size()), r.dmMean += em / double(patches.size());
            r.dzMax = std::max(r.dzMax, ez), r.dmMax = std::max(r.dmMax, em);
            const double zv[3] = {z.x, z.y, z.z}, mv[3] = {m.x, m.y, m.z}, xv[3] = {exact[p].x, exact[p].y, exact[p].z};
            for (int ch = 0; ch < 3; ++ch) sz[ch] += zv[ch], sm[ch] += mv[ch], sx[ch] += xv[ch];
            if (mode == 0 && e.kind == Kind::Smooth && o == MeseOutcome::Exact && (n == 8 || n == 12 || n == 24)) {
              // The closed form (5.6) is the colour of the density itself: integrate it on the grid.
              Mese d(c);
              std::vector<double> g(kGridCount);
              for (int i = 0; i < kGridCount; ++i) g[i] = d.eval(360.0 + i);
              const XYZ xg = cie().xyzOfGrid(g.data());
              t.closedVsGrid = std::max(t.closedVsGrid, relErr(m, xg));
            }
          }
          for (int ch = 0; ch < 3; ++ch) r.z[ch] = sz[ch] / sx[ch], r.m[ch] = sm[ch] / sx[ch];
        }
    }
    return t;
  }();
  return t;
}

double worstChannel(const double* v) {
  return std::max({std::abs(v[0] - 1), std::abs(v[1] - 1), std::abs(v[2] - 1)});
}

// The automatic M's rule (integrators/fourier_choose_m.cpp) over the 24 patches with truncated
// products: the smallest n whose largest ΔE is below 1, of the zeroth colour alone (mese = false)
// or of both colours (mese = true, what color=mese uses).
int autoN(size_t lamp, bool mese) {
  const auto& rows = table().rows[1][lamp];
  for (int n = 4; n <= kMaxCoeffs; ++n)
    if (rows[n].dzMax < 1 && (!mese || rows[n].dmMax < 1)) return n;
  return kMaxCoeffs;
}

}  // namespace

// The table (docs/fourier.md, "MESE on smooth spectra", prints rows of CIE A, D65, two blackbodies
// and LED-B3; HF_PRINT=1 prints all). Stated bounds on the largest deviation of MESE's summed
// X, Y, Z from the exact sums (the image mean of a scene that shows every patch equally), by M+1:
//                      4-7    8-13   14-15   16-19   20-64
//   CIE A, D65, BB    0.28    0.06   0.007   0.003   0.0015   (zeroth: 8-13 0.025)
//   phosphor LEDs     0.60    0.40   0.04    0.03    0.025
//   fluorescent       0.55    0.08   0.02    0.045   0.03
// On the smooth emitters MESE is worse than the zeroth colour at M+1 = 8-13 (sums off by up to 6 %,
// the Z sum 2.5-5 % high at 10-12; the zeroth colour's within 2.5 %). The shrinkage toward the
// uniform spectrum never fires on the exact moments, and on the truncated products only for the
// LEDs and fluorescent lamps (β ≤ 0.32).
TEST(FourierMeseSmooth, ColourOfSmoothSpectraForEveryM) {
  const Table& t = table();
  const bool print = getenv("HF_PRINT") != nullptr;
  int shrunkTruncated = 0;
  for (size_t li = 0; li < t.lamps.size(); ++li)
    for (int mode = 0; mode < 2; ++mode) {
      const Kind kind = t.lamps[li].kind;
      if (print) std::printf("%s (%s)\n", t.lamps[li].name.c_str(), mode ? "truncated product" : "exact moments");
      for (int n = 4; n <= kMaxCoeffs; ++n) {
        const Row& r = t.rows[mode][li][n];
        if (print)
          std::printf("  M+1 %2d  dE76 mean/max zeroth %6.3f %7.3f  MESE %6.3f %7.3f | X/Y/Z zeroth %.4f %.4f %.4f  "
                      "MESE %.4f %.4f %.4f | shrunk %d fallback %d max beta %.1e\n",
                      n, r.dzMean, r.dzMax, r.dmMean, r.dmMax, r.z[0], r.z[1], r.z[2], r.m[0], r.m[1], r.m[2],
                      r.shrunk, r.fallback, r.maxBeta);
        ASSERT_TRUE(std::isfinite(r.dmMax)) << t.lamps[li].name << " n " << n;
        EXPECT_EQ(r.fallback, 0) << t.lamps[li].name << " n " << n;
        if (mode == 0 || kind == Kind::Smooth) EXPECT_EQ(r.shrunk, 0) << t.lamps[li].name << " mode " << mode << " n " << n;
        EXPECT_LE(r.maxBeta, 0.32) << t.lamps[li].name << " n " << n;
        if (mode == 1) shrunkTruncated += r.shrunk;
        static const double bounds[3][5] = {{0.28, 0.06, 0.007, 0.003, 0.0015},
                                            {0.60, 0.40, 0.04, 0.03, 0.025},
                                            {0.55, 0.08, 0.02, 0.045, 0.03}};
        const int col = n >= 20 ? 4 : n >= 16 ? 3 : n >= 14 ? 2 : n >= 8 ? 1 : 0;
        EXPECT_LE(worstChannel(r.m), bounds[int(kind)][col]) << t.lamps[li].name << " mode " << mode << " n " << n;
        if (kind == Kind::Smooth && n >= 8 && n <= 13)
          EXPECT_LE(worstChannel(r.z), 0.025) << t.lamps[li].name << " mode " << mode << " n " << n;
      }
    }
  // The bias that made color=mese cast blue on the CIE A scene at its automatic M+1 = 12 (the zeroth
  // colour's choice): MESE's Z sum at M+1 = 10-12 is 2.5-5 % high for CIE A, the zeroth colour's
  // within 1.5 %. If this changes, MESE changed: update the table in docs/fourier.md.
  for (int n : {10, 12})
    for (int mode = 0; mode < 2; ++mode) {
      const Row& r = t.rows[mode][0][n];
      EXPECT_GT(r.m[2], 1.025) << "CIE A mode " << mode << " n " << n;
      EXPECT_LT(std::abs(r.z[2] - 1), 0.015) << "CIE A mode " << mode << " n " << n;
    }
  // The closed form (5.6) is the colour of the density itself, not a quadrature artefact.
  EXPECT_LT(t.closedVsGrid, 1e-6);
  std::printf("closed-form colour vs the density integrated on the 1 nm grid: largest difference %.1e of the channel; "
              "patches shrunk on truncated products (all lamps, M+1 4-64): %d\n",
              t.closedVsGrid, shrunkTruncated);
}

// What the automatic M does about it (color=mese requires MESE's colour within target_de too):
// at that M, MESE's summed channels are within 1 % of the exact sums for CIE A, D65 and the
// blackbodies, and within the zeroth colour's own deviation at its automatic M + 0.8 % for every
// lamp; the mean ΔE over the patches is within 0.12 of the zeroth colour's at its automatic M
// (both below target_de = 1 on every patch by construction).
TEST(FourierMeseSmooth, AutomaticMForMeseKeepsTheColour) {
  const Table& t = table();
  for (size_t li = 0; li < t.lamps.size(); ++li) {
    const int nz = autoN(li, false), nm = autoN(li, true);
    const Row &rz = t.rows[1][li][nz], &rm = t.rows[1][li][nm];
    std::printf("%-17s automatic M+1 zeroth %2d, mese %2d | X/Y/Z zeroth at %2d: %.4f %.4f %.4f (dE %.3f); MESE at %2d: "
                "%.4f %.4f %.4f (dE %.3f); MESE at %2d: %.4f %.4f %.4f (dE %.3f)\n",
                t.lamps[li].name.c_str(), nz, nm, nz, rz.z[0], rz.z[1], rz.z[2], rz.dzMean, nz, rz.m[0], rz.m[1],
                rz.m[2], rz.dmMean, nm, rm.m[0], rm.m[1], rm.m[2], rm.dmMean);
    EXPECT_GE(nm, nz);
    EXPECT_LT(rm.dmMax, 1.0);
    if (t.lamps[li].kind == Kind::Smooth) EXPECT_LE(worstChannel(rm.m), 0.01) << t.lamps[li].name;
    EXPECT_LE(worstChannel(rm.m), worstChannel(rz.z) + 0.008) << t.lamps[li].name;
    EXPECT_LE(rm.dmMean, rz.dzMean + 0.12) << t.lamps[li].name;
  }
}
