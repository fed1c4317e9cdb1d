// SpectralParam: constants, RGB colours (sigmoid-upsampled) and tabulated spectra, optionally
// times an RGB texture. See spectral_param.h.
//
// Conventions (documented in docs/fourier.md, "Material and light parameters"; docs/math.md (9.8)):
//  * scale multiplies every kind (constant, rgb, spectrum) in both domains.
//  * RGB kind: the RGB domain returns the colour itself (Albedo clamped to [0,1]; Unbounded and
//    Illuminant clamped to >= 0); the Wavelengths domain returns rgbToSpectrum(colour).eval(λ).
//  * Spectrum kind: the Wavelengths domain returns spectrum(λ); the RGB domain returns baseRGB,
//    computed once: Albedo/Unbounded as the sRGB of the reflectance under D65 (normalised by
//    ∫ D65 ȳ, so a constant-1 reflectance is (1,1,1)), Illuminant as spectrumToXYZ(f) -> sRGB.
//    Negative sRGB components (out-of-gamut spectra) are clamped to 0.
//  * Texture: the RGB domain multiplies by the texel rgb, the Wavelengths domain by
//    rgbToSpectrum(texel rgb, texelUsage()).eval(λ) (Albedo: clamped to [0, 1]; emission and
//    other unbounded parameters: Unbounded, so HDR texels above 1 are kept). A procedural texture's value (evaluated at the
//    TexturePoint) is used like a texel.
//  * Spectral texture (TextureRef::spectral): the Wavelengths domain multiplies by the texel
//    spectrum (bilinear in space, linear in λ between bands); the RGB domain by the precomputed
//    linear-sRGB image (TextureRef::texture). docs/textures.md.
#include "hydra_core/spectra/spectral_param.h"

#include <algorithm>

#include "hydra_core/shading/spectral_texture.h"

namespace hf {

namespace {

double d65YIntegral() {
  static const double v = [] {
    double s = 0;
    for (int i = 0; i < kCieCount; ++i) s += ((i == 0 || i == kCieCount - 1) ? 0.5 : 1.0) * double(cieD65()[i]) * cieY()[i];
    return s;
  }();
  return v;
}

Vec3 clampRGB(const Vec3& c, RGBUsage usage) {
  Vec3 r;
  for (int i = 0; i < 3; ++i) {
    float v = std::isfinite(c[i]) ? c[i] : 0.0f;
    r[i] = usage == RGBUsage::Albedo ? clampv(v, 0.0f, 1.0f) : std::max(0.0f, v);
  }
  return r;
}

Vec3 nonNegative(const Vec3& c) {
  return {std::isfinite(c.x) ? std::max(0.0f, c.x) : 0.0f, std::isfinite(c.y) ? std::max(0.0f, c.y) : 0.0f,
          std::isfinite(c.z) ? std::max(0.0f, c.z) : 0.0f};
}

}  // namespace

SpectralParam SpectralParam::constant(float v) {
  SpectralParam p;
  p.kind_ = Kind::Constant;
  p.constant_ = v;
  p.updateBase();
  return p;
}

bool SpectralParam::fromNumbers(const std::vector<float>& v, RGBUsage usage, SpectralParam& out) {
  if (v.size() <= 1) {
    const float x = v.empty() ? 1.0f : v[0];
    out = usage == RGBUsage::Illuminant ? rgb(Vec3(x), usage) : constant(x);
  } else if (v.size() == 3 || v.size() == 4) {
    out = rgb({v[0], v[1], v[2]}, usage);
  } else {
    return false;
  }
  return true;
}

SpectralParam SpectralParam::rgb(const Vec3& linearRGB, RGBUsage usage) {
  SpectralParam p;
  p.kind_ = Kind::RGB;
  p.usage_ = usage;
  p.rgb_ = clampRGB(linearRGB, usage);
  p.rgbSpec_ = rgbToSpectrum(p.rgb_, usage);
  p.updateBase();
  return p;
}

SpectralParam SpectralParam::spectrum(std::shared_ptr<const TabulatedSpectrum> s, float scale, RGBUsage usage) {
  if (!s) fail("SpectralParam::spectrum: null spectrum");
  SpectralParam p;
  p.kind_ = Kind::Spectrum;
  p.spec_ = std::move(s);
  p.scale_ = scale;
  p.usage_ = usage;
  p.updateBase();
  return p;
}

void SpectralParam::setScale(float s) {
  scale_ = s;
  updateBase();
}

void SpectralParam::setTexture(const TextureRef& t) {
  texture_ = t;
  hasTexture_ = t.valid();
  texAverage_ = Vec3(1.0f);
  if (t.procedural) {
    Vec4 a = t.procedural->average();
    texAverage_ = Vec3(a.x, a.y, a.z);
  } else if (hasTexture_ && !t.texture->texels().empty()) {
    double s[3] = {0, 0, 0};
    for (const Vec4& v : t.texture->texels()) {
      s[0] += v.x;
      s[1] += v.y;
      s[2] += v.z;
    }
    double n = double(t.texture->texels().size());
    texAverage_ = Vec3(float(s[0] / n), float(s[1] / n), float(s[2] / n));
  }
}

void SpectralParam::updateBase() {
  switch (kind_) {
    case Kind::Constant:
      baseRGB_ = Vec3(constant_ * scale_);
      break;
    case Kind::RGB:
      baseRGB_ = rgb_ * scale_;
      break;
    case Kind::Spectrum: {
      const TabulatedSpectrum& f = *spec_;
      Vec3 xyz;
      if (usage_ == RGBUsage::Illuminant) {
        xyz = spectrumToXYZ([&](float l) { return f.eval(l); });
      } else {
        xyz = spectrumToXYZ([&](float l) { return f.eval(l) * d65(l); }) * float(double(kCieYIntegral) / d65YIntegral());
      }
      baseRGB_ = nonNegative(xyzToLinearSRGB(xyz)) * scale_;
      break;
    }
  }
}

bool SpectralParam::isBlack() const {
  if (scale_ == 0.0f) return true;
  switch (kind_) {
    case Kind::Constant:
      return constant_ == 0.0f;
    case Kind::RGB:
      return rgb_.x == 0.0f && rgb_.y == 0.0f && rgb_.z == 0.0f;
    case Kind::Spectrum:
      for (float v : spec_->values())
        if (v != 0.0f) return false;
      return true;
  }
  return false;
}

float SpectralParam::evalBase(float lambda) const {
  switch (kind_) {
    case Kind::Constant:
      return constant_ * scale_;
    case Kind::RGB:
      return rgbSpec_.eval(lambda) * scale_;
    case Kind::Spectrum:
      return spec_->eval(lambda) * scale_;
  }
  return 0.0f;
}

void SpectralParam::eval(const TexturePoint& tp, const SpectralQuery& q, float* out) const {
  const Vec2 uv = tp.uv;
  if (q.domain == SpectralQuery::RGB) {
    Vec3 c = baseRGB_;
    if (hasTexture_) {
      Vec4 t = texture_.sample(tp);
      c = c * Vec3(t.x, t.y, t.z);
    }
    for (int i = 0; i < q.n && i < 3; ++i) out[i] = c[i];
    for (int i = 3; i < q.n; ++i) out[i] = 0.0f;
    return;
  }
  switch (kind_) {
    case Kind::Constant:
      for (int i = 0; i < q.n; ++i) out[i] = constant_ * scale_;
      break;
    case Kind::Spectrum:
      if (q.gridIndex && spec_->hasGrid())
        spec_->evalGrid(q.gridIndex, q.gridFrac, q.n, out);
      else
        spec_->evalMany(q.lambda, q.n, out);
      for (int i = 0; i < q.n; ++i) out[i] *= scale_;
      break;
    default:
      for (int i = 0; i < q.n; ++i) out[i] = evalBase(q.lambda[i]);
  }
  if (hasTexture_ && texture_.spectral) {
    // Spectral texture: base(λ) × bilinear-in-space, linear-in-λ band values (no upsampling).
    float tv[64];
    for (int i0 = 0; i0 < q.n; i0 += 64) {
      const int m = std::min(64, q.n - i0);
      texture_.spectral->sample(texture_.transform(uv), texture_.modeU, texture_.modeV, q.lambda + i0, m, tv,
                                texture_.nearest);
      for (int i = 0; i < m; ++i) out[i0 + i] *= tv[i];
    }
    return;
  }
  if (hasTexture_) {
    Vec4 t = texture_.sample(tp);
    RGBSpectrum ts = rgbToSpectrum(Vec3(t.x, t.y, t.z), texelUsage());
    for (int i = 0; i < q.n; ++i) out[i] *= ts.eval(q.lambda[i]);
  }
}

// Mean of the base sRGB channels (times the mean texel when textured).
float SpectralParam::average() const {
  Vec3 c = hasTexture_ ? baseRGB_ * texAverage_ : baseRGB_;
  return (c.x + c.y + c.z) / 3.0f;
}

}  // namespace hf
