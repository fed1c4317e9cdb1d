// SpectralParam -> Fourier coefficients (convention P), computed once at prepare time where the value
// is fixed and at lookup time where a texture modulates it:
//   constant v           -> (v, 0, ..., 0)
//   tabulated spectrum   -> exact piecewise-linear moments (hydra_fourier projectTabulated, docs/math.md (1.6)), × scale
//   RGB                  -> trapezoid projection (docs/math.md (1.7)) of the upsampled (sigmoid) spectrum
//   RGB texture or       -> at each lookup, the texture's RGB exactly as the wavelength domain sees it
//   procedural texture      (the texels' bilinear blend, or the procedural value at the hit), then the
//                           coefficients of its upsampled spectrum from the shared RGB lattice
//                           (materials/rgb_coeff_lattice.h), times the base: × its value when the base
//                           spectrum is constant (the usual factor 1, or a grey), otherwise the
//                           truncated product with the base's coefficients. The texture is kept as
//                           loaded: no memory per texel in the coefficient domain.
//   spectral texture     -> at each lookup, the bilinear blend of the texels' bands, times a fixed
//                           matrix (n × bands, built once) that projects a band vector: exactly the
//                           projection of base(λ) × the piecewise-linear texel spectrum (constant base:
//                           projectTabulated × constant; otherwise projectGrid of base × each band's
//                           hat function on the 1 nm grid). docs/textures.md.
// Construction reports each texture's memory once (setTextureMemoryLog, spectral_texture.h).
#pragma once
#include <memory>
#include <vector>

#include "hydra_core/spectra/spectral_param.h"
#include "hydra_fourier/coeffs.h"

namespace hf {

fourier::CoeffsD projectSpectralBase(const SpectralParam& p, int n);  // untextured base

class RgbCoeffLattice;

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
    if (tex_.spectral)
      evalSpectralTexture(tp.uv, out);
    else
      evalRgb(tex_.sample(tp), out);
  }
  // Memory this parameter holds in the coefficient domain beyond the texture itself: the band
  // matrix of a spectral texture (the shared RGB lattice is counted by latticeMemoryBytes).
  size_t memoryBytes() const { return bandMatrix_.size() * sizeof(float); }
  size_t latticeMemoryBytes() const;

 private:
  void evalRgb(const Vec4& rgb, fourier::Coeffs& out) const;
  void evalSpectralTexture(Vec2 uv, fourier::Coeffs& out) const;
  void prepareSpectralTexture(const SpectralParam& p);
  int n_ = 0;
  fourier::Coeffs base_;
  bool textured_ = false;
  bool baseConstant_ = true;  // base(λ) is one value, baseValue_ (then no product at lookup)
  float baseValue_ = 1.0f;
  TextureRef tex_;
  std::shared_ptr<const RgbCoeffLattice> lattice_;  // RGB image and procedural textures
  std::vector<float> bandMatrix_;                   // spectral textures: bands × paddedSize(n), band-major
  int bands_ = 0;
};

}  // namespace hf
