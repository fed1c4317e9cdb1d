#include "materials/rgb_coeff_lattice.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>

#include <tbb/parallel_for.h>

#include "hydra_fourier/projection.h"

namespace hf {

namespace {
constexpr int G = RgbCoeffLattice::kRatioNodes;

// Node i of a ratio axis: (i / (G − 1))², i.e. evenly spaced in √ratio.
float ratioNode(int i) {
  const float u = float(i) / float(G - 1);
  return u * u;
}
// Position on a ratio axis: cell index and weight of the upper node.
void ratioCell(float ratio, int& i, float& f) {
  const float u = std::sqrt(clampv(ratio, 0.0f, 1.0f)) * float(G - 1);
  i = std::min(int(u), G - 2);
  f = u - float(i);
}
std::vector<float> brightnessNodes(RGBUsage usage) {
  if (usage != RGBUsage::Albedo) return {0.5f};  // the sheet rgb / 2m of the homogeneous Unbounded form
  std::vector<float> z;
  const SigmoidTableView t = sigmoidTable();
  for (int k = 0; k < t.res; k += RgbCoeffLattice::kBrightnessStride) z.push_back(t.scale[k]);
  if (z.back() != t.scale[t.res - 1]) z.push_back(t.scale[t.res - 1]);
  return z;
}

}  // namespace

RgbCoeffLattice::RgbCoeffLattice(int n, RGBUsage usage) : n_(n), stride_(fourier::paddedSize(n)), usage_(usage) {
  if (usage == RGBUsage::Illuminant) throw std::invalid_argument("RgbCoeffLattice: Illuminant is not a texel usage");
  z_ = brightnessNodes(usage);
  const int Z = int(z_.size());
  nodes_.assign(size_t(3) * Z * G * G * stride_, 0.0f);
  tbb::parallel_for(0, 3 * Z, [&](int lk) {
    const int l = lk / Z, k = lk % Z;
    const float z = z_[size_t(k)];
    double grid[fourier::kGridCount];
    for (int j = 0; j < G; ++j)
      for (int i = 0; i < G; ++i) {
        Vec3 rgb;
        rgb[l] = z;
        rgb[(l + 1) % 3] = z * ratioNode(i);
        rgb[(l + 2) % 3] = z * ratioNode(j);
        // The spectrum S(poly(rgb)) of the table at this colour (Albedo form; the Unbounded sheet is
        // the same function at max component ½, scaled at lookup).
        const RGBSpectrum s = rgbToSpectrum(rgb, RGBUsage::Albedo);
        for (int q = 0; q < fourier::kGridCount; ++q) grid[q] = s.eval(float(fourier::kLambdaMin + q));
        const fourier::CoeffsD c = fourier::projectGrid(grid, n_);
        float* dst = const_cast<float*>(node(l, k, j, i));
        for (int q = 0; q < n_; ++q) dst[q] = float(c.c[q]);
      }
  });
}

size_t RgbCoeffLattice::nodeCountFor(RGBUsage usage) { return size_t(3) * brightnessNodes(usage).size() * G * G; }

void RgbCoeffLattice::lookup(const Vec3& rgbIn, float s, fourier::Coeffs& out) const {
  out.resize(n_);
  Vec3 rgb;
  for (int a = 0; a < 3; ++a) rgb[a] = std::isfinite(rgbIn[a]) ? rgbIn[a] : 0.0f;
  if (usage_ == RGBUsage::Albedo) {
    for (int a = 0; a < 3; ++a) rgb[a] = clampv(rgb[a], 0.0f, 1.0f);
  } else {
    for (int a = 0; a < 3; ++a) rgb[a] = std::max(rgb[a], 0.0f);
  }
  // Exact grey: a constant spectrum (rgbToSigmoid's own special case, docs/math.md (9.7)).
  if (rgb.x == rgb.y && rgb.y == rgb.z) {
    out.c[0] = s * rgb.x;
    return;
  }
  int l = 0;
  if (rgb[1] > rgb[l]) l = 1;
  if (rgb[2] > rgb[l]) l = 2;
  const float m = rgb[l];  // > 0 (not a grey, so not black)
  int xi, yi;
  float fx, fy;
  ratioCell(rgb[(l + 1) % 3] / m, xi, fx);
  ratioCell(rgb[(l + 2) % 3] / m, yi, fy);
  int zi = 0;
  float fz = 0.0f;
  float scale = s;
  if (usage_ == RGBUsage::Albedo) {
    const int Z = int(z_.size());
    zi = int(std::upper_bound(z_.begin(), z_.end(), m) - z_.begin()) - 1;
    zi = std::clamp(zi, 0, Z - 2);
    fz = clampv((m - z_[size_t(zi)]) / (z_[size_t(zi) + 1] - z_[size_t(zi)]), 0.0f, 1.0f);
  } else {
    scale = s * 2.0f * m;  // rgbToSpectrum's Unbounded scale
  }
  const float wxy[4] = {(1 - fx) * (1 - fy), fx * (1 - fy), (1 - fx) * fy, fx * fy};
  float w[8];
  const float* taps[8];
  int count = 0;
  for (int dz = 0; dz < (fz > 0.0f ? 2 : 1); ++dz) {
    const float wz = (dz ? fz : 1.0f - fz) * scale;
    for (int c = 0; c < 4; ++c) {
      w[count] = wxy[c] * wz;
      taps[count++] = node(l, zi + dz, yi + (c >> 1), xi + (c & 1));
    }
  }
  // Σ w·node over the padded width (the nodes' padding is zero, so is out's).
  for (int t = 0; t < count; ++t) {
    const float wt = w[t];
    const float* tap = taps[t];
    for (int q = 0; q < stride_; ++q) out.c[q] += wt * tap[q];
  }
}

std::shared_ptr<const RgbCoeffLattice> latticeFor(int n, RGBUsage usage) {
  if (usage == RGBUsage::Illuminant) throw std::invalid_argument("latticeFor: Illuminant is not a texel usage");
  static std::mutex mutex;
  static std::map<std::pair<int, int>, std::shared_ptr<const RgbCoeffLattice>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[{n, int(usage)}];
  if (!slot) slot = std::make_shared<const RgbCoeffLattice>(n, usage);
  return slot;
}

}  // namespace hf
