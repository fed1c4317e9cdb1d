// The Fourier coefficients (convention P, M+1 = n) of the upsampled spectrum of any RGB colour
// (rgbToSpectrum, hydra_core/spectra/color.h), looked up instead of projected: what a textured
// parameter of the Fourier path computes at every texture lookup (materials/spectral_coeffs.h), so
// that a texture stays the texels it was loaded as and costs no memory per texel beyond that.
//
// The lattice follows the sigmoid table's own parameterisation (docs/math.md (9.6)): the largest
// component l (3 sheets), its value z = rgb[l] at every second node of the table's brightness axis
// (33 nodes, denser towards 0 and 1 like the table), and the two ratios x = rgb[l+1]/z, y = rgb[l+2]/z
// at 33 nodes each, spaced evenly in √x and √y (denser towards the saturated edges, where the
// spectra change fastest). Each node holds the projection (projectGrid, 1 nm trapezoid) of the
// upsampled spectrum at that colour; a lookup interpolates the eight surrounding nodes trilinearly.
// Exact at the nodes and for exact greys (a constant spectrum); between nodes an approximation,
// measured in docs/textures.md ("Coefficients at lookup").
//
// Albedo (reflectance, RGB clamped to [0, 1]) uses the full lattice. Unbounded (emission and other
// unbounded textures) is exactly homogeneous (rgbToSpectrum: 2m · S(poly(rgb / 2m)), m = max
// component), so its lattice is the single sheet z = ½ of that form, scaled by 2m at lookup.
//
// One lattice per (n, usage) for the whole process (latticeFor; built on first use, in parallel,
// and kept): a pure function of n, shared by every texture and scene.
#pragma once
#include <memory>
#include <vector>

#include "hydra_core/base/math.h"
#include "hydra_core/spectra/color.h"
#include "hydra_fourier/coeffs.h"

namespace hf {

class RgbCoeffLattice {
 public:
  static constexpr int kRatioNodes = 33;       // nodes of x and y
  static constexpr int kBrightnessStride = 2;  // every 2nd node of the sigmoid table's z axis
  RgbCoeffLattice(int n, RGBUsage usage);
  int size() const { return n_; }
  RGBUsage usage() const { return usage_; }
  // out = s · (coefficients of rgbToSpectrum(rgb, usage)), n = size(); non-finite components count as 0.
  void lookup(const Vec3& rgb, float s, fourier::Coeffs& out) const;
  size_t memoryBytes() const { return nodes_.size() * sizeof(float); }
  size_t nodeCount() const { return nodes_.size() / size_t(stride_); }
  // The node count of a lattice of this usage (any n), without building one.
  static size_t nodeCountFor(RGBUsage usage);

 private:
  int n_, stride_;  // stride_ = paddedSize(n): floats per node (the padding is zero)
  RGBUsage usage_;
  std::vector<float> z_;  // brightness nodes (Albedo); {½} for Unbounded
  std::vector<float> nodes_;
  const float* node(int l, int k, int j, int i) const {
    return &nodes_[((size_t(l) * z_.size() + size_t(k)) * kRatioNodes * kRatioNodes + size_t(j) * kRatioNodes + size_t(i)) *
                   size_t(stride_)];
  }
};

// The shared lattice for n coefficients and a texel usage (SpectralParam::texelUsage: Albedo or
// Unbounded; Illuminant is not a texel usage and is refused). Thread-safe.
std::shared_ptr<const RgbCoeffLattice> latticeFor(int n, RGBUsage usage);

}  // namespace hf
