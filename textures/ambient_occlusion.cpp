// "AmbOcc.c" of the Hydra 3ds Max exporter (written beside the scene as data/proctex_N.c):
//   col1 = colorHit · texHit(uv),  col2 = colorMiss · texMiss(uv),
//   value = col1 + ao^falloffPower · (col2 − col1)
// where ao is the fraction of 4 rays, cosine-distributed around +n_s (<ao hemisphere="up"> or
// "corner") or −n_s (any other value: "down", "edge", "both" — as HydraCore2's ray kernel reads
// it), of length <ao length="…"/>, that hit nothing (local="1": only hits on the same instance
// count). HydraCore2 computes the same 4-ray estimate once per hit; here too: the rays use the
// hit's seed (TexturePoint::seed) and the reference's stream key (ProceduralInput::streamKey: two
// AO textures at one hit trace independent rays; a function of the scene file, so the image for a
// seed is the same in every run), and the value is memoised for the hit, so every lookup at one
// hit (sample, eval, pdf of a blend) agrees. Without ray queries (a uv-only lookup, e.g. a light
// power estimate) ao = 1 (unoccluded). A texture under <ao> (scaling the ray length) is not
// implemented: a warning, the length is used unscaled.
#include <cmath>

#include "hydra_core/shading/procedural_texture.h"
#include "hydra_core/sampling/sampler.h"

namespace hf {
namespace {

class AmbientOcclusion final : public ProceduralTexture {
 public:
  explicit AmbientOcclusion(ProceduralInput& in) {
    auto h = in.getFloats("colorHit", {0, 0, 0});
    auto m = in.getFloats("colorMiss", {1, 1, 1});
    hit_ = Vec3(h[0], h[1], h[2]);
    miss_ = Vec3(m[0], m[1], m[2]);
    texHit_ = in.getTexture("texHit");
    texMiss_ = in.getTexture("texMiss");
    power_ = in.getFloats("falloffPower", {1.0f})[0];
    stream_ = in.streamKey();
    if (!std::isfinite(power_) || power_ < 0) fail(in.loc(), "AmbOcc: falloffPower must be >= 0");
    if (in.hasElement("ao")) {
      const std::string len = in.getAttr("ao", "length", "0");
      char* end = nullptr;
      length_ = std::strtof(len.c_str(), &end);
      if (end == len.c_str() || *end || !std::isfinite(length_) || length_ < 0)
        fail(in.loc(), "AmbOcc: <ao length> must be a number >= 0, got '" + len + "'");
      const std::string local = in.getAttr("ao", "local", "0");
      local_ = local == "1" || local == "true";
      const std::string hemi = in.getAttr("ao", "hemisphere", "up");
      up_ = hemi == "up" || hemi == "corner";
      if (!(hemi == "up" || hemi == "corner" || hemi == "down" || hemi == "edge" || hemi == "both"))
        fail(in.loc(), "AmbOcc: <ao hemisphere> must be up, corner, down, edge or both, got '" + hemi + "'");
      if (in.hasElement("ao/texture"))
        in.unsupported("procedural texture AmbOcc ao/texture",
                       "an AmbOcc <ao> ray-length texture is not implemented; the length is used unscaled");
    }
  }
  std::string typeName() const override { return "AmbOcc"; }

  // Fraction of unoccluded rays at the hit.
  float occlusion(const TexturePoint& tp) const {
    if (!tp.rays || !(length_ > 0)) return 1.0f;
    float v;
    if (tp.recall(this, &v)) return v;
    Vec3 n = up_ ? tp.ns : -tp.ns;
    const Frame f = Frame::fromNormal(n);
    const float scale = std::max(1.0f, std::max(std::abs(tp.p.x), std::max(std::abs(tp.p.y), std::abs(tp.p.z))));
    // offset along the geometric normal on the side of the rays
    const Vec3 ng = dot(tp.ng, n) >= 0 ? tp.ng : -tp.ng;
    const Vec3 o = tp.p + ng * (2e-4f * scale);
    Sampler rng(tp.seed, stream_, 0);
    int misses = 0;
    for (int i = 0; i < kRays; ++i) {
      const Vec3 d = f.toWorld(sampleCosineHemisphere(rng.next2D()));
      if (!tp.rays->occludedBy(o, d, length_, local_ ? tp.geometry : -1)) ++misses;
    }
    v = float(misses) / float(kRays);
    tp.remember(this, v);
    return v;
  }

  Vec4 eval(const TexturePoint& tp) const override {
    const Vec4 th = sampleOrWhite(texHit_, tp.uv), tm = sampleOrWhite(texMiss_, tp.uv);
    const Vec4 c1{hit_.x * th.x, hit_.y * th.y, hit_.z * th.z, th.w};
    const Vec4 c2{miss_.x * tm.x, miss_.y * tm.y, miss_.z * tm.z, tm.w};
    const float a = std::pow(occlusion(tp), power_);
    return {c1.x + a * (c2.x - c1.x), c1.y + a * (c2.y - c1.y), c1.z + a * (c2.z - c1.z), c1.w + a * (c2.w - c1.w)};
  }
  Vec4 average() const override { return {miss_.x, miss_.y, miss_.z, 1.0f}; }

  static constexpr int kRays = 4;

 private:
  Vec3 hit_, miss_;
  TextureRef texHit_, texMiss_;
  float power_ = 1, length_ = 0;
  uint64_t stream_ = 0;  // ProceduralInput::streamKey
  bool local_ = false, up_ = true;
};

}  // namespace

HF_REGISTER_PROCEDURAL(AmbientOcclusion, "AmbOcc", "exporter AmbOcc.c: colour by 4-ray ambient occlusion at the hit");

}  // namespace hf
