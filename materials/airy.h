// Airy (thin-film interference) reflectance and transmittance of a stack of layers (docs/math.md (8.11)-(8.13)),
// and a coefficient-space table of any R(θ, λ [, d]) for the Fourier integrators.
//
// Stack: incident medium n₀ (real), layers 1..L (complex n_j = η_j + i k_j, thickness d_j in nm),
// exit medium (substrate) n_s (complex). Convention n + ik (e^{iδ} decays for k > 0).
//   cos θ_j = √(1 − (n₀ sin θ₀ / n_j)²)                 (complex principal root)
//   δ_j     = (4π/λ) n_j d_j cos θ_j                      (round-trip phase of layer j)
//   Fresnel amplitudes per polarisation (s, p) at each interface (docs/math.md (8.11)).
// Recursive multilayer (bottom-up): start with the last interface, r = r_{L,s}, t = t_{L,s}; then
// for the interface above each layer j:
//   r ← (r_{j−1,j} + r e^{iδ_j}) / (1 + r_{j−1,j} r e^{iδ_j}),
//   t ← t_{j−1,j} t e^{iδ_j/2} / (1 + r_{j−1,j} r e^{iδ_j}).
// L = 1 is the single-layer Airy formula (Belcour & Barla 2017 eq. 3); L = 0 is the plain Fresnel
// interface. R = ½(|r_s|² + |r_p|²), T = ½(Re(n_s cos_s)/Re(n₀ cos₀)|t_s|² +
// Re(n_s conj cos_s)/Re(n₀ conj cos₀)|t_p|²). All in double.
#pragma once
#include <complex>
#include <functional>
#include <vector>

#include "hydra_fourier/coeffs.h"

namespace hf {

using Complex = std::complex<double>;

struct AiryResult {
  double R = 0, T = 0;
};

// media[0] = incident (imaginary part ignored), media[1..L] = layers, media[L+1] = exit medium;
// thickness[j] (nm) for media j = 1..L (thickness[0] and thickness[L+1] unused). cos0 in (0, 1].
AiryResult airyStack(double lambdaNm, double cos0, const Complex* media, const double* thickness, int count);

// A coefficient table of a function f(cosθ, λ, d) → value:
//   angles θ_j = (π/2) j/(A−1), j = 0..A−1 (cos clamped ≥ 1e-3, docs/math.md (8.7)), and K thickness samples
//   d_q = dMin + (dMax − dMin) q/(K−1) (K = 1: d = dMin); every (θ_j, d_q) node is the 1 nm trapezoid
//   projection of f over 360..830 nm (hydra_fourier projectGrid). Look-ups interpolate bilinearly in
//   (θ, d) — lerping coefficient vectors is exactly the coefficients of the lerped spectrum.
class AngleThicknessTable {
 public:
  static constexpr int kAngles = 180;
  using Fn = std::function<double(double cosTheta, double lambda, double d)>;
  void build(const Fn& f, int n, double dMin = 0, double dMax = 0, int thicknessSamples = 1);
  // Several tables on the same nodes from one callable: f(cosθ, λ, d, out[count]) fills `count`
  // values per (θ, λ, d) (e.g. R and T of one Airy evaluation). Parallel over the nodes (TBB).
  using MultiFn = std::function<void(double cosTheta, double lambda, double d, double* out)>;
  static void buildMany(AngleThicknessTable* const* tables, int count, const MultiFn& f, int n, double dMin,
                        double dMax, int thicknessSamples);
  void eval(float cosTheta, float d, fourier::Coeffs& out) const;
  // Node access (tests): the stored coefficients at angle j and thickness q.
  const float* node(int j, int q) const { return &table_[(size_t(q) * kAngles + j) * n_]; }
  static double nodeCos(int j);
  double nodeThickness(int q) const { return K_ == 1 ? dMin_ : dMin_ + (dMax_ - dMin_) * q / (K_ - 1); }
  int size() const { return n_; }
  int thicknessSamples() const { return K_; }
  bool empty() const { return table_.empty(); }
  size_t memoryBytes() const { return table_.size() * sizeof(float); }

 private:
  int n_ = 0, K_ = 1;
  double dMin_ = 0, dMax_ = 0;
  std::vector<float> table_;  // [q][j][k]
};

}  // namespace hf
