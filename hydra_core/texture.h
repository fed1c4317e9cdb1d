// Textures: RGBA float texels (linear), bilinear lookup with wrap/clamp addressing.
// .image4ub (8-byte header: int32 width, height; then RGBA8) and, through OpenImageIO, PNG/JPEG/EXR.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "error.h"
#include "math.h"

namespace hf {

enum class AddressMode { Wrap, Clamp, Mirror };

class SpectralTexture;  // spectral_texture.h: per-texel band spectra

class Texture {
 public:
  Texture(int w, int h, std::vector<Vec4> texels, std::string name = {});
  int width() const { return w_; }
  int height() const { return h_; }
  const std::vector<Vec4>& texels() const { return texels_; }
  const std::string& name() const { return name_; }
  Vec4 texel(int x, int y) const { return texels_[size_t(y) * w_ + x]; }
  // Bilinear; uv in texture space (v down as in Hydra: row 0 at v = 0).
  Vec4 sample(Vec2 uv, AddressMode mu = AddressMode::Wrap, AddressMode mv = AddressMode::Wrap) const;
  size_t memoryBytes() const { return texels_.size() * sizeof(Vec4); }

 private:
  int w_, h_;
  std::vector<Vec4> texels_;
  std::string name_;
};

// Bilinear footprint shared by every texture lookup (RGB texels and coefficient textures): texel
// centres at (i + ½)/w; returns the two columns/rows and the weights of the second ones.
struct BilinearTaps {
  int x0, x1, y0, y1;
  float fx, fy;
};
inline int applyAddress(int i, int n, AddressMode m) {
  switch (m) {
    case AddressMode::Clamp: return i < 0 ? 0 : (i >= n ? n - 1 : i);
    case AddressMode::Mirror: {
      int p = 2 * n;
      int r = ((i % p) + p) % p;
      return r < n ? r : p - 1 - r;
    }
    default: return ((i % n) + n) % n;
  }
}
inline BilinearTaps bilinearTaps(Vec2 uv, int w, int h, AddressMode mu, AddressMode mv) {
  float x = uv.x * float(w) - 0.5f, y = uv.y * float(h) - 0.5f;
  if (!std::isfinite(x)) x = 0;
  if (!std::isfinite(y)) y = 0;
  float fx0 = std::floor(x), fy0 = std::floor(y);
  // keep the integer conversion in range for huge uv
  fx0 = clampv(fx0, -1e8f, 1e8f);
  fy0 = clampv(fy0, -1e8f, 1e8f);
  int ix = int(fx0), iy = int(fy0);
  BilinearTaps t;
  t.fx = clampv(x - fx0, 0.0f, 1.0f);
  t.fy = clampv(y - fy0, 0.0f, 1.0f);
  t.x0 = applyAddress(ix, w, mu);
  t.x1 = applyAddress(ix + 1, w, mu);
  t.y0 = applyAddress(iy, h, mv);
  t.y1 = applyAddress(iy + 1, h, mv);
  return t;
}

// How a material parameter references a texture (HydraAPI texref attributes).
struct TextureRef {
  std::shared_ptr<const Texture> texture;
  float matrix[6] = {1, 0, 0, 0, 1, 0};  // uv' = (m0 u + m1 v + m2, m3 u + m4 v + m5)
  AddressMode modeU = AddressMode::Wrap, modeV = AddressMode::Wrap;
  float inputGamma = 2.2f;  // texels decoded with this gamma at load (1 = already linear)
  bool alphaFromRGB = false;
  // Set for spectral textures (textures_lib entries with S0.<λ>nm channels or type="spectral_bands"):
  // the wavelength and coefficient domains read it; `texture` is then its linear-sRGB image.
  std::shared_ptr<const SpectralTexture> spectral;
  Vec2 transform(Vec2 uv) const {
    return {matrix[0] * uv.x + matrix[1] * uv.y + matrix[2], matrix[3] * uv.x + matrix[4] * uv.y + matrix[5]};
  }
  Vec4 sample(Vec2 uv) const {
    Vec2 t{matrix[0] * uv.x + matrix[1] * uv.y + matrix[2], matrix[3] * uv.x + matrix[4] * uv.y + matrix[5]};
    return texture->sample(t, modeU, modeV);
  }
};

// Loaders (fail with "path: what is wrong").
std::shared_ptr<Texture> loadImage4ub(const std::string& path, float gamma, const SourceLoc& loc);
// The .image4ub parser on a file's bytes (`path` names it in messages).
std::shared_ptr<Texture> parseImage4ub(const std::string& bytes, float gamma, const std::string& path, const SourceLoc& loc);
std::shared_ptr<Texture> loadImageOIIO(const std::string& path, float gamma, const SourceLoc& loc);

}  // namespace hf
