// rgb2spec_opt: fits the sRGB -> sigmoid-polynomial table (Jakob & Hanika 2019, docs/math.md (9.2)-(9.5)) at
// build time. The project's own implementation (Levenberg–Marquardt with an analytic Jacobian).
//
//   usage: rgb2spec_opt RES out.bin        (the build uses RES = 64)
//
// Grid: for each largest component l in {0,1,2}, z = rgb[l] at nodes scale[k] =
// smoothstep(smoothstep(k/(RES-1))), x = rgb[(l+1)%3]/z and y = rgb[(l+2)%3]/z uniform on [0,1].
// For every cell the coefficients (c0, c1, c2) of f(λ) = S(c0 λ² + c1 λ + c2) minimise the CIE76
// difference between Lab(target) and Lab(∫ f · cmf · D65 / ∫ D65 ȳ), white = XYZ of D65.
// Sweeps over k start at RES/5 from zero coefficients and warm-start every next k from the
// previous solution (upward to RES-1, then downward to 0).
//
// Quadrature: the optimiser works on a 5 nm grid (95 nodes) whose weights are the exact 1 nm
// (trapezoid) weights of cmf·D65 folded onto the 5 nm hat functions, so the integral is exact for
// spectra that are linear between 5 nm nodes (constants included: greys and white are exact). The
// tool then re-measures every cell with the full 1 nm sum and prints the max / mean ΔE76.
//
// Output file (little endian): char magic[4] = "HFS2"; uint32 version = 1; uint32 RES; uint32 0;
// float scale[RES]; float coeffs[3][RES (z)][RES (y)][RES (x)][3] with the coefficients for λ in nm.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>
#include <vector>

namespace hf {
const float* cieX();
const float* cieY();
const float* cieZ();
const float* cieD65();
}  // namespace hf

namespace {

constexpr int kCount1 = 471;  // 360..830 at 1 nm
constexpr double kLmin = 360.0, kLrange = 470.0;
constexpr int kStep = 5;
constexpr int kCount5 = (kCount1 - 1) / kStep + 1;  // 95

using V3 = std::array<double, 3>;

const V3 kWhite = {0.95047, 1.0, 1.08883};

struct Quadrature {
  int n = 0;
  std::vector<double> lam;      // normalised wavelength (λ - 360) / 470
  std::vector<V3> w;            // weights: XYZ = Σ f(λ_i) w_i, normalised so Y(white) = 1
};

// 1 nm trapezoid weights of cmf·D65, normalised by ∫ D65 ȳ.
std::vector<V3> weights1nm() {
  const float* X = hf::cieX();
  const float* Y = hf::cieY();
  const float* Z = hf::cieZ();
  const float* D = hf::cieD65();
  std::vector<V3> w(kCount1);
  double norm = 0;
  for (int i = 0; i < kCount1; ++i) {
    double t = (i == 0 || i == kCount1 - 1) ? 0.5 : 1.0;
    w[i] = {t * D[i] * X[i], t * D[i] * Y[i], t * D[i] * Z[i]};
    norm += w[i][1];
  }
  for (auto& v : w)
    for (double& c : v) c /= norm;
  return w;
}

Quadrature makeQuadrature1nm() {
  Quadrature q;
  q.n = kCount1;
  q.w = weights1nm();
  for (int i = 0; i < kCount1; ++i) q.lam.push_back(double(i) / kLrange);
  return q;
}

// Folds the 1 nm weights onto 5 nm hat functions (linear interpolation between 5 nm nodes).
Quadrature makeQuadrature5nm() {
  std::vector<V3> w1 = weights1nm();
  Quadrature q;
  q.n = kCount5;
  q.w.assign(kCount5, V3{0, 0, 0});
  for (int j = 0; j < kCount5; ++j) q.lam.push_back(double(j * kStep) / kLrange);
  for (int i = 0; i < kCount1; ++i) {
    int j = std::min(i / kStep, kCount5 - 2);
    double t = double(i - j * kStep) / kStep;
    for (int c = 0; c < 3; ++c) {
      q.w[j][c] += (1 - t) * w1[i][c];
      q.w[j + 1][c] += t * w1[i][c];
    }
  }
  return q;
}

inline double sigmoid(double x) { return 0.5 + 0.5 * x / std::sqrt(1.0 + x * x); }

double labF(double t) {
  constexpr double d = 6.0 / 29.0;
  return t > d * d * d ? std::cbrt(t) : t / (3 * d * d) + 4.0 / 29.0;
}
double labFPrime(double t) {
  constexpr double d = 6.0 / 29.0;
  return t > d * d * d ? 1.0 / (3.0 * std::cbrt(t * t)) : 1.0 / (3 * d * d);
}

V3 xyzToLab(const V3& xyz) {
  double fx = labF(xyz[0] / kWhite[0]), fy = labF(xyz[1] / kWhite[1]), fz = labF(xyz[2] / kWhite[2]);
  return {116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz)};
}

V3 srgbToXYZ(const V3& c) {
  return {0.4124564 * c[0] + 0.3575761 * c[1] + 0.1804375 * c[2],
          0.2126729 * c[0] + 0.7151522 * c[1] + 0.0721750 * c[2],
          0.0193339 * c[0] + 0.1191920 * c[1] + 0.9503041 * c[2]};
}

// XYZ of the sigmoid spectrum with coefficients c (normalised λ) and, optionally, d XYZ / d c.
V3 spectrumXYZ(const Quadrature& q, const double c[3], double J[3][3]) {
  V3 xyz{0, 0, 0};
  if (J)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) J[a][b] = 0;
  for (int i = 0; i < q.n; ++i) {
    double l = q.lam[i];
    double x = (c[0] * l + c[1]) * l + c[2];
    double r = 1.0 / std::sqrt(1.0 + x * x);
    double f = 0.5 + 0.5 * x * r;
    for (int a = 0; a < 3; ++a) xyz[a] += f * q.w[i][a];
    if (J) {
      double ds = 0.5 * r * r * r;  // S'(x)
      double dc[3] = {ds * l * l, ds * l, ds};
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) J[a][b] += q.w[i][a] * dc[b];
    }
  }
  return xyz;
}

// Residual r = Lab(target) - Lab(spectrum) and its Jacobian with respect to c (d r / d c).
double residual(const Quadrature& q, const V3& targetLab, const double c[3], double r[3], double Jr[3][3]) {
  double Jx[3][3];
  V3 xyz = spectrumXYZ(q, c, Jr ? Jx : nullptr);
  V3 lab = xyzToLab(xyz);
  for (int a = 0; a < 3; ++a) r[a] = targetLab[a] - lab[a];
  if (Jr) {
    // dLab/dXYZ
    double gx = labFPrime(xyz[0] / kWhite[0]) / kWhite[0];
    double gy = labFPrime(xyz[1] / kWhite[1]) / kWhite[1];
    double gz = labFPrime(xyz[2] / kWhite[2]) / kWhite[2];
    for (int b = 0; b < 3; ++b) {
      double dfx = gx * Jx[0][b], dfy = gy * Jx[1][b], dfz = gz * Jx[2][b];
      Jr[0][b] = -(116 * dfy);
      Jr[1][b] = -(500 * (dfx - dfy));
      Jr[2][b] = -(200 * (dfy - dfz));
    }
  }
  return r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
}

// Solves the 3x3 system A x = b (Cramer); false if singular.
bool solve3(const double A[3][3], const double b[3], double x[3]) {
  double det = A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) - A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
               A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
  if (!(std::fabs(det) > 1e-300)) return false;
  for (int k = 0; k < 3; ++k) {
    double M[3][3];
    std::memcpy(M, A, sizeof(M));
    for (int i = 0; i < 3; ++i) M[i][k] = b[i];
    x[k] = (M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
            M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0])) /
           det;
  }
  return std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2]);
}

// Levenberg–Marquardt on |r|² (docs/math.md (9.4)); c is the warm start and the result. Returns the final |r| (ΔE76).
double fit(const Quadrature& q, const V3& targetLab, double c[3]) {
  constexpr double kMaxCoeff = 1000.0;  // keeps the sigmoid argument sane for unreachable colours
  double r[3], J[3][3];
  double err = residual(q, targetLab, c, r, J);
  double mu = 1e-3;
  for (int it = 0; it < 60 && err > 1e-10; ++it) {
    // Normal equations (JᵀJ + μ diag(JᵀJ)) δ = -Jᵀ r   (r = target - model, J = dr/dc)
    double A[3][3], g[3];
    for (int a = 0; a < 3; ++a) {
      g[a] = 0;
      for (int k = 0; k < 3; ++k) g[a] -= J[k][a] * r[k];
      for (int b = 0; b < 3; ++b) {
        A[a][b] = 0;
        for (int k = 0; k < 3; ++k) A[a][b] += J[k][a] * J[k][b];
      }
    }
    bool accepted = false;
    for (int tries = 0; tries < 12; ++tries) {
      double Ad[3][3], d[3];
      std::memcpy(Ad, A, sizeof(Ad));
      for (int a = 0; a < 3; ++a) Ad[a][a] += mu * (A[a][a] + 1e-12);
      if (!solve3(Ad, g, d)) {
        mu *= 10;
        continue;
      }
      double cn[3] = {c[0] + d[0], c[1] + d[1], c[2] + d[2]};
      double m = std::max({std::fabs(cn[0]), std::fabs(cn[1]), std::fabs(cn[2])});
      if (m > kMaxCoeff)
        for (double& v : cn) v *= kMaxCoeff / m;
      double rn[3], Jn[3][3];
      double en = residual(q, targetLab, cn, rn, Jn);
      if (en < err) {
        std::memcpy(c, cn, sizeof(cn));
        std::memcpy(r, rn, sizeof(rn));
        std::memcpy(J, Jn, sizeof(Jn));
        double rel = (err - en) / err;
        err = en;
        mu = std::max(mu * 0.2, 1e-9);
        accepted = true;
        if (rel < 1e-10) it = 1 << 20;  // stalled
        break;
      }
      mu *= 10;
    }
    if (!accepted) break;
  }
  return std::sqrt(err);
}

double smoothstep(double x) { return x * x * (3.0 - 2.0 * x); }

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: rgb2spec_opt RES out.bin\n");
    return 1;
  }
  const int res = std::atoi(argv[1]);
  if (res < 3 || res > 256) {
    std::fprintf(stderr, "rgb2spec_opt: RES must be in 3..256\n");
    return 1;
  }
  auto t0 = std::chrono::steady_clock::now();
  const Quadrature q5 = makeQuadrature5nm();
  const Quadrature q1 = makeQuadrature1nm();

  std::vector<float> scale(res);
  for (int k = 0; k < res; ++k) scale[k] = float(smoothstep(smoothstep(double(k) / (res - 1))));
  const size_t cells = size_t(3) * res * res * res;
  std::vector<float> out(cells * 3, 0.0f);
  std::vector<float> err1(cells, 0.0f);

  auto index = [&](int l, int k, int j, int i) { return ((size_t(l) * res + k) * res + j) * res + i; };

  tbb::parallel_for(tbb::blocked_range<int>(0, 3 * res * res), [&](const tbb::blocked_range<int>& range) {
    for (int task = range.begin(); task < range.end(); ++task) {
      const int l = task / (res * res);
      const int j = (task / res) % res;
      const int i = task % res;
      const double x = double(i) / (res - 1), y = double(j) / (res - 1);
      auto solveAt = [&](int k, double c[3]) {
        double z = scale[k];
        V3 rgb;
        rgb[l] = z;
        rgb[(l + 1) % 3] = x * z;
        rgb[(l + 2) % 3] = y * z;
        V3 lab = xyzToLab(srgbToXYZ(rgb));
        fit(q5, lab, c);
        // Store in nm: poly(λ') with λ' = (λ - c0) c1 (docs/math.md (9.5)).
        const double c0 = kLmin, c1 = 1.0 / kLrange;
        double A = c[0], B = c[1], C = c[2];
        float* o = &out[index(l, k, j, i) * 3];
        o[0] = float(A * c1 * c1);
        o[1] = float(B * c1 - 2 * A * c0 * c1 * c1);
        o[2] = float(C - B * c0 * c1 + A * c0 * c0 * c1 * c1);
        // Re-measure with the 1 nm sum, using the stored (float, nm) coefficients.
        double cn[3];
        {
          // back to normalised λ for the 1 nm quadrature (same transform, exact in double)
          double a = o[0], b = o[1], cc = o[2];
          // poly(λ) = a λ² + b λ + cc with λ = 360 + 470 λ'
          cn[0] = a * kLrange * kLrange;
          cn[1] = (2 * a * kLmin + b) * kLrange;
          cn[2] = a * kLmin * kLmin + b * kLmin + cc;
        }
        double r[3];
        err1[index(l, k, j, i)] = float(std::sqrt(residual(q1, lab, cn, r, nullptr)));
      };
      const int start = res / 5;
      double c[3] = {0, 0, 0};
      for (int k = start; k < res; ++k) solveAt(k, c);
      c[0] = c[1] = c[2] = 0;
      for (int k = start; k >= 0; --k) solveAt(k, c);
    }
  });

  // Accuracy over the grid (1 nm re-measurement). z = 0 (black) cells are excluded: their target
  // is Lab (0,0,0), which a sigmoid only approaches.
  double maxE = 0, sumE = 0;
  size_t n = 0, over1 = 0;
  for (int l = 0; l < 3; ++l)
    for (int k = 1; k < res; ++k)
      for (int j = 0; j < res; ++j)
        for (int i = 0; i < res; ++i) {
          double e = err1[index(l, k, j, i)];
          maxE = std::max(maxE, e);
          sumE += e;
          ++n;
          if (e > 1.0) ++over1;
        }

  FILE* f = std::fopen(argv[2], "wb");
  if (!f) {
    std::fprintf(stderr, "rgb2spec_opt: cannot write %s\n", argv[2]);
    return 1;
  }
  const uint32_t header[4] = {0, 1, uint32_t(res), 0};
  bool ok = std::fwrite("HFS2", 1, 4, f) == 4 && std::fwrite(header + 1, 4, 3, f) == 3 &&
            std::fwrite(scale.data(), 4, scale.size(), f) == scale.size() &&
            std::fwrite(out.data(), 4, out.size(), f) == out.size();
  ok = (std::fclose(f) == 0) && ok;
  if (!ok) {
    std::fprintf(stderr, "rgb2spec_opt: write to %s failed\n", argv[2]);
    std::remove(argv[2]);
    return 1;
  }
  double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("rgb2spec_opt: %d^3 x 3 cells in %.1f s; dE76 (1 nm) max %.3f mean %.4f, %zu cells > 1\n", res, secs,
              maxE, sumE / double(n), over1);
  return 0;
}
