// Bump and normal maps: see shading_normal.h.
#include "hydra_core/shading/shading_normal.h"

#include <cmath>

namespace hf {

NormalPerturbation NormalPerturbation::height(const TextureRef& tex, float slopeU, float slopeV) {
  NormalPerturbation p;
  p.kind_ = Kind::Height;
  p.tex_ = tex;
  p.slopeU_ = slopeU;
  p.slopeV_ = slopeV;
  return p;
}

NormalPerturbation NormalPerturbation::normalMap(const TextureRef& tex) {
  NormalPerturbation p;
  p.kind_ = Kind::NormalMap;
  p.tex_ = tex;
  return p;
}

namespace {
float heightAt(const TextureRef& r, Vec2 t) {
  Vec4 v = r.texture->sample(t, r.modeU, r.modeV, r.nearest);
  return std::max(v.x, std::max(v.y, v.z));
}
}  // namespace

Vec3 NormalPerturbation::tangentSpaceNormal(Vec2 uv) const {
  if (!tex_.texture) return {0, 0, 1};
  Vec3 n;
  const Vec2 t = tex_.transform(uv);
  if (kind_ == Kind::Height) {
    const float du = 1.0f / float(tex_.texture->width()), dv = 1.0f / float(tex_.texture->height());
    const float hu = (heightAt(tex_, {t.x + du, t.y}) - heightAt(tex_, {t.x - du, t.y})) / (2 * du);
    const float hv = (heightAt(tex_, {t.x, t.y + dv}) - heightAt(tex_, {t.x, t.y - dv})) / (2 * dv);
    n = Vec3(-slopeU_ * hu, -slopeV_ * hv, 1.0f);
  } else {
    Vec4 c = tex_.texture->sample(t, tex_.modeU, tex_.modeV, tex_.nearest);
    n = Vec3((2 * c.x - 1) * scale, (2 * c.y - 1) * scale, unsignedZ ? c.z : 2 * c.z - 1);
    if (invertX) n.x = -n.x;
    if (invertY) n.y = -n.y;
    if (swapXY) std::swap(n.x, n.y);
  }
  float l = length(n);
  if (!(l > 1e-12f) || !std::isfinite(l)) return {0, 0, 1};
  n = n / l;
  if (n.z < minTangentZ) {
    // keep the direction of the tilt, raise z to the minimum
    float r = std::sqrt(n.x * n.x + n.y * n.y);
    float s = r > 0 ? std::sqrt(std::max(0.0f, 1 - minTangentZ * minTangentZ)) / r : 0.0f;
    n = Vec3(n.x * s, n.y * s, minTangentZ);
  }
  return n;
}

bool NormalPerturbation::tangentFrame(const ShadingContext& sc, Vec3& T, Vec3& B, Vec3& N) {
  N = sc.ns;
  float nl = length(N);
  if (!(nl > 0.5f) || !std::isfinite(nl)) {
    N = sc.ng;
    nl = length(N);
    if (!(nl > 0.5f) || !std::isfinite(nl)) return false;
  }
  N = N / nl;
  auto ortho = [&](Vec3 v, Vec3& out) {
    v = v - N * dot(N, v);
    float l = length(v);
    if (!(l > 1e-8f) || !std::isfinite(l)) return false;
    out = v / l;
    return true;
  };
  if (!ortho(sc.dpdu, T) && !ortho(sc.frame.s, T)) T = Frame::fromNormal(N).s;
  B = cross(N, T);
  if (dot(B, sc.dpdv) < 0) B = -B;
  return true;
}

void NormalPerturbation::apply(ShadingContext& sc) const {
  Vec3 T, B, N;
  if (!tangentFrame(sc, T, B, N)) return;
  Vec3 nt = tangentSpaceNormal(sc.uv);
  Vec3 n = T * nt.x + B * nt.y + N * nt.z;
  float l = length(n);
  if (!(l > 1e-6f) || !std::isfinite(l)) return;
  n = n / l;
  sc.ns = n;
  sc.frame = Frame::fromNormalTangent(n, T);
}

}  // namespace hf
