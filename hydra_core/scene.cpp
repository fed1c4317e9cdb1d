#include "scene.h"

namespace hf {

int Scene::resolveMaterial(const Instance& inst, uint32_t materialId) const {
  if (materialId == 0xFFFFFFFFu) return -1;  // "no material" in HydraAPI meshes
  int id = int(materialId);
  auto r = inst.remap.find(id);
  if (r != inst.remap.end()) id = r->second;
  auto it = materialIndexById.find(id);
  return it == materialIndexById.end() ? -1 : it->second;
}

size_t Scene::triangleCount() const {
  size_t n = 0;
  for (const Instance& inst : instances)
    if (inst.mesh >= 0 && size_t(inst.mesh) < meshes.size()) n += meshes[inst.mesh].triangleCount();
  return n;
}

}  // namespace hf
