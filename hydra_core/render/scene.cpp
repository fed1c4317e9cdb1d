#include "hydra_core/render/scene.h"

namespace hf {

int Scene::resolveMaterial(const Instance& inst, uint32_t materialId) const {
  if (materialId == 0xFFFFFFFFu) return -1;  // "no material" in HydraAPI meshes
  int id = int(materialId);
  auto r = inst.remap.find(id);
  if (r != inst.remap.end()) id = r->second;
  auto it = materialIndexById.find(id);
  return it == materialIndexById.end() ? -1 : it->second;
}

void appendWorldTriangles(const Mesh& m, const Mat4& M, std::vector<Triangle>& out) {
  out.reserve(out.size() + m.triangleCount());
  for (size_t t = 0; t < m.triangleCount(); ++t) {
    Triangle tr;
    Vec3* P[3] = {&tr.p0, &tr.p1, &tr.p2};
    Vec3* N[3] = {&tr.n0, &tr.n1, &tr.n2};
    Vec2* U[3] = {&tr.uv0, &tr.uv1, &tr.uv2};
    const uint32_t* v = &m.indices[3 * t];
    const Vec3 ng = cross(m.positions[v[1]] - m.positions[v[0]], m.positions[v[2]] - m.positions[v[0]]);
    for (int k = 0; k < 3; ++k) {
      *P[k] = M.point(m.positions[v[k]]);
      *N[k] = M.normal(m.normals.empty() ? ng : m.normals[v[k]]);
      *U[k] = m.texcoords.empty() ? Vec2{} : m.texcoords[v[k]];
    }
    out.push_back(tr);
  }
}

size_t Scene::triangleCount() const {
  size_t n = 0;
  for (const Instance& inst : instances)
    if (inst.mesh >= 0 && size_t(inst.mesh) < meshes.size()) n += meshes[inst.mesh].triangleCount();
  return n;
}

}  // namespace hf
