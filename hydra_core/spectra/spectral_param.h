// A material or light parameter that is a spectrum in the renderer's sense: a constant, an RGB
// colour (upsampled to a smooth spectrum), or a tabulated spectrum; optionally multiplied by a
// texture (RGB texels, upsampled per lookup). It evaluates in any wavelength-style domain
// (SpectralQuery) and exposes its definition so that other representations (hydra_fourier
// coefficients) can project it once at load time.
#pragma once
#include <memory>
#include <vector>

#include "hydra_core/spectra/color.h"
#include "hydra_core/spectra/spectrum.h"
#include "hydra_core/shading/texture.h"

namespace hf {

// The channels a wavelength-style representation asks for:
//   RGB:         n = 3, out = linear sRGB values;
//   Wavelengths: n sampled wavelengths lambda[0..n-1] (nm).
struct SpectralQuery {
  enum Domain { RGB, Wavelengths } domain = Wavelengths;
  const float* lambda = nullptr;
  int n = 0;
  // Optional, precomputed once per path by the representation: the 1 nm grid cell of each
  // wavelength (gridIndex = ⌊λ − 360⌋ in 0..469, gridFrac = the remainder), so that spectra
  // tabulated on whole nanometres are looked up without any per-lookup search or conversion.
  const int* gridIndex = nullptr;
  const float* gridFrac = nullptr;
};

class SpectralParam {
 public:
  enum class Kind { Constant, RGB, Spectrum };

  SpectralParam() = default;  // constant 0
  static SpectralParam constant(float v);
  static SpectralParam rgb(const Vec3& linearRGB, RGBUsage usage);
  // usage only decides how baseRGB() is computed: Albedo/Unbounded as a reflectance under D65
  // (constant 1 -> (1,1,1)), Illuminant as an emitted radiance (spectrumToXYZ).
  static SpectralParam spectrum(std::shared_ptr<const TabulatedSpectrum> s, float scale = 1.0f,
                                RGBUsage usage = RGBUsage::Albedo);
  // A parameter given as the numbers of a scene element (its val): none (the factor 1 under a
  // texture of its own), one (a flat spectrum; for emission a grey of the RGB white, D65-shaped, so
  // that RGB and spectral renders agree on "white") or three or four (an RGB colour; a fourth number
  // is ignored). False, out untouched, for any other count.
  static bool fromNumbers(const std::vector<float>& v, RGBUsage usage, SpectralParam& out);
  void setTexture(const TextureRef& t);  // also caches the texture's mean texel (for average())
  void setScale(float s);                // recomputes baseRGB()

  Kind kind() const { return kind_; }
  float constantValue() const { return constant_; }
  const Vec3& rgbValue() const { return rgb_; }
  const RGBSpectrum& rgbSpectrum() const { return rgbSpec_; }
  RGBUsage usage() const { return usage_; }
  // How a texel's RGB is upsampled: Albedo (clamped to [0, 1]) for reflectances, Unbounded for
  // emission and other unbounded quantities (an HDR sky texture keeps its texels above 1).
  RGBUsage texelUsage() const { return usage_ == RGBUsage::Albedo ? RGBUsage::Albedo : RGBUsage::Unbounded; }
  const TabulatedSpectrum* tabulated() const { return spec_.get(); }
  float scale() const { return scale_; }
  bool hasTexture() const { return hasTexture_; }
  const TextureRef& texture() const { return texture_; }
  bool isBlack() const;

  // The untextured base value as a function of wavelength (scale included).
  float evalBase(float lambda) const;
  // Untextured base value in linear sRGB (spectra converted with spectrumToXYZ).
  Vec3 baseRGB() const { return baseRGB_; }
  // Full evaluation at a surface point: n channels into out. The TexturePoint form is what
  // materials use (procedural textures read the whole point); the uv form is for lights and
  // uv-only lookups.
  void eval(const TexturePoint& tp, const SpectralQuery& q, float* out) const;
  void eval(Vec2 uv, const SpectralQuery& q, float* out) const { eval(TexturePoint(uv), q, out); }
  // Scalar average (for light power estimates and Russian roulette heuristics).
  float average() const;

 private:
  Kind kind_ = Kind::Constant;
  float constant_ = 0;
  Vec3 rgb_;
  RGBSpectrum rgbSpec_;
  RGBUsage usage_ = RGBUsage::Albedo;
  std::shared_ptr<const TabulatedSpectrum> spec_;
  float scale_ = 1;
  Vec3 baseRGB_;
  Vec3 texAverage_{1.0f, 1.0f, 1.0f};  // mean texel rgb
  bool hasTexture_ = false;
  void updateBase();
  TextureRef texture_;
};

}  // namespace hf
