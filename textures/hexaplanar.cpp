// "hexaplanar.c" of the Hydra 3ds Max exporter (its source is written beside the scene as
// data/proctex_N.c): six-sided projection mapping. At world position p with shading normal n,
//   X texture = texX1 if n.x < 0 else texX2, at uv (p.z, p.y) / mapScale   (likewise Y: (p.x, p.z),
//   Z: (p.x, p.y)),
//   w = |n|^blendSize per axis, w = max(w, 1e-5) / (w·w), normalised to sum 1,
//   value = w.x X + w.y Y + w.z Z.
// Arguments: texX1 texY1 texZ1 texX2 texY2 texZ2 (sampler2D: textures_lib ids; -1 reads as white),
// blendSize (float), mapScale (float). The exporter's older version has neither of the last two
// and uses blendSize 10 and uv = p · 5: those are the defaults (blendSize 10, mapScale 0.2).
#include <algorithm>
#include <cmath>

#include "hydra_core/shading/procedural_texture.h"

namespace hf {
namespace {

class Hexaplanar final : public ProceduralTexture {
 public:
  explicit Hexaplanar(ProceduralInput& in) {
    const char* names[6] = {"texX1", "texY1", "texZ1", "texX2", "texY2", "texZ2"};
    for (int i = 0; i < 6; ++i) tex_[i] = in.getTexture(names[i]);
    blend_ = in.getFloats("blendSize", {10.0f})[0];
    scale_ = in.getFloats("mapScale", {0.2f})[0];
    if (!(scale_ != 0.0f) || !std::isfinite(scale_))
      fail(in.loc(), "hexaplanar: mapScale must be a non-zero number, got " + std::to_string(scale_));
    if (!std::isfinite(blend_) || blend_ < 0) fail(in.loc(), "hexaplanar: blendSize must be >= 0");
  }
  std::string typeName() const override { return "hexaplanar"; }
  Vec4 eval(const TexturePoint& tp) const override {
    const Vec3 n = tp.ns, p = tp.p;
    const TextureRef& tx = n.x < 0 ? tex_[0] : tex_[3];
    const TextureRef& ty = n.y < 0 ? tex_[1] : tex_[4];
    const TextureRef& tz = n.z < 0 ? tex_[2] : tex_[5];
    Vec3 w(std::pow(std::abs(n.x), blend_), std::pow(std::abs(n.y), blend_), std::pow(std::abs(n.z), blend_));
    w = Vec3(std::max(w.x, 1e-5f), std::max(w.y, 1e-5f), std::max(w.z, 1e-5f));
    w = w / dot(w, w);
    w = w / (w.x + w.y + w.z);
    const float s = 1.0f / scale_;
    const Vec4 X = sampleOrWhite(tx, {p.z * s, p.y * s});
    const Vec4 Y = sampleOrWhite(ty, {p.x * s, p.z * s});
    const Vec4 Z = sampleOrWhite(tz, {p.x * s, p.y * s});
    return {X.x * w.x + Y.x * w.y + Z.x * w.z, X.y * w.x + Y.y * w.y + Z.y * w.z, X.z * w.x + Y.z * w.y + Z.z * w.z,
            X.w * w.x + Y.w * w.y + Z.w * w.z};
  }
  Vec4 average() const override {
    // the mean of the six images' means (equal weights)
    double s[4] = {0, 0, 0, 0};
    for (const TextureRef& t : tex_) {
      Vec4 m{1, 1, 1, 1};
      if (t.texture && !t.texture->texels().empty()) {
        double a[4] = {0, 0, 0, 0};
        for (const Vec4& v : t.texture->texels()) a[0] += v.x, a[1] += v.y, a[2] += v.z, a[3] += v.w;
        const double k = 1.0 / double(t.texture->texels().size());
        m = {float(a[0] * k), float(a[1] * k), float(a[2] * k), float(a[3] * k)};
      }
      s[0] += m.x, s[1] += m.y, s[2] += m.z, s[3] += m.w;
    }
    return {float(s[0] / 6), float(s[1] / 6), float(s[2] / 6), float(s[3] / 6)};
  }

 private:
  TextureRef tex_[6];
  float blend_ = 10, scale_ = 0.2f;
};

}  // namespace

HF_REGISTER_PROCEDURAL(Hexaplanar, "hexaplanar", "exporter hexaplanar.c: six-sided world-space projection");

}  // namespace hf
