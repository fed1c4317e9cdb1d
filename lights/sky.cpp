// Hydra sky light (type="sky"): an environment of radiance emission() · multiplier, constant or
// textured (<intensity><color val><texture id type="texref" .../></color>...). Lat-long mapping,
// HydraCore2's sphereMapTo2DTexCoord:
//   θ = acos(−dir.y) (0 = down, −Y), φ = atan2(dir.x, dir.z) in [0, 2π),  uv = (φ / 2π, θ / π)
//   (docs/math.md (13.5))
// on the texels as stored (HydraAPI's .image4ub/.image4f chunks hold the picture bottom row first,
// so row 0 is the nadir and the picture stands upright); u = 0 looks along +Z, u = ¼ along +X.
// The texref matrix then maps uv as for any texture (a u offset turns the sky about +Y).
// Sampling: uniform over the sphere for a constant sky; for a texture whose texref matrix is the
// identity or a pure translation (with wrap addressing), proportional to max(R,G,B) · sin θ per
// texel (floored at 10 % of the mean so that every direction keeps a non-zero pdf). pdf() of evalEscape and of
// sample() are the same function. <back><texture id/></back> is stored for camera rays
// (backTexture()); visible="0" hides the sky from camera rays (Light::visible()).
#include <algorithm>
#include <cmath>
#include <limits>

#include "light_common.h"

namespace hf {
namespace {

class SkyLight : public Light {
 public:
  explicit SkyLight(LightInput& in) {
    in.getAttr("", "shape", "point");
    in.getAttr("", "distribution", "uniform");
    lights::Emission e = lights::readEmission(in);
    setEmission(e.color);
    mult_ = e.multiplier;
    if (in.has("back")) {
      if (auto t = in.getTexture("back")) {
        back_.texture = t;
        hasBack_ = true;
      }
    }
    const SpectralParam& em = emission();
    if (em.hasTexture()) {
      const TextureRef& r = em.texture();
      // identity or a pure translation: the texel grid, shifted, is the direction grid
      const bool shiftOnly = r.matrix[0] == 1 && r.matrix[1] == 0 && r.matrix[3] == 0 && r.matrix[4] == 1;
      const bool wraps = (r.matrix[2] == 0 || r.modeU == AddressMode::Wrap) && (r.matrix[5] == 0 || r.modeV == AddressMode::Wrap);
      if (r.texture && shiftOnly && wraps && std::isfinite(r.matrix[2]) && std::isfinite(r.matrix[5])) {
        du_ = r.matrix[2] - std::floor(r.matrix[2]);
        dv_ = r.matrix[5] - std::floor(r.matrix[5]);
        buildDistribution(*r.texture);
      }
    }
  }

  std::string typeName() const override { return "sky"; }
  bool isEnvironment() const override { return true; }
  const TextureRef* backTexture() const override { return hasBack_ ? &back_ : nullptr; }

  static Vec2 dirToUv(const Vec3& d, float* sinTheta) {
    float y = clampv(d.y, -1.0f, 1.0f);
    float theta = std::acos(-y);
    float phi = std::atan2(d.x, d.z);
    if (phi < 0) phi += 2 * kPi;
    if (sinTheta) *sinTheta = std::sqrt(std::max(0.0f, 1 - y * y));
    return {phi / (2 * kPi), theta / kPi};
  }
  static Vec3 uvToDir(Vec2 uv, float* sinTheta) {
    float theta = uv.y * kPi, phi = uv.x * 2 * kPi;
    float st = std::sin(theta);
    if (sinTheta) *sinTheta = st;
    return {st * std::sin(phi), -std::cos(theta), st * std::cos(phi)};
  }

  float pdfDir(const Vec3& dir, Vec2 uv, float sinTheta) const {
    if (rows_.empty()) return 1 / (4 * kPi);
    if (!(sinTheta > 0)) return 0;
    Vec2 t = toTexel(uv);
    int x = std::min(w_ - 1, std::max(0, int(t.x * w_)));
    int y = std::min(h_ - 1, std::max(0, int(t.y * h_)));
    float p = func_[size_t(y) * w_ + x] / total_ * float(w_) * float(h_);  // density in uv
    return p / (2 * kPi * kPi * sinTheta);
  }

  bool sample(const Vec3& p, Vec2 u, LightSample& s) const override {
    s.dist = std::numeric_limits<float>::infinity();
    s.delta = false;
    s.weight = mult_;
    if (rows_.empty()) {
      s.wi = lights::uniformSphere(u);
      s.uv = dirToUv(s.wi, nullptr);
      s.pdf = 1 / (4 * kPi);
      return mult_ > 0;
    }
    // Row from the marginal, column from the row's conditional (piecewise constant).
    auto pick = [](const std::vector<double>& cdf, float v, float& frac) {
      double t = double(v) * cdf.back();
      size_t i = std::upper_bound(cdf.begin() + 1, cdf.end(), t) - cdf.begin() - 1;
      i = std::min(i, cdf.size() - 2);
      double a = cdf[i + 1] - cdf[i];
      frac = a > 0 ? float((t - cdf[i]) / a) : 0.5f;
      return int(i);
    };
    float fy, fx;
    int y = pick(rows_, u.y, fy);
    int x = pick(cols_[y], u.x, fx);
    Vec2 uv = fromTexel({(x + std::min(fx, 0.99999f)) / w_, (y + std::min(fy, 0.99999f)) / h_});
    s.wi = uvToDir(uv, nullptr);
    // The pdf goes through the same direction -> uv mapping as evalEscape(), so that both agree
    // exactly even where rounding moves the direction across a texel border.
    float st;
    s.uv = dirToUv(s.wi, &st);
    s.pdf = pdfDir(s.wi, s.uv, st);
    return s.pdf > 0 && mult_ > 0;
  }

  float evalEscape(const Vec3& dir, Vec2* uv, float* pdf) const override {
    float st;
    Vec2 t = dirToUv(dir, &st);
    if (uv) *uv = t;
    *pdf = pdfDir(dir, t, st);
    return mult_;
  }

  void preprocess(const Vec3& c, float r) override { radius_ = r; }
  float power() const override {
    float avg = emission().average();
    if (rows_.size() > 0 && emission().hasTexture()) avg *= meanTexel_;
    return mult_ * avg * 4 * kPi * kPi * radius_ * radius_;
  }

 private:
  // direction uv <-> texture uv (the texref translation, wrapped into [0, 1))
  static float wrap01(float a) { return a - std::floor(a); }
  Vec2 toTexel(Vec2 uv) const { return {wrap01(uv.x + du_), wrap01(uv.y + dv_)}; }
  Vec2 fromTexel(Vec2 t) const { return {wrap01(t.x - du_), wrap01(t.y - dv_)}; }

  void buildDistribution(const Texture& t) {
    w_ = t.width();
    h_ = t.height();
    if (w_ <= 0 || h_ <= 0) return;
    func_.assign(size_t(w_) * h_, 0.0f);
    double sum = 0;
    for (int y = 0; y < h_; ++y)
      for (int x = 0; x < w_; ++x) {
        Vec4 c = t.texel(x, y);
        float v = std::max(0.0f, std::max(c.x, std::max(c.y, c.z)));
        func_[size_t(y) * w_ + x] = std::isfinite(v) ? v : 0.0f;
        sum += func_[size_t(y) * w_ + x];
      }
    meanTexel_ = float(sum / (double(w_) * h_));
    float floor = std::max(1e-6f, 0.1f * meanTexel_);
    rows_.assign(1, 0.0);
    cols_.assign(h_, {});
    total_ = 0;
    for (int y = 0; y < h_; ++y) {
      auto& c = cols_[y];
      c.assign(1, 0.0);
      for (int x = 0; x < w_; ++x) {
        // sin θ of the direction whose (shifted) uv falls at this texel's centre
        float st = std::sin(kPi * fromTexel({(x + 0.5f) / w_, (y + 0.5f) / h_}).y);
        float& f = func_[size_t(y) * w_ + x];
        f = std::max(f, floor) * st;
        c.push_back(c.back() + f);
      }
      rows_.push_back(rows_.back() + c.back());
    }
    total_ = float(rows_.back());
    if (!(total_ > 0)) rows_.clear();
  }

  float du_ = 0, dv_ = 0;  // texref translation of the sampled texture
  float mult_ = 1;
  float radius_ = 1;
  bool hasBack_ = false;
  TextureRef back_;
  int w_ = 0, h_ = 0;
  std::vector<float> func_;            // sinθ-weighted texel importance
  std::vector<double> rows_;           // marginal CDF over rows (h+1)
  std::vector<std::vector<double>> cols_;  // conditional CDFs per row (w+1 each)
  float total_ = 0, meanTexel_ = 1;
};

}  // namespace

HF_REGISTER_LIGHT(SkyLight, "sky", "environment light: constant colour or lat-long texture");

}  // namespace hf
