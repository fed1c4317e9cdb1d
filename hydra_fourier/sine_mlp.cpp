#include "sine_mlp.h"

#include "simd.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstdlib>
#include <cfloat>
#include <cstring>
#include <new>
#include <stdexcept>
#include <string>
#include <utility>

namespace hf::fourier {

namespace {

// SplitMix64 (Steele, Lea, Flood 2014): a counter-based generator, deterministic for a seed.
struct SplitMix64 {
  uint64_t s;
  uint64_t next() {
    uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return double(next() >> 11) * (1.0 / 9007199254740992.0); }  // [0, 1)
  double symmetric(double a) { return a * (2.0 * uniform() - 1.0); }            // U(−a, a)
};

}  // namespace

// ------------------------------------------------------------------ SineMlp

SineMlp::SineMlp(int inputs, const std::vector<int>& hidden, int outputs)
    : inputs_(inputs), outputs_(outputs), hidden_(hidden) {
  if (inputs < 1 || outputs < 1 || hidden.empty()) throw std::invalid_argument("SineMlp: bad layer sizes");
  for (int h : hidden)
    if (h < 1) throw std::invalid_argument("SineMlp: bad hidden width");
  size_t off = 0;
  for (int l = 0; l < layerCount(); ++l) {
    wOff_.push_back(off);
    off += size_t(layerIn(l)) * layerOut(l);
    bOff_.push_back(off);
    off += size_t(layerOut(l));
  }
  params_.assign(off, 0.0);
  inOffset.assign(inputs, 0.0);
  inScale.assign(inputs, 1.0);
  outOffset.assign(outputs, 0.0);
  outScale.assign(outputs, 1.0);
}

void SineMlp::initSiren(uint64_t seed, double omegaFirst, double omegaHidden) {
  SplitMix64 rng{seed};
  const int L = layerCount();
  for (int l = 0; l < L; ++l) {
    const int in = layerIn(l), out = layerOut(l);
    const bool last = l == L - 1;
    const double wBound = l == 0 ? omegaFirst / in : (last ? std::sqrt(6.0 / in) / omegaHidden : std::sqrt(6.0 / in));
    const double bBound = (l == 0 ? omegaFirst : (last ? 1.0 : omegaHidden)) / std::sqrt(double(in));
    double* w = W(l);
    for (size_t i = 0; i < size_t(in) * out; ++i) w[i] = rng.symmetric(wBound);
    double* bb = b(l);
    for (int o = 0; o < out; ++o) bb[o] = rng.symmetric(bBound);
  }
}

void SineMlp::forwardReference(const double* x, double* out) const {
  std::vector<double> a(inputs_), next;
  for (int i = 0; i < inputs_; ++i) a[i] = (x[i] - inOffset[i]) * inScale[i];
  const int L = layerCount();
  for (int l = 0; l < L; ++l) {
    const int in = layerIn(l), o = layerOut(l);
    next.assign(o, 0.0);
    const double* w = W(l);
    const double* bb = b(l);
    for (int r = 0; r < o; ++r) {
      double s = bb[r];
      for (int i = 0; i < in; ++i) s += w[size_t(r) * in + i] * a[i];
      next[r] = l == L - 1 ? s : std::sin(s);
    }
    a.swap(next);
  }
  for (int k = 0; k < outputs_; ++k) out[k] = outOffset[k] + outScale[k] * a[k];
}

void SineMlp::makeWorkspace(Workspace& ws) const {
  const int L = layerCount();
  ws.a.assign(L + 1, {});
  ws.c.assign(L, {});
  ws.a[0].assign(inputs_, 0.0);
  for (int l = 0; l < L; ++l) {
    ws.a[l + 1].assign(layerOut(l), 0.0);
    ws.c[l].assign(layerOut(l), 0.0);
  }
  int widest = std::max(inputs_, outputs_);
  for (int h : hidden_) widest = std::max(widest, h);
  ws.g.assign(widest, 0.0);
  ws.gNext.assign(widest, 0.0);
}

void SineMlp::forwardNormalised(const double* xn, Workspace& ws) const {
  const int L = layerCount();
  std::memcpy(ws.a[0].data(), xn, sizeof(double) * inputs_);
  for (int l = 0; l < L; ++l) {
    const int in = layerIn(l), o = layerOut(l);
    const double* w = W(l);
    const double* bb = b(l);
    const double* a = ws.a[l].data();
    double* z = ws.a[l + 1].data();
    for (int r = 0; r < o; ++r) {
      const double* wr = w + size_t(r) * in;
      double s = bb[r];
      for (int i = 0; i < in; ++i) s += wr[i] * a[i];
      z[r] = s;
    }
    if (l < L - 1)
      for (int r = 0; r < o; ++r) {
        ws.c[l][r] = std::cos(z[r]);
        z[r] = std::sin(z[r]);
      }
  }
}

double SineMlp::accumulateGradient(const double* xn, const double* tn, const double* wt, double scale, double* grad,
                                   Workspace& ws) const {
  forwardNormalised(xn, ws);
  const int L = layerCount();
  const double* y = ws.a[L].data();
  double loss = 0;
  double* g = ws.g.data();  // ∂loss/∂(output of layer l), walking down
  for (int k = 0; k < outputs_; ++k) {
    const double d = y[k] - tn[k];
    loss += wt[k] * d * d;
    g[k] = 2.0 * wt[k] * d * scale;
  }
  for (int l = L - 1; l >= 0; --l) {
    const int in = layerIn(l), o = layerOut(l);
    if (l < L - 1)  // through the sine: ∂a/∂z = cos z
      for (int r = 0; r < o; ++r) g[r] *= ws.c[l][r];
    const double* a = ws.a[l].data();
    const double* w = W(l);
    double* gw = grad + wOff_[l];
    double* gb = grad + bOff_[l];
    for (int r = 0; r < o; ++r) {
      const double gr = g[r];
      double* gwr = gw + size_t(r) * in;
      for (int i = 0; i < in; ++i) gwr[i] += gr * a[i];
      gb[r] += gr;
    }
    if (l > 0) {
      double* gn = ws.gNext.data();
      for (int i = 0; i < in; ++i) gn[i] = 0;
      for (int r = 0; r < o; ++r) {
        const double gr = g[r];
        const double* wr = w + size_t(r) * in;
        for (int i = 0; i < in; ++i) gn[i] += gr * wr[i];
      }
      std::swap(ws.g, ws.gNext);
      g = ws.g.data();
    }
  }
  return loss;
}

// ------------------------------------------------------------------ Adam

Adam::Adam(size_t n, double beta1, double beta2, double eps) : b1_(beta1), b2_(beta2), eps_(eps), m_(n, 0.0), v_(n, 0.0) {}

void Adam::step(double* params, const double* grad, double lr, const double* lrScale) {
  ++t_;
  const double c1 = 1.0 - std::pow(b1_, double(t_)), c2 = 1.0 - std::pow(b2_, double(t_));
  for (size_t i = 0; i < m_.size(); ++i) {
    m_[i] = b1_ * m_[i] + (1.0 - b1_) * grad[i];
    v_[i] = b2_ * v_[i] + (1.0 - b2_) * grad[i] * grad[i];
    const double mh = m_[i] / c1, vh = v_[i] / c2;
    params[i] -= lr * (lrScale ? lrScale[i] : 1.0) * mh / (std::sqrt(vh) + eps_);
  }
}

// ------------------------------------------------------------------ SineMlpEvaluator
// The forward pass itself is a dispatched kernel (kernel_table.h: sineMlpForward, one per SIMD
// level in kernels_{sse2,avx2,avx512}.cpp); this file only lays the weights out for it.

namespace {
int roundUp(int v, int m) { return (v + m - 1) / m * m; }
}  // namespace

void sineMlpSin(const float* in, float* out, int n) { kernels().sineMlpSin(in, out, n); }

void sineMlpSinAt(const KernelTable& k, const float* in, float* out, int n) { k.sineMlpSin(in, out, n); }

void sineMlpSinPiAt(const KernelTable& k, const float* in, float* out, int n) { k.sineMlpSinPi(in, out, n); }

void SineMlpEvaluator::Free::operator()(float* p) const { ::operator delete[](p, std::align_val_t(64)); }

void SineMlpEvaluator::build(const SineMlp& net, int groupSize) {
  if (groupSize < 1 || groupSize > kMaxCoefficientsPerGroup || net.outputs() % groupSize != 0)
    throw std::invalid_argument("SineMlpEvaluator: " + std::to_string(net.outputs()) + " outputs are not groups of " +
                                std::to_string(groupSize));
  if (net.inputs() < 1 || net.inputs() > 8)
    throw std::invalid_argument("SineMlpEvaluator: " + std::to_string(net.inputs()) + " inputs (1..8)");
  if (net.hidden().empty() || int(net.hidden().size()) > kSineMlpMaxLayers)
    throw std::invalid_argument("SineMlpEvaluator: " + std::to_string(net.hidden().size()) + " hidden layers (1..8)");
  for (int h : net.hidden())
    if (h > kSineMlpMaxWidth)
      throw std::invalid_argument("SineMlpEvaluator: hidden width " + std::to_string(h) + " > " +
                                  std::to_string(kSineMlpMaxWidth));
  in_ = net.inputs();
  gs_ = groupSize;
  gsPad_ = roundUp(groupSize, 4);
  groups_ = net.outputs() / groupSize;
  const int H = int(net.hidden().size());
  width_.clear();
  for (int h : net.hidden()) width_.push_back(roundUp(h, kLanes));
  // Layout: hidden layer l: W^T [inRows][width] (inRows = inputs for l = 0, else the previous
  // padded width), b [width]; output layer per group: W^T [lastWidth][gsPad], b [gsPad].
  size_t off = 0;
  wOff_.assign(H, 0);
  bOff_.assign(H, 0);
  for (int l = 0; l < H; ++l) {
    const int rows = l == 0 ? in_ : width_[l - 1];
    wOff_[l] = off;
    off += size_t(rows) * width_[l];
    bOff_[l] = off;
    off += width_[l];
  }
  const int last = width_.back();
  outW_ = off;
  off += size_t(groups_) * last * gsPad_;
  outB_ = off;
  off += size_t(groups_) * gsPad_;
  size_ = off;
  data_.reset(static_cast<float*>(::operator new[](sizeof(float) * off, std::align_val_t(64))));
  float* d = data_.get();
  std::memset(d, 0, sizeof(float) * off);
  // Hidden layers; the input normalisation folds into layer 0:
  //   W x' + b = (W·diag(s)) x + (b − W·diag(s)·offset),
  // and every hidden layer is stored divided by π: the kernels evaluate sin(π u) with u = (W a + b)/π,
  // whose reduction u − round(u) is exact (no multiply by 1/π, no Cody–Waite steps on the chain).
  constexpr double kInvPi = 0.318309886183790671537767526745;
  for (int l = 0; l < H; ++l) {
    const int in = net.layerIn(l), out = net.layerOut(l);
    const double* w = net.W(l);
    const double* bb = net.b(l);
    float* wt = d + wOff_[l];
    float* bt = d + bOff_[l];
    for (int o = 0; o < out; ++o) {
      double bias = bb[o];
      for (int i = 0; i < in; ++i) {
        double v = w[size_t(o) * in + i];
        if (l == 0) {
          v *= net.inScale[i];
          bias -= v * net.inOffset[i];
        }
        wt[size_t(i) * width_[l] + o] = float(v * kInvPi);
      }
      bt[o] = float(bias * kInvPi);
    }
  }
  // Output layer; the output denormalisation folds in: out = offset + s (W a + b).
  {
    const int l = H, in = net.layerIn(l);
    const double* w = net.W(l);
    const double* bb = net.b(l);
    for (int g = 0; g < groups_; ++g) {
      float* wt = d + outW_ + size_t(g) * last * gsPad_;
      float* bt = d + outB_ + size_t(g) * gsPad_;
      for (int k = 0; k < gs_; ++k) {
        const int o = g * gs_ + k;
        const double s = net.outScale[o];
        for (int i = 0; i < in; ++i) wt[size_t(i) * gsPad_ + k] = float(s * w[size_t(o) * in + i]);
        bt[k] = float(net.outOffset[o] + s * bb[o]);
      }
    }
  }
  plan_ = SineMlpPlan{};
  plan_.data = d;
  plan_.inputs = in_;
  plan_.hiddenLayers = H;
  for (int l = 0; l < H; ++l) plan_.width[l] = width_[l], plan_.wOff[l] = int(wOff_[l]), plan_.bOff[l] = int(bOff_[l]);
  plan_.outW = int(outW_);
  plan_.outB = int(outB_);
  plan_.groupPad = gsPad_;
  for (int i = 0; i < 8; ++i) plan_.inLo[i] = -FLT_MAX, plan_.inHi[i] = FLT_MAX;
  forward_ = kernels().sineMlpForward;
}

void SineMlpEvaluator::setInputClamp(const float* lo, const float* hi) {
  for (int i = 0; i < in_; ++i) plan_.inLo[i] = lo[i], plan_.inHi[i] = hi[i];
}

void SineMlpEvaluator::eval(const float* x, int group, float* out) const {
  assert(!empty() && group >= 0 && group < groups_);
  forward_(&plan_, x, group, out);
}

void SineMlpEvaluator::evalAt(const KernelTable& k, const float* x, int group, float* out) const {
  assert(!empty() && group >= 0 && group < groups_);
  k.sineMlpForward(&plan_, x, group, out);
}

}  // namespace hf::fourier
