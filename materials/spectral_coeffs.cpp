#include "materials/spectral_coeffs.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "hydra_core/shading/spectral_texture.h"
#include "hydra_fourier/projection.h"
#include "materials/rgb_coeff_lattice.h"

#include <cstdio>
#include <string>

namespace hf {

namespace {
std::string mib(size_t bytes) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f MiB", double(bytes) / (1024.0 * 1024.0));
  return b;
}
}  // namespace

fourier::CoeffsD projectSpectralBase(const SpectralParam& p, int n) {
  switch (p.kind()) {
    case SpectralParam::Kind::Constant:
      return fourier::CoeffsD::constant(n, double(p.constantValue()) * p.scale());
    case SpectralParam::Kind::Spectrum: {
      const TabulatedSpectrum* s = p.tabulated();
      fourier::CoeffsD c = fourier::projectTabulated(s->lambdas().data(), s->values().data(),
                                                     int(s->lambdas().size()), n);
      return c * double(p.scale());
    }
    case SpectralParam::Kind::RGB:
    default:
      return fourier::projectFunction([&](double l) { return p.evalBase(float(l)); }, n);
  }
}

CoeffParam::CoeffParam(const SpectralParam& p, int n) : n_(n) {
  base_ = projectSpectralBase(p, n).cast<float>();
  if (!p.hasTexture()) return;
  textured_ = true;
  tex_ = p.texture();
  // Is the base one value over the whole range (the usual factor 1 under a texture, a grey)?
  const float b0 = p.evalBase(float(fourier::kLambdaMin));
  baseConstant_ = true;
  for (int i = 1; i < fourier::kGridCount && baseConstant_; ++i)
    baseConstant_ = p.evalBase(float(fourier::kLambdaMin + i)) == b0;
  baseValue_ = b0;
  if (tex_.spectral) {
    prepareSpectralTexture(p);
    return;
  }
  lattice_ = latticeFor(n, p.texelUsage());
  if (tex_.procedural) return;
  const Texture& t = *tex_.texture;
  logTextureMemoryOnce(tex_.texture.get(), n,
                       "texture '" + t.name() + "': " + std::to_string(t.width()) + "x" + std::to_string(t.height()) +
                           " RGBA float " + mib(t.memoryBytes()) + " as loaded; " + std::to_string(n) +
                           " coefficients at lookup (shared RGB lattice " + mib(lattice_->memoryBytes()) + ")");
}

size_t CoeffParam::latticeMemoryBytes() const { return lattice_ ? lattice_->memoryBytes() : 0; }

void CoeffParam::evalRgb(const Vec4& t, fourier::Coeffs& out) const {
  const Vec3 rgb(t.x, t.y, t.z);
  if (baseConstant_) {
    lattice_->lookup(rgb, baseValue_, out);
    return;
  }
  fourier::Coeffs up;
  lattice_->lookup(rgb, 1.0f, up);
  fourier::productInto(base_, up, out);
}

// Spectral texture: the projection of base(λ) × texel(λ) is linear in the texel's bands, so it is
// a fixed matrix applied to the bilinear blend of the bands (both interpolations are linear: the
// result is the projection of the blended spectrum, as the wavelength domain evaluates it).
// Column b of the matrix is the projection of base × (the texel spectrum of the unit band vector e_b):
// constant base: projectTabulated of e_b × the constant (exact for the piecewise-linear texel);
// otherwise projectGrid of base(λ) · hat_b(λ) on the 1 nm grid.
void CoeffParam::prepareSpectralTexture(const SpectralParam& p) {
  const SpectralTexture& st = *tex_.spectral;
  bands_ = st.bands();
  const int P = fourier::paddedSize(n_);
  bandMatrix_.assign(size_t(bands_) * P, 0.0f);
  const bool constantBase = p.kind() == SpectralParam::Kind::Constant;
  const double k0 = double(p.constantValue()) * p.scale();
  std::vector<double> lam(st.lambdas().begin(), st.lambdas().end());
  for (int b = 0; b < bands_; ++b) {
    std::vector<float> unit(size_t(bands_), 0.0f);
    unit[size_t(b)] = 1.0f;
    fourier::CoeffsD cd;
    if (constantBase) {
      std::vector<double> vals(unit.begin(), unit.end());
      cd = fourier::projectTabulated(lam.data(), vals.data(), bands_, n_) * k0;
    } else {
      const SpectralTexture hat(1, 1, st.lambdas(), unit);
      double v[fourier::kGridCount];
      for (int i = 0; i < fourier::kGridCount; ++i) {
        const float l = float(fourier::kLambdaMin + i);
        v[i] = double(p.evalBase(l)) * hat.texelValue(0, 0, l);
      }
      cd = fourier::projectGrid(v, n_);
    }
    for (int k = 0; k < n_; ++k) bandMatrix_[size_t(b) * P + k] = float(cd[k]);
  }
  logTextureMemoryOnce(&st, n_,
                       "spectral texture '" + st.name() + "': " + std::to_string(st.width()) + "x" +
                           std::to_string(st.height()) + ", " + std::to_string(bands_) + " bands: " +
                           mib(st.memoryBytes()) + " as loaded (+ sRGB image " + mib(st.rgbImage()->memoryBytes()) +
                           "); " + std::to_string(n_) + " coefficients at lookup (band matrix " + mib(memoryBytes()) +
                           ")");
}

void CoeffParam::evalSpectralTexture(Vec2 uv, fourier::Coeffs& out) const {
  const SpectralTexture& st = *tex_.spectral;
  const BilinearTaps b = bilinearTaps(tex_.transform(uv), st.width(), st.height(), tex_.modeU, tex_.modeV, tex_.nearest);
  const float* t00 = st.texelBands(b.x0, b.y0);
  const float* t10 = st.texelBands(b.x1, b.y0);
  const float* t01 = st.texelBands(b.x0, b.y1);
  const float* t11 = st.texelBands(b.x1, b.y1);
  const float w00 = (1 - b.fx) * (1 - b.fy), w10 = b.fx * (1 - b.fy), w01 = (1 - b.fx) * b.fy, w11 = b.fx * b.fy;
  out.resize(n_);
  const int P = fourier::paddedSize(n_);
  for (int band = 0; band < bands_; ++band) {
    const float v = w00 * t00[band] + w10 * t10[band] + w01 * t01[band] + w11 * t11[band];
    if (v == 0.0f) continue;
    const float* col = &bandMatrix_[size_t(band) * P];
    for (int k = 0; k < P; ++k) out.c[k] += v * col[k];
  }
}

}  // namespace hf
