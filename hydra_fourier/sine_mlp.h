// A small multilayer perceptron with sine activations (SIREN: Sitzmann, Martel, Bergman, Lindell,
// Wetzstein 2020, "Implicit Neural Representations with Periodic Activation Functions"), used as a
// compact surrogate of a smooth tabulated function: the neural Fresnel networks of
// materials/neural_fresnel.h (angle and material parameters -> M+1 Fourier coefficients).
// Pure math: no dependency on hydra_core, no threads, no I/O.
//
// The function (docs/math.md (16.1); the first-layer and hidden-layer frequencies ω0 are folded into the stored weights,
// sin(ω0 (W a + b)) = sin(W' a + b') with W' = ω0 W, b' = ω0 b):
//   x'_i  = (x_i − inOffset_i) · inScale_i                 normalised input (≈ [−1, 1])
//   a_0   = x'
//   a_l   = sin(W_l a_{l−1} + b_l),   l = 1..L              hidden layers, widths hidden[l−1]
//   y     = W_{L+1} a_L + b_{L+1}                           linear output layer
//   out_k = outOffset_k + outScale_k · y_k
// W_l is row-major [out][in]; all parameters sit in one flat vector (layer l: W_l then b_l).
//
// SineMlp           the parameters in double; the scalar reference forward pass (std::sin); SIREN
//                   initialisation; per-sample back-propagation of a weighted squared error
//                   (training); Adam.
// SineMlpEvaluator  the float inference form: normalisation folded into the first and last layers,
//                   weights transposed to [in][out] and padded to 16 lanes, outputs in groups (a
//                   group = one block of coefficients, e.g. R or T; only the requested group's rows
//                   are computed), sines by a range-reduced odd polynomial. The forward pass is a
//                   kernel of the SIMD dispatch (simd.h; kernel_table.h: sineMlpForward): SSE2 (the
//                   x86-64 baseline, 4 lanes), AVX2+FMA (8 lanes) or AVX-512 (16 lanes, masked
//                   output packet), chosen once at run time and capped by HF_SIMD.
// The activation (sineMlpSinPi): the hidden layers are stored divided by π, so the kernels evaluate
// sin(π u) = (−1)^k p(u − k), k = round(u) (docs/math.md (16.3)), the reduction exact; p the odd degree-9 near-minimax
// polynomial of sin(πf) on [−1/2, 1/2]; |error| < 3e-7 for |u| ≤ 64 at every level. The series
// sine (sineMlpSin): k = round(x/π), r = x − kπ (Cody–Waite), sin x = (−1)^k p(r), p the odd
// degree-9 fit on [−π/2, π/2]; < 3e-7 for |x| ≤ π, < 5e-7 for |x| ≤ 200 (tests/materials/
// test_neural_fresnel.cpp). The forward pass itself is hydra_fourier/sine_mlp_kernel.inc, compiled
// once per level.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "kernel_table.h"

namespace hf::fourier {

class SineMlp {
 public:
  SineMlp() = default;
  // inputs ≥ 1, hidden widths ≥ 1 (at least one hidden layer), outputs ≥ 1. Parameters zero,
  // normalisation identity.
  SineMlp(int inputs, const std::vector<int>& hidden, int outputs);

  int inputs() const { return inputs_; }
  int outputs() const { return outputs_; }
  const std::vector<int>& hidden() const { return hidden_; }
  int layerCount() const { return int(hidden_.size()) + 1; }  // weight layers (hidden + output)
  int layerIn(int l) const { return l == 0 ? inputs_ : hidden_[l - 1]; }
  int layerOut(int l) const { return l == int(hidden_.size()) ? outputs_ : hidden_[l]; }
  size_t parameterCount() const { return params_.size(); }  // weights and biases (not the normalisation)

  std::vector<double>& parameters() { return params_; }
  const std::vector<double>& parameters() const { return params_; }
  double* W(int l) { return params_.data() + wOff_[l]; }
  const double* W(int l) const { return params_.data() + wOff_[l]; }
  double* b(int l) { return params_.data() + bOff_[l]; }
  const double* b(int l) const { return params_.data() + bOff_[l]; }
  size_t weightOffset(int l) const { return wOff_[l]; }
  size_t biasOffset(int l) const { return bOff_[l]; }

  std::vector<double> inOffset, inScale;    // size inputs
  std::vector<double> outOffset, outScale;  // size outputs

  // SIREN initialisation (folded): layer 1 W ~ ω_first·U(−1/in, 1/in); hidden layers
  // W ~ U(−√(6/in), √(6/in)) (= ω_hidden·U(±√(6/in)/ω_hidden)); output layer W ~ U(±√(6/in)/ω_hidden);
  // biases ω·U(±1/√in) (1/√in for the output layer). Deterministic for a seed (SplitMix64).
  void initSiren(uint64_t seed, double omegaFirst, double omegaHidden);

  // Reference forward pass in double (std::sin), raw inputs -> denormalised outputs (all of them).
  void forwardReference(const double* x, double* out) const;

  // Training: per-sample state, one per thread.
  struct Workspace {
    std::vector<std::vector<double>> a;  // a[0] = x', a[l] = activations of hidden layer l, a[L+1] = y
    std::vector<std::vector<double>> c;  // cos of the hidden pre-activations
    std::vector<double> g, gNext;        // back-propagated gradients
  };
  void makeWorkspace(Workspace& ws) const;
  // Forward in normalised units (xn = x', returns y in ws.a.back()).
  void forwardNormalised(const double* xn, Workspace& ws) const;
  // loss = Σ_k wt_k (y_k − tn_k)² for one sample in normalised units (xn = x', tn = normalised
  // target); adds scale · ∂loss/∂θ to grad (parameterCount entries); returns the loss.
  double accumulateGradient(const double* xn, const double* tn, const double* wt, double scale, double* grad,
                            Workspace& ws) const;

 private:
  int inputs_ = 0, outputs_ = 0;
  std::vector<int> hidden_;
  std::vector<double> params_;
  std::vector<size_t> wOff_, bOff_;
};

// Adam (Kingma & Ba 2015) with bias correction, on a flat parameter vector; lrScale (optional,
// one per parameter) multiplies the learning rate (SineMlp trains in folded form: the hidden
// layers' rates are scaled by their ω0, which is the same as training the unfolded weights).
class Adam {
 public:
  explicit Adam(size_t n, double beta1 = 0.9, double beta2 = 0.999, double eps = 1e-12);
  void step(double* params, const double* grad, double lr, const double* lrScale = nullptr);
  long steps() const { return t_; }

 private:
  double b1_, b2_, eps_;
  long t_ = 0;
  std::vector<double> m_, v_;
};

// The inference form of a SineMlp (see the top of this file): one aligned buffer of float weights.
// Movable, not copyable.
class SineMlpEvaluator {
 public:
  static constexpr int kLanes = kSineMlpLanes;        // padding of every hidden layer width
  static constexpr int kMaxCoefficientsPerGroup = 64;  // group size limit
  // outputs = groups × groupSize; groupSize 1..64; inputs 1..8; 1..8 hidden layers of width ≤ 128.
  // Takes the forward-pass kernel of the SIMD level in use (simd.h: kernels()).
  void build(const SineMlp& net, int groupSize);
  // The forward pass clamps input i to [lo[i], hi[i]] (raw units) before anything else; build()
  // sets ±FLT_MAX (no clamping).
  void setInputClamp(const float* lo, const float* hi);
  bool empty() const { return in_ == 0; }
  int inputs() const { return in_; }
  int groupSize() const { return gs_; }
  int groups() const { return groups_; }
  // out[0 .. groupSize) = outputs [group·groupSize, (group+1)·groupSize) at the raw input x
  // (clamped, setInputClamp);
  // out must be 16-byte aligned and hold paddedGroupSize() floats (multiple of 4); the padded
  // entries are written as 0, nothing beyond them is written.
  void eval(const float* x, int group, float* out) const;
  // The same with the kernel of a given level's table (simd.h: kernelsFor; tests and benchmarks).
  void evalAt(const KernelTable& k, const float* x, int group, float* out) const;
  int paddedGroupSize() const { return gsPad_; }
  // Bytes of the resident weights (padded), the number that counts as the network's memory.
  size_t memoryBytes() const { return size_ * sizeof(float); }

 private:
  struct Free {
    void operator()(float* p) const;
  };
  int in_ = 0, gs_ = 0, gsPad_ = 0, groups_ = 0;
  std::vector<int> width_;           // padded widths of the hidden layers
  std::vector<size_t> wOff_, bOff_;  // hidden layers
  size_t outW_ = 0, outB_ = 0;       // output layer: [group][in][gsPad], [group][gsPad]
  std::unique_ptr<float[], Free> data_;
  size_t size_ = 0;
  SineMlpPlan plan_{};
  void (*forward_)(const SineMlpPlan*, const float*, int, float*) = nullptr;
};

// The vectorised sine of SineMlpEvaluator on n floats (n a multiple of 8; in may equal out), at
// the SIMD level in use, or with a given level's table (tests: the accuracy bound at each level).
void sineMlpSin(const float* in, float* out, int n);
void sineMlpSinAt(const KernelTable& k, const float* in, float* out, int n);
// sin(π u), the activation of the forward pass (the hidden layers are stored divided by π), with a
// given level's table (tests).
void sineMlpSinPiAt(const KernelTable& k, const float* in, float* out, int n);

}  // namespace hf::fourier
