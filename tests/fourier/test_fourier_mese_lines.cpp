// MESE on line spectra and bounded MESE on reflectances and extremes (docs/fourier.md,
// "MESE on line spectra and invalid moments"): the colour of projected line spectra for every M+1
// from 4 to 64 is finite, non-negative and within a stated ΔE76 of the exact 1 nm colour;
// bounded MESE of the ColorChecker and of the extremes (0, 1, a step, a spike) stays in [0, 1]
// and within a stated ΔE of the exact colour.
#include <cstdio>
#include <functional>

#include "fourier_test_util.h"

using namespace hft;

namespace {

struct LineSpectrum {
  std::string name;
  std::vector<double> l, v;  // piecewise linear (fine sampling for Gaussians)
  int lines = 0;             // Gaussian lines (0: measured lamp)
  double sigma = 0;
};

// Gaussian lines (centre nm, relative power) of width σ, sampled every σ/20 within 8σ of a line
// and every 5 nm elsewhere (piecewise linear; projected exactly).
LineSpectrum gaussians(const std::string& name, const std::vector<std::pair<double, double>>& lines, double sigma) {
  std::vector<double> l;
  for (double x = 360; x <= 830; x += 5) l.push_back(x);
  for (auto [c, w] : lines)
    for (double x = c - 8 * sigma; x <= c + 8 * sigma; x += sigma / 20) l.push_back(x);
  std::sort(l.begin(), l.end());
  std::vector<double> u;
  for (double x : l)
    if (x >= 360 && x <= 830 && (u.empty() || x - u.back() > 1e-9)) u.push_back(x);
  LineSpectrum s{name, u, {}, int(lines.size()), sigma};
  for (double x : u) {
    double v = 0;
    for (auto [c, w] : lines) v += w * std::exp(-0.5 * (x - c) * (x - c) / (sigma * sigma));
    s.v.push_back(v);
  }
  return s;
}

std::vector<LineSpectrum> lineSpectra() {
  std::vector<LineSpectrum> r;
  for (double sigma : {0.5, 1.5, 5.0}) {
    char b[32];
    std::snprintf(b, sizeof b, " sigma %.1f", sigma);
    r.push_back(gaussians(std::string("1 line 589") + b, {{589, 1}}, sigma));
    r.push_back(gaussians(std::string("2 lines 480/620") + b, {{480, 1}, {620, 1.3}}, sigma));
    r.push_back(gaussians(std::string("3 lines 450/545/611") + b, {{450, 1}, {545, 1}, {611, 1.2}}, sigma));
  }
  Csv t = readCsv("lamps/nist_cqs74_traditional_5nm.csv");
  for (const char* n : {"LPS", "Mercury"}) r.push_back({n, t.lambda, t.col(n)});
  return r;
}

// The exact colour: the spectrum on the 1 nm grid, trapezoid (the library's reference).
XYZ exactXYZ(const LineSpectrum& s) {
  std::vector<double> g(kGridCount);
  for (int i = 0; i < kGridCount; ++i) g[i] = evalTabulated(s.l.data(), s.v.data(), int(s.l.size()), 360.0 + i);
  return cie().xyzOfGrid(g.data());
}

// The colour of the piecewise-linear spectrum itself, on its own fine sampling (trapezoid, CMFs
// interpolated linearly): what the 1 nm grid misses for lines narrower than 1 nm.
XYZ fineXYZ(const LineSpectrum& s) {
  double acc[3] = {0, 0, 0};
  auto cmfAt = [](int ch, double l) {
    const double x = std::clamp(l - 360.0, 0.0, 470.0);
    const int i = std::min(int(x), 469);
    const double f = x - i;
    return cie().cmf(ch)[i] * (1 - f) + cie().cmf(ch)[i + 1] * f;
  };
  // Fine grid: the spectrum's knots plus 0.1 nm steps (both integrands piecewise smooth).
  std::vector<double> g;
  for (double l = 360; l <= 830 + 1e-9; l += 0.1) g.push_back(l);
  g.insert(g.end(), s.l.begin(), s.l.end());
  std::sort(g.begin(), g.end());
  for (size_t i = 0; i + 1 < g.size(); ++i) {
    const double a = g[i], b = g[i + 1];
    if (b - a < 1e-12) continue;
    const double fa = evalTabulated(s.l.data(), s.v.data(), int(s.l.size()), a);
    const double fb = evalTabulated(s.l.data(), s.v.data(), int(s.l.size()), b);
    for (int ch = 0; ch < 3; ++ch) acc[ch] += 0.5 * (b - a) * (fa * cmfAt(ch, a) + fb * cmfAt(ch, b));
  }
  const double yn = cie().yNormalisation();
  return {acc[0] / yn, acc[1] / yn, acc[2] / yn};
}

// ΔE76 of an emitter colour against the exact one: both scaled by the exact Y, D65 white.
double emitterDE(const XYZ& a, const XYZ& ref) {
  const double y = ref.y;
  return deltaE76(xyzToLab({a.x / y, a.y / y, a.z / y}), xyzToLab({ref.x / y, ref.y / y, ref.z / y}));
}

}  // namespace

// The stated bounds (docs/fourier.md): for L Gaussian lines (σ 0.5–5 nm) the MESE colour
// is within ΔE76 2.5 of the exact 1 nm colour once the moments can resolve them, M+1 ≥ 2L+1 (the
// mirrored signal has 2L points on the circle), and within 1.2 from M+1 ≥ 4L+1; below that it is
// finite and non-negative (ΔE ≤ 150, like the zeroth colour of the same moments). Against the
// colour of the line itself (integrated on a 0.1 nm grid) the resolved σ ≤ 1.5 nm lines are within
// 0.3: the 1 nm reference is what is off for σ = 0.5 nm (ΔE 0.6–1.1). Low-pressure sodium: ≤ 0.2 at
// every M+1 ≥ 4. Mercury (lines and a continuum): ≤ 20 everywhere, ≤ 2.5 from M+1 = 12, ≤ 1 from 20.
// The zeroth colour of the same moments reaches ΔE 30–440 and needs M+1 = 26–50.
TEST(FourierMeseLines, ColourOfProjectedLineSpectraForEveryM) {
  for (const LineSpectrum& s : lineSpectra()) {
    const XYZ ref = exactXYZ(s), fine = fineXYZ(s);
    double worstMese = 0, worstZeroth = 0;
    int worstN = 0, shrunk = 0, fallback = 0;
    for (int n = 4; n <= 64; ++n) {
      double bound = 150, fineBound = 1e9;
      if (s.lines > 0) {
        if (n >= 2 * s.lines + 1) bound = 2.5;
        if (n >= 4 * s.lines + 1) bound = 1.2;
        if (n >= 2 * s.lines + 1 && s.sigma <= 1.5) fineBound = 0.3;
      } else if (s.name == "LPS") {
        bound = 0.2;
      } else {  // Mercury
        bound = n >= 20 ? 1.0 : n >= 12 ? 2.5 : 20.0;
      }
      CoeffsD c = projectTabulated(s.l.data(), s.v.data(), int(s.l.size()), n);
      MeseOutcome o;
      double beta = 0;
      const XYZ m = cie().xyzMese(c, &o, &beta);
      ASSERT_TRUE(std::isfinite(m.x) && std::isfinite(m.y) && std::isfinite(m.z)) << s.name << " n " << n;
      EXPECT_GE(m.x, 0.0) << s.name << " n " << n;
      EXPECT_GT(m.y, 0.0) << s.name << " n " << n;
      EXPECT_GE(m.z, 0.0) << s.name << " n " << n;
      shrunk += o == MeseOutcome::Shrunk;
      fallback += o == MeseOutcome::Fallback;
      const double e = emitterDE(m, ref);
      EXPECT_LE(e, bound) << s.name << " n " << n << " (" << meseOutcomeName(o) << ", beta " << beta << ")";
      EXPECT_LE(emitterDE(m, fine), fineBound) << s.name << " n " << n;
      if (e > worstMese && bound < 100) worstMese = e, worstN = n;
      worstZeroth = std::max(worstZeroth, emitterDE(cie().xyzZeroth(c), ref));
      // The density itself is finite and non-negative everywhere.
      Mese d(c);
      for (double l = 360; l <= 830; l += 0.5) {
        const double v = d.eval(l);
        ASSERT_TRUE(std::isfinite(v) && v >= 0) << s.name << " n " << n << " at " << l;
      }
    }
    std::printf("%-28s resolved: MESE worst dE %.3f (M+1 = %d); zeroth worst %.1f; shrunk %d, fallback %d of 61 "
                "(1 nm reference vs the line's own colour: %.2f)\n",
                s.name.c_str(), worstMese, worstN, worstZeroth, shrunk, fallback, emitterDE(ref, fine));
    EXPECT_EQ(fallback, 0) << s.name;
  }
}

// Noisy moments (a line spectrum's coefficients plus Monte Carlo-like noise, and truncated
// products): never NaN or black where c₀ > 0, shrinkage or the fallback is reported.
TEST(FourierMeseLines, NoisyAndInvalidMomentsNeverBlack) {
  const LineSpectrum s = gaussians("3 lines", {{450, 1}, {545, 1}, {611, 1.2}}, 1.5);
  uint64_t seed = 12345;
  auto rnd = [&]() {  // uniform in [-1, 1)
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    return double(seed >> 11) / double(1ull << 53) * 2 - 1;
  };
  int counts[3] = {0, 0, 0};
  for (int n : {8, 16, 28, 48, 64})
    for (double noise : {0.0, 0.01, 0.1, 0.5, 2.0})
      for (int rep = 0; rep < 20; ++rep) {
        CoeffsD c = projectTabulated(s.l.data(), s.v.data(), int(s.l.size()), n);
        for (int k = 1; k < n; ++k) c.c[k] += noise * c.c[0] * rnd();
        MeseOutcome o;
        const XYZ m = cie().xyzMese(c, &o);
        ++counts[int(o)];
        ASSERT_TRUE(std::isfinite(m.x) && std::isfinite(m.y) && std::isfinite(m.z));
        // Energy is never lost: the luminance is at least that of the linear colour's positive part
        // or, when MESE runs, positive.
        if (o != MeseOutcome::Fallback) EXPECT_GT(m.y, 0.0) << n << " " << noise;
        else EXPECT_EQ(m.y, cie().xyzZeroth(c).y);
      }
  std::printf("noisy line moments: %d exact, %d shrunk, %d linear fallback\n", counts[0], counts[1], counts[2]);
  EXPECT_GT(counts[1] + counts[2], 0);  // the noise does make some invalid
}

namespace {
// Colour of a reflectance under D65 (1 nm), normalised so that the perfect white has Y = 1.
struct D65Colour {
  std::vector<double> d65;
  double yWhite = 0;
  D65Colour() {
    Csv c = readCsv("illuminants/cie_std_illum_D65_1nm.csv");
    d65 = onGrid(c.lambda, c.cols[0]);
    yWhite = cie().xyzOfGrid(d65.data()).y;
  }
  XYZ of(const std::function<double(double)>& rho) const {
    std::vector<double> g(kGridCount);
    for (int i = 0; i < kGridCount; ++i) g[i] = rho(360.0 + i) * d65[i];
    XYZ x = cie().xyzOfGrid(g.data());
    return {x.x / yWhite, x.y / yWhite, x.z / yWhite};
  }
  static double dE(const XYZ& a, const XYZ& b) {
    const XYZ white{0.95047, 1.0, 1.08883};
    return deltaE76(xyzToLab(a, white), xyzToLab(b, white));
  }
};
}  // namespace

// Bounded MESE of reflectances: the 24 ColorChecker patches and the extremes (0, 1, a 0 → 1 step
// at 550 nm, a 1 nm spike at 589 nm) for every M+1 in 4..64: values in [0, 1] everywhere, finite,
// and the colour under D65 within the stated ΔE76 of the exact 1 nm colour (docs/fourier.md):
// ColorChecker ≤ 40 / 12 / 5 / 2 / 0.6 / 0.2 for M+1 = 4–5 / 6–7 / 8–9 / 10–11 / 12–15 / ≥ 16 (the
// truncated series of the same moments: 57 / 16 / 5.3 / 3.1 / 0.8 / 0.3); 0 and 1 exact; the
// step ≤ 0.05 at every M+1 (series: up to 124); the spike (area 1 nm, Y = 0.7 %) ≤ 16, ≤ 3 from
// M+1 = 21 and ≤ 1 from 27 (maximum entropy spreads a lone narrow peak).
TEST(FourierMeseLines, BoundedMeseOfColorCheckerAndExtremes) {
  const D65Colour d65;
  struct Refl {
    std::string name;
    std::vector<double> l, v;
  };
  std::vector<Refl> rs;
  Csv cc = readCsv("reflectances/colorchecker_classic_ohta1997_5nm.csv");
  for (size_t j = 0; j < cc.names.size(); ++j) rs.push_back({cc.names[j], cc.lambda, cc.cols[j]});
  rs.push_back({"zero", {360, 830}, {0, 0}});
  rs.push_back({"one", {360, 830}, {1, 1}});
  rs.push_back({"step 550", {360, 550, 551, 830}, {0, 0, 1, 1}});
  rs.push_back({"spike 589", {360, 588, 589, 590, 830}, {0, 0, 1, 0, 0}});
  for (const Refl& r : rs) {
    auto exact = [&](double l) { return evalTabulated(r.l.data(), r.v.data(), int(r.l.size()), l); };
    const XYZ ref = d65.of(exact);
    double worst = 0;
    int worstN = 0, shrunk = 0, fallback = 0;
    for (int n = 4; n <= 64; ++n) {
      CoeffsD c = projectTabulated(r.l.data(), r.v.data(), int(r.l.size()), n);
      BoundedMese b(c);
      shrunk += b.outcome() == MeseOutcome::Shrunk;
      fallback += b.outcome() == MeseOutcome::Fallback;
      for (double l = 360; l <= 830; l += 0.5) {
        const double v = b.eval(l);
        ASSERT_TRUE(std::isfinite(v) && v >= 0 && v <= 1) << r.name << " n " << n << " at " << l;
      }
      const XYZ x = d65.of([&](double l) { return b.eval(l); });
      const double e = D65Colour::dE(x, ref);
      double bound;
      if (r.name == "zero" || r.name == "one") bound = 1e-9;
      else if (r.name == "step 550") bound = 0.05;
      else if (r.name == "spike 589") bound = n >= 27 ? 1.0 : n >= 21 ? 3.0 : 16.0;
      else bound = n >= 16 ? 0.2 : n >= 12 ? 0.6 : n >= 10 ? 2.0 : n >= 8 ? 5.0 : n >= 6 ? 12.0 : 40.0;
      EXPECT_LE(e, bound) << r.name << " n " << n << " (" << meseOutcomeName(b.outcome()) << ", beta " << b.shrink()
                          << ")";
      if (getenv("HF_PRINT")) {
        const XYZ z = d65.of([&](double l) { return evalSeries(c, l); });
        std::printf("B %s n=%d bmese %.3f series %.3f %s %.1e\n", r.name.c_str(), n, e, D65Colour::dE(z, ref), meseOutcomeName(b.outcome()), b.shrink());
      }
      if (e > worst) worst = e, worstN = n;
    }
    std::printf("bounded MESE %-24s worst dE %.3f (M+1 = %d); shrunk %d, fallback %d of 61\n", r.name.c_str(), worst,
                worstN, shrunk, fallback);
  }
}
