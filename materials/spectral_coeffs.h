// SpectralParam -> Fourier coefficients (convention P), computed once at load/prepare time.
//   constant v           -> (v, 0, ..., 0)
//   tabulated spectrum   -> exact piecewise-linear moments (hydra_fourier projectTabulated, docs/math.md (1.6)), × scale
//   RGB                  -> trapezoid projection (docs/math.md (1.7)) of the upsampled (sigmoid) spectrum
//   textured             -> a coefficient texture: every texel's spectrum (base × upsampled texel)
//                           projected once; lookups interpolate coefficient vectors bilinearly
//                           (lerping coefficients = coefficients of the lerped spectrum, exactly).
//                           Unique texel colours are projected once.
//   spectral texture     -> each texel's band spectrum projected once (constant base:
//                           projectTabulated × constant, exact; otherwise projectGrid of
//                           base(λ)·texel(λ) on the 1 nm grid). docs/textures.md.
//   procedural texture   -> evaluated at the hit (RGB); the coefficients of base × upsampled RGB
//                           come from a lattice of kProcLattice³ RGB nodes (spaced evenly in
//                           √rgb, denser in the darks) projected once, interpolated trilinearly
//                           (an approximation of the per-lookup projection; exact at the nodes).
// Construction reports each texture's memory once (setTextureMemoryLog, spectral_texture.h).
// Wavelength-domain lookups of a textured parameter interpolate RGB before upsampling, the
// coefficient domain interpolates spectra: the two differ only inside texels of differing colour.
#pragma once
#include <memory>
#include <vector>

#include "hydra_core/spectra/spectral_param.h"
#include "hydra_fourier/coeffs.h"

namespace hf {

fourier::CoeffsD projectSpectralBase(const SpectralParam& p, int n);  // untextured base

class CoeffParam {
 public:
  CoeffParam() = default;
  CoeffParam(const SpectralParam& p, int n);
  bool textured() const { return textured_; }
  int size() const { return n_; }
  const fourier::Coeffs& base() const { return base_; }
  void eval(Vec2 uv, fourier::Coeffs& out) const { eval(TexturePoint(uv), out); }
  // At a hit (a ShadingContext): procedural textures read the whole point.
  void eval(const TexturePoint& tp, fourier::Coeffs& out) const {
    if (!textured_) {
      // n and the entries up to the padding (all that is ever read, coeffs.h), not the whole
      // 68-float storage: this runs at every BSDF evaluation.
      out.assignPadded(base_);
      return;
    }
    if (tex_.procedural)
      evalProcedural(tp, out);
    else
      evalTexture(tp.uv, out);
  }
  static constexpr int kProcLattice = 17;
  size_t memoryBytes() const { return planes_.size() * sizeof(float); }

 private:
  void evalTexture(Vec2 uv, fourier::Coeffs& out) const;
  void evalProcedural(const TexturePoint& tp, fourier::Coeffs& out) const;
  void projectProceduralLattice(const SpectralParam& p, int n);  // TextureRef::procedural set
  void projectSpectralTexture(const SpectralParam& p, int n);  // TextureRef::spectral set
  int n_ = 0;
  fourier::Coeffs base_;
  bool textured_ = false;
  int w_ = 0, h_ = 0;
  TextureRef tex_;
  std::vector<float> planes_;  // texel-major: (y*w + x)*n + k (n floats per texel, contiguous)
};

}  // namespace hf
