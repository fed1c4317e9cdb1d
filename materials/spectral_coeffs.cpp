#include "materials/spectral_coeffs.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <unordered_map>

#include "hydra_core/shading/spectral_texture.h"
#include "hydra_fourier/projection.h"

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
  if (tex_.procedural) {
    projectProceduralLattice(p, n);
    return;
  }
  const Texture& t = *tex_.texture;
  w_ = t.width();
  h_ = t.height();
  planes_.assign(size_t(w_) * h_ * n, 0.0f);
  if (tex_.spectral) {
    projectSpectralTexture(p, n);
    return;
  }
  // Texel spectrum = base(λ) × upsampled texel RGB (as the wavelength domain evaluates it).
  double baseGrid[fourier::kGridCount];
  for (int i = 0; i < fourier::kGridCount; ++i) baseGrid[i] = p.evalBase(float(fourier::kLambdaMin + i));
  std::unordered_map<uint64_t, std::vector<float>> cache;
  for (int y = 0; y < h_; ++y)
    for (int x = 0; x < w_; ++x) {
      Vec4 c = t.texel(x, y);
      uint32_t r, g, b;
      std::memcpy(&r, &c.x, 4);
      std::memcpy(&g, &c.y, 4);
      std::memcpy(&b, &c.z, 4);
      uint64_t key = (uint64_t(r) * 0x9E3779B97F4A7C15ull) ^ (uint64_t(g) * 0xC2B2AE3D27D4EB4Full) ^ (uint64_t(b) << 1);
      auto it = cache.find(key);
      if (it == cache.end()) {
        RGBSpectrum up = rgbToSpectrum(Vec3(c.x, c.y, c.z), p.texelUsage());
        double v[fourier::kGridCount];
        for (int i = 0; i < fourier::kGridCount; ++i) v[i] = baseGrid[i] * up.eval(float(fourier::kLambdaMin + i));
        fourier::CoeffsD cd = fourier::projectGrid(v, n);
        std::vector<float> cf(n);
        for (int k = 0; k < n; ++k) cf[k] = float(cd[k]);
        it = cache.emplace(key, std::move(cf)).first;
      }
      std::memcpy(&planes_[(size_t(y) * w_ + x) * n], it->second.data(), sizeof(float) * n);
    }
  logTextureMemoryOnce(tex_.texture.get(), n,
                       "texture '" + t.name() + "': " + std::to_string(w_) + "x" + std::to_string(h_) +
                           " RGBA float " + mib(t.memoryBytes()) + " as loaded; " + std::to_string(n) +
                           " coefficients " + mib(memoryBytes()));
}

// Spectral texture: each texel's band spectrum projected once. Constant base: projectTabulated of
// the bands (exact for the piecewise-linear texel) × the constant. Other bases: the product
// base(λ)·texel(λ) projected on the 1 nm grid (projectGrid), so that the coefficient and wavelength
// domains see the same function (docs/textures.md). Identical texels are projected once
// (a cache of at most 65536 distinct spectra, cleared when full).
void CoeffParam::projectSpectralTexture(const SpectralParam& p, int n) {
  const SpectralTexture& st = *tex_.spectral;
  const int B = st.bands();
  const bool constantBase = p.kind() == SpectralParam::Kind::Constant;
  const double k0 = double(p.constantValue()) * p.scale();
  double baseGrid[fourier::kGridCount];
  if (!constantBase)
    for (int i = 0; i < fourier::kGridCount; ++i) baseGrid[i] = p.evalBase(float(fourier::kLambdaMin + i));
  std::vector<double> lam(st.lambdas().begin(), st.lambdas().end()), vals(B);
  std::unordered_map<std::string, std::vector<float>> cache;
  for (int y = 0; y < h_; ++y)
    for (int x = 0; x < w_; ++x) {
      const float* b = st.texelBands(x, y);
      std::string key(reinterpret_cast<const char*>(b), sizeof(float) * B);
      auto it = cache.find(key);
      if (it == cache.end()) {
        // Bounded cache (a photograph-like texture has few repeats; keep memory near the planes).
        if (cache.size() >= 65536) cache.clear();
        fourier::CoeffsD cd;
        if (constantBase) {
          for (int i = 0; i < B; ++i) vals[i] = b[i];
          cd = fourier::projectTabulated(lam.data(), vals.data(), B, n) * k0;
        } else {
          double v[fourier::kGridCount];
          for (int i = 0; i < fourier::kGridCount; ++i) v[i] = baseGrid[i] * st.texelValue(x, y, float(fourier::kLambdaMin + i));
          cd = fourier::projectGrid(v, n);
        }
        std::vector<float> cf(n);
        for (int k = 0; k < n; ++k) cf[k] = float(cd[k]);
        it = cache.emplace(std::move(key), std::move(cf)).first;
      }
      std::memcpy(&planes_[(size_t(y) * w_ + x) * n], it->second.data(), sizeof(float) * n);
    }
  logTextureMemoryOnce(&st, n,
                       "spectral texture '" + st.name() + "': " + std::to_string(w_) + "x" + std::to_string(h_) + ", " +
                           std::to_string(B) + " bands: " + mib(st.memoryBytes()) + " as loaded (+ sRGB image " +
                           mib(st.rgbImage()->memoryBytes()) + "); " + std::to_string(n) + " coefficients " +
                           mib(memoryBytes()));
}

void CoeffParam::evalTexture(Vec2 uv, fourier::Coeffs& out) const {
  Vec2 t{tex_.matrix[0] * uv.x + tex_.matrix[1] * uv.y + tex_.matrix[2],
         tex_.matrix[3] * uv.x + tex_.matrix[4] * uv.y + tex_.matrix[5]};
  BilinearTaps b = bilinearTaps(t, w_, h_, tex_.modeU, tex_.modeV, tex_.nearest);
  const float* c00 = &planes_[(size_t(b.y0) * w_ + b.x0) * n_];
  const float* c10 = &planes_[(size_t(b.y0) * w_ + b.x1) * n_];
  const float* c01 = &planes_[(size_t(b.y1) * w_ + b.x0) * n_];
  const float* c11 = &planes_[(size_t(b.y1) * w_ + b.x1) * n_];
  const float w[4] = {(1 - b.fx) * (1 - b.fy), b.fx * (1 - b.fy), (1 - b.fx) * b.fy, b.fx * b.fy};
  fourier::blendTaps4(c00, c10, c01, c11, w, n_, out);  // dispatched kernel (hydra_fourier/simd.h)
}

// Procedural texture: lattice node (i, j, k) holds the coefficients of base(λ) × upsampled
// RGB (u_i², u_j², u_k²), u = node / (G − 1); planes_ is node-major like a texture's texels.
void CoeffParam::projectProceduralLattice(const SpectralParam& p, int n) {
  constexpr int G = kProcLattice;
  planes_.assign(size_t(G) * G * G * n, 0.0f);
  double baseGrid[fourier::kGridCount];
  for (int i = 0; i < fourier::kGridCount; ++i) baseGrid[i] = p.evalBase(float(fourier::kLambdaMin + i));
  for (int b = 0; b < G; ++b)
    for (int g = 0; g < G; ++g)
      for (int r = 0; r < G; ++r) {
        auto node = [](int i) {
          float u = float(i) / float(G - 1);
          return u * u;
        };
        RGBSpectrum up = rgbToSpectrum(Vec3(node(r), node(g), node(b)), RGBUsage::Albedo);
        double v[fourier::kGridCount];
        for (int i = 0; i < fourier::kGridCount; ++i) v[i] = baseGrid[i] * up.eval(float(fourier::kLambdaMin + i));
        fourier::CoeffsD cd = fourier::projectGrid(v, n);
        float* dst = &planes_[((size_t(b) * G + g) * G + r) * n];
        for (int k = 0; k < n; ++k) dst[k] = float(cd[k]);
      }
}

void CoeffParam::evalProcedural(const TexturePoint& tp, fourier::Coeffs& out) const {
  constexpr int G = kProcLattice;
  const Vec4 c = tex_.procedural->eval(tp);
  int i0[3];
  float f[3];
  const float rgb[3] = {c.x, c.y, c.z};
  for (int a = 0; a < 3; ++a) {
    float v = std::isfinite(rgb[a]) ? clampv(rgb[a], 0.0f, 1.0f) : 0.0f;
    float u = std::sqrt(v) * float(G - 1);
    int i = std::min(int(u), G - 2);
    i0[a] = i;
    f[a] = u - float(i);
  }
  out.resize(n_);
  for (int k = 0; k < n_; ++k) out.c[k] = 0.0f;
  for (int corner = 0; corner < 8; ++corner) {
    const int dr = corner & 1, dg = (corner >> 1) & 1, db = corner >> 2;
    const float w = (dr ? f[0] : 1 - f[0]) * (dg ? f[1] : 1 - f[1]) * (db ? f[2] : 1 - f[2]);
    if (w == 0.0f) continue;
    const float* src = &planes_[((size_t(i0[2] + db) * G + (i0[1] + dg)) * G + (i0[0] + dr)) * n_];
    for (int k = 0; k < n_; ++k) out.c[k] += w * src[k];
  }
}

}  // namespace hf
