// Spectral textures: every texel is a spectrum given by B band values at ascending wavelengths
// λ_0 < ... < λ_{B-1}; the texel spectrum is the piecewise-linear function through them, holding the
// end values outside [λ_0, λ_{B-1}] (as TabulatedSpectrum). See docs/textures.md.
//
// Sources (textures_lib, read by the loader):
//  * a multispectral OpenEXR with channels "S0.<λ>nm" (Fichet et al. 2021 layout, as written by
//    pbrt-v4's spectral film; decimal comma allowed: "S0.550,5nm"; other channels ignored);
//  * a set of single-band images (a folder whose file names carry the wavelength, or an explicit
//    list of <band lambda loc/>).
//
// Lookups:
//  * sample(): bilinear in space (the shared bilinearTaps footprint) of the band values linearly
//    interpolated at λ — both interpolations are linear, so their order does not matter;
//  * rgbImage(): the linear-sRGB colour of every texel spectrum as a reflectance under D65 (the
//    convention of SpectralParam::baseRGB for Albedo), precomputed at load: the RGB domain and every
//    RGB-only consumer of TextureRef::texture use it.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hydra_core/base/error.h"
#include "hydra_core/base/math.h"
#include "hydra_core/shading/texture.h"

namespace hf {

class SpectralTexture {
 public:
  // values: texel-major, (y*w + x)*B + b. lambdas strictly ascending, finite values.
  SpectralTexture(int w, int h, std::vector<float> lambdas, std::vector<float> values, std::string name = {});
  int width() const { return w_; }
  int height() const { return h_; }
  int bands() const { return int(lambdas_.size()); }
  const std::vector<float>& lambdas() const { return lambdas_; }
  const std::string& name() const { return name_; }
  const float* texelBands(int x, int y) const { return &values_[(size_t(y) * w_ + x) * lambdas_.size()]; }
  // One texel's spectrum at λ (piecewise linear, ends held).
  float texelValue(int x, int y, float lambda) const;
  // Bilinear-in-space lookup at n wavelengths (texture-space uv, as Texture::sample).
  void sample(Vec2 uv, AddressMode mu, AddressMode mv, const float* lambda, int n, float* out,
              bool nearest = false) const;
  // Linear sRGB (reflectance under D65, negative components clamped to 0), alpha 1.
  const std::shared_ptr<const Texture>& rgbImage() const { return rgb_; }
  // The band stack as held in memory (W×H×B floats).
  size_t memoryBytes() const { return values_.size() * sizeof(float); }

 private:
  int w_, h_;
  std::vector<float> lambdas_;
  std::vector<float> values_;
  std::string name_;
  std::shared_ptr<const Texture> rgb_;
  // Segment of λ: band index i and weight t of band i+1 (t = 0 and i = 0 / B-1 outside).
  void segment(float lambda, int& i, float& t) const;
};

// Texture memory report (one line per texture, at coefficient preparation). The default sink
// writes to stderr; setTextureMemoryLog(nullptr) silences it (e.g. for --quiet, tests).
void setTextureMemoryLog(std::function<void(const std::string&)> sink);
// Reports `line` once per key (a texture and coefficient count), thread-safe.
void logTextureMemoryOnce(const void* texture, int n, const std::string& line);

}  // namespace hf
