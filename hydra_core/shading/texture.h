// Textures: RGBA float texels (linear), bilinear lookup with wrap/clamp addressing.
// .image4ub (8-byte header: int32 width, height; then RGBA8) and, through OpenImageIO, PNG/JPEG/EXR.
//
// The common interface of every texture a parameter can carry (TextureRef): an image looked up at
// the hit's uv, or a procedural texture (ProceduralTexture, textures/*.cpp: the 3ds Max
// exporter's falloff, hexaplanar, AmbOcc) evaluated at the hit (TexturePoint: position, normals,
// uv, view direction, and ray queries for textures that trace rays). Materials and lights
// evaluate both through TextureRef::sample(const TexturePoint&) (SpectralParam::eval, CoeffParam).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "hydra_core/base/error.h"
#include "hydra_core/base/math.h"

namespace hf {

enum class AddressMode { Wrap, Clamp, Mirror };
// "wrap" (or empty), "clamp", "mirror"; false for anything else.
bool parseAddressMode(const std::string& s, AddressMode& out);

class SpectralTexture;  // spectral_texture.h: per-texel band spectra

// Visibility queries a texture may make at the hit (AmbOcc). The renderer's acceleration
// structure implements it (hydra_core/geometry/accel.h).
class RayQuery {
 public:
  virtual ~RayQuery() = default;
  // Whether the segment o + t d, 0 < t < tmax, hits anything; onlyGeometry >= 0: only hits on that
  // geometry (one instance) count.
  virtual bool occludedBy(const Vec3& o, const Vec3& d, float tmax, int onlyGeometry) const = 0;
};

// Where a texture is evaluated: the surface point of a hit. ShadingContext (material.h) is one.
// Outside a render (a uv-only lookup) only uv is meaningful and rays is null.
struct TexturePoint {
  Vec3 p;        // world position
  Vec3 ng;       // geometric normal (unit)
  Vec3 ns;       // shading normal (unit)
  Vec2 uv;       // texture coordinates
  Vec3 wo;       // towards the viewer (-ray direction); 0 when unknown
  int geometry = -1;               // the hit's geometry (one instance), for "local" queries
  const RayQuery* rays = nullptr;  // null: no ray queries (the texture uses its documented fallback)
  uint32_t seed = 0;               // per-hit random seed (same for every lookup at this hit)
  // Per-hit memo of expensive procedural values (AmbOcc's occlusion), keyed by the texture: two
  // slots (HydraCore2 has at most two AO textures per material: a blend and its child).
  mutable const void* memoKey[2] = {nullptr, nullptr};
  mutable float memoValue[2] = {0, 0};
  bool recall(const void* key, float* v) const {
    for (int i = 0; i < 2; ++i)
      if (memoKey[i] == key) return *v = memoValue[i], true;
    return false;
  }
  void remember(const void* key, float v) const {
    int i = memoKey[0] == nullptr ? 0 : 1;
    if (i == 1 && memoKey[1] != nullptr) memoKey[0] = memoKey[1], memoValue[0] = memoValue[1];  // keep the newest two
    memoKey[i] = key;
    memoValue[i] = v;
  }
  TexturePoint() = default;
  explicit TexturePoint(Vec2 uv_) : uv(uv_) {}
};

// A texture computed at the hit instead of looked up in an image. Returns linear RGBA.
class ProceduralTexture {
 public:
  virtual ~ProceduralTexture() = default;
  virtual std::string typeName() const = 0;  // "falloff", "hexaplanar", "AmbOcc"
  virtual Vec4 eval(const TexturePoint& tp) const = 0;
  // A representative mean (light power estimates, Russian roulette heuristics).
  virtual Vec4 average() const = 0;
};

class Texture {
 public:
  Texture(int w, int h, std::vector<Vec4> texels, std::string name = {});
  int width() const { return w_; }
  int height() const { return h_; }
  const std::vector<Vec4>& texels() const { return texels_; }
  const std::string& name() const { return name_; }
  Vec4 texel(int x, int y) const { return texels_[size_t(y) * w_ + x]; }
  // Bilinear; uv in texture space (v down as in Hydra: row 0 at v = 0).
  Vec4 sample(Vec2 uv, AddressMode mu = AddressMode::Wrap, AddressMode mv = AddressMode::Wrap,
              bool nearest = false) const;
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
// nearest (HydraAPI texref filter="point"): the one texel containing uv, weights 0.
inline BilinearTaps bilinearTaps(Vec2 uv, int w, int h, AddressMode mu, AddressMode mv, bool nearest = false) {
  const float half = nearest ? 0.0f : 0.5f;
  float x = uv.x * float(w) - half, y = uv.y * float(h) - half;
  if (!std::isfinite(x)) x = 0;
  if (!std::isfinite(y)) y = 0;
  float fx0 = std::floor(x), fy0 = std::floor(y);
  // keep the integer conversion in range for huge uv
  fx0 = clampv(fx0, -1e8f, 1e8f);
  fy0 = clampv(fy0, -1e8f, 1e8f);
  int ix = int(fx0), iy = int(fy0);
  BilinearTaps t;
  t.fx = nearest ? 0.0f : clampv(x - fx0, 0.0f, 1.0f);
  t.fy = nearest ? 0.0f : clampv(y - fy0, 0.0f, 1.0f);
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
  bool nearest = false;  // filter="point" / "nearest": no bilinear blend (HydraCore2 TEX_POINT_SAM)
  // Set for spectral textures (textures_lib entries with S0.<λ>nm channels or type="spectral_bands"):
  // the wavelength and coefficient domains read it; `texture` is then its linear-sRGB image.
  std::shared_ptr<const SpectralTexture> spectral;
  // Set for procedural textures (textures_lib type="proc"); `texture` is then null and the matrix,
  // addressing and gamma fields do not apply.
  std::shared_ptr<const ProceduralTexture> procedural;
  bool valid() const { return texture != nullptr || procedural != nullptr; }
  // The uv transform from a Hydra texture matrix: 16 numbers (row-major 4x4, of which the 2-D
  // affine part is used) or 6. False (and unchanged) for any other count.
  bool setMatrix(const std::vector<float>& v);
  Vec2 transform(Vec2 uv) const {
    return {matrix[0] * uv.x + matrix[1] * uv.y + matrix[2], matrix[3] * uv.x + matrix[4] * uv.y + matrix[5]};
  }
  // Image lookup at uv (procedural textures: evaluated with nothing but uv known).
  Vec4 sample(Vec2 uv) const {
    if (procedural) return procedural->eval(TexturePoint(uv));
    Vec2 t{matrix[0] * uv.x + matrix[1] * uv.y + matrix[2], matrix[3] * uv.x + matrix[4] * uv.y + matrix[5]};
    return texture->sample(t, modeU, modeV, nearest);
  }
  // At a hit: images at tp.uv, procedural textures from the whole point.
  Vec4 sample(const TexturePoint& tp) const { return procedural ? procedural->eval(tp) : sample(tp.uv); }
};

// The `gamma` of the loaders and TextureRef::inputGamma: a power (> 0; 1 = linear as stored), or
// kGammaSRGB for the exact sRGB transfer curve (glTF colour textures; input_gamma="srgb" in Hydra XML).
constexpr float kGammaSRGB = -1.0f;
// Parses an input_gamma attribute value: a positive number or "srgb"; fails at loc otherwise.
float parseInputGamma(const std::string& value, const SourceLoc& loc);
// One 8-bit-normalised code value v in [0, 1] decoded with gamma (see kGammaSRGB).
float decodeGamma(float v, float gamma);

}  // namespace hf
