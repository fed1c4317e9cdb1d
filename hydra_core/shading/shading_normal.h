// Shading-normal perturbation: a bump map from a height texture or a tangent-space normal map. A
// material that has one returns it from Material::normalPerturbation(); the path tracer applies it
// to the ShadingContext once per hit, before the material is sampled or evaluated, so every
// material (and every spectral representation) sees the perturbed normal without knowing of it.
// The geometric normal (ray offsets, the side of a surface) is left alone.
//
// Tangent frame at the hit: N = the interpolated shading normal; T = dp/du of the triangle
// (ShadingContext::dpdu, from its positions and texture coordinates), Gram-Schmidt-orthogonalised
// against N; B = ±N × T, the sign chosen so that B points along dp/dv (mirrored uv mappings keep
// their handedness). Without a usable uv parametrisation T is the mesh tangent (frame.s).
//
// Height map (bump): H = max(r, g, b) of the texel at the transformed uv t = M·uv; its slopes in
// texture space by central differences one texel apart,
//     H_u = (H(t + (1/w, 0)) − H(t − (1/w, 0))) · w/2,   H_v likewise with 1/h,
// give the tangent-space normal  n_ts = normalize(−k_u H_u, −k_v H_v, 1)  (k_u, k_v: slope per unit
// of H per unit of texture coordinate; a height that grows along +u tilts the normal towards −T).
// Normal map: n_ts = (2r − 1, 2g − 1, 2b − 1) (or b itself: `unsignedZ`, as HydraCore2 reads it),
// x and y scaled by `scale` (glTF normalTexture.scale), optional x / y inversion and x <-> y swap
// (HydraAPI <invert x y swap_xy>), normalised.
// Both: n_ts.z is raised to at least `minTangentZ` (HydraCore2 clamps its bump normals at 0.65),
// then n' = normalize(T n_ts.x + B n_ts.y + N n_ts.z) becomes the shading normal, and the shading
// frame is rebuilt around n' with T as its tangent. A degenerate result leaves the context as it is.
// Texture matrices are taken as scale/offset maps: slopes and tangent directions are those of
// texture space (what a normal map baked from the height texture would hold).
#pragma once
#include "hydra_core/shading/material.h"
#include "hydra_core/shading/texture.h"

namespace hf {

class NormalPerturbation {
 public:
  enum class Kind { Height, NormalMap };

  static NormalPerturbation height(const TextureRef& tex, float slopeU, float slopeV);
  static NormalPerturbation normalMap(const TextureRef& tex);

  Kind kind() const { return kind_; }
  // Normal-map options.
  float scale = 1.0f;
  bool invertX = false, invertY = false, swapXY = false, unsignedZ = false;
  // Both kinds.
  float minTangentZ = 0.0f;

  // The tangent-space normal at uv (unit; z > 0 for sensible inputs).
  Vec3 tangentSpaceNormal(Vec2 uv) const;
  // Perturbs sc.ns and sc.frame (see the top of the file).
  void apply(ShadingContext& sc) const;
  // The orthonormal tangent frame (T, B, N) used by apply(); false if sc has no usable normal.
  static bool tangentFrame(const ShadingContext& sc, Vec3& T, Vec3& B, Vec3& N);

 private:
  Kind kind_ = Kind::NormalMap;
  TextureRef tex_;
  float slopeU_ = 1.0f, slopeV_ = 1.0f;
};

// Applies a material's perturbation, if it has one (the path tracer's single call).
inline void applyNormalPerturbation(const Material& m, ShadingContext& sc) {
  if (const NormalPerturbation* p = m.normalPerturbation()) p->apply(sc);
}

}  // namespace hf
