// Spectral textures: band stacks, bilinear × band-linear lookup and the precomputed sRGB image. The
// EXR / band-image loaders are scene_io/image/spectral_texture_files.cpp. See docs/textures.md.
#include "hydra_core/shading/spectral_texture.h"


#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <set>

#include "hydra_core/spectra/color.h"
#include "hydra_core/film/image.h"

namespace hf {

namespace fs = std::filesystem;

namespace {

std::mutex gLogMutex;
std::function<void(const std::string&)> gLog = [](const std::string& s) { std::cerr << s << "\n"; };
std::set<std::pair<const void*, int>> gLogged;

}  // namespace

void setTextureMemoryLog(std::function<void(const std::string&)> sink) {
  std::lock_guard<std::mutex> g(gLogMutex);
  gLog = std::move(sink);
}

void logTextureMemoryOnce(const void* texture, int n, const std::string& line) {
  std::lock_guard<std::mutex> g(gLogMutex);
  if (!gLog) return;
  if (!gLogged.insert({texture, n}).second) return;
  gLog(line);
}

SpectralTexture::SpectralTexture(int w, int h, std::vector<float> lambdas, std::vector<float> values, std::string name)
    : w_(w), h_(h), lambdas_(std::move(lambdas)), values_(std::move(values)), name_(std::move(name)) {
  if (w <= 0 || h <= 0) fail(name_ + ": spectral texture size " + std::to_string(w) + "x" + std::to_string(h) + " is invalid");
  if (lambdas_.empty()) fail(name_ + ": spectral texture has no bands");
  for (size_t i = 0; i < lambdas_.size(); ++i) {
    if (!std::isfinite(lambdas_[i])) fail(name_ + ": band wavelength is not finite");
    if (i > 0 && !(lambdas_[i] > lambdas_[i - 1]))
      fail(name_ + ": band wavelengths must be strictly ascending (" + std::to_string(lambdas_[i - 1]) + " then " +
           std::to_string(lambdas_[i]) + " nm)");
  }
  const size_t B = lambdas_.size();
  if (values_.size() != size_t(w) * h * B)
    fail(name_ + ": spectral texture has " + std::to_string(values_.size()) + " values, expected " +
         std::to_string(size_t(w) * h * B));
  for (float& v : values_)
    if (!std::isfinite(v)) v = 0.0f;  // never NaN/Inf into shading
  // The sRGB image: XYZ of texel(λ)·D65(λ) on the 1 nm grid, normalised by ∫D65ȳ (constant 1 -> Y = 1),
  // exactly as SpectralParam::baseRGB does for a reflectance.
  double d65y = 0;
  for (int i = 0; i < kCieCount; ++i) d65y += ((i == 0 || i == kCieCount - 1) ? 0.5 : 1.0) * double(cieD65()[i]) * cieY()[i];
  const float norm = float(double(kCieYIntegral) / d65y);
  // Per grid wavelength: segment and weight (shared by every texel).
  std::vector<int> segI(kCieCount);
  std::vector<float> segT(kCieCount), d65v(kCieCount);
  for (int i = 0; i < kCieCount; ++i) {
    segment(kLambdaMin + float(i), segI[i], segT[i]);
    d65v[i] = cieD65()[i];
  }
  std::vector<Vec4> rgb(size_t(w) * h);
  for (size_t p = 0; p < rgb.size(); ++p) {
    const float* b = &values_[p * B];
    int idx = 0;
    Vec3 xyz = spectrumToXYZ([&](float) {
      const int i = segI[idx];
      const float t = segT[idx];
      const float v = t == 0.0f ? b[i] : b[i] + t * (b[i + 1] - b[i]);
      return v * d65v[idx++];
    });
    Vec3 c = xyzToLinearSRGB(xyz * norm);
    rgb[p] = {std::max(0.0f, c.x), std::max(0.0f, c.y), std::max(0.0f, c.z), 1.0f};
  }
  rgb_ = std::make_shared<Texture>(w, h, std::move(rgb), name_);
}

void SpectralTexture::segment(float lambda, int& i, float& t) const {
  const int B = int(lambdas_.size());
  if (B == 1 || !(lambda > lambdas_[0])) {
    i = 0;
    t = 0;
    return;
  }
  if (lambda >= lambdas_[B - 1]) {
    i = B - 1;
    t = 0;
    return;
  }
  i = int(std::upper_bound(lambdas_.begin(), lambdas_.end(), lambda) - lambdas_.begin()) - 1;
  t = (lambda - lambdas_[i]) / (lambdas_[i + 1] - lambdas_[i]);
}

float SpectralTexture::texelValue(int x, int y, float lambda) const {
  int i;
  float t;
  segment(lambda, i, t);
  const float* b = texelBands(x, y);
  return t == 0.0f ? b[i] : b[i] + t * (b[i + 1] - b[i]);
}

void SpectralTexture::sample(Vec2 uv, AddressMode mu, AddressMode mv, const float* lambda, int n, float* out,
                             bool nearest) const {
  BilinearTaps tp = bilinearTaps(uv, w_, h_, mu, mv, nearest);
  const float* a = texelBands(tp.x0, tp.y0);
  const float* b = texelBands(tp.x1, tp.y0);
  const float* c = texelBands(tp.x0, tp.y1);
  const float* d = texelBands(tp.x1, tp.y1);
  const float w00 = (1 - tp.fx) * (1 - tp.fy), w10 = tp.fx * (1 - tp.fy), w01 = (1 - tp.fx) * tp.fy, w11 = tp.fx * tp.fy;
  for (int k = 0; k < n; ++k) {
    int i;
    float t;
    segment(lambda[k], i, t);
    float v = w00 * a[i] + w10 * b[i] + w01 * c[i] + w11 * d[i];
    if (t != 0.0f) {
      const float v1 = w00 * a[i + 1] + w10 * b[i + 1] + w01 * c[i + 1] + w11 * d[i + 1];
      v += t * (v1 - v);
    }
    out[k] = v;
  }
}

}  // namespace hf
