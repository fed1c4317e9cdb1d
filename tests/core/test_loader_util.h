// Helpers for the loader tests: an in-memory file system and synthetic .vsgf meshes.
#pragma once
#include <map>
#include <memory>
#include <string>

#include "scene_io/hydra/hydra_loader.h"
#include "scene_io/hydra/vsgf.h"

namespace hf::test {

struct Vfs {
  std::map<std::string, std::string> files;
  LoadOptions options(bool buildMaterials = true) const {
    LoadOptions o;
    o.buildMaterials = buildMaterials;
    const auto* f = &files;
    o.readFile = [f](const std::string& p) -> std::optional<std::string> {
      auto it = f->find(p);
      if (it == f->end()) return std::nullopt;
      return it->second;
    };
    return o;
  }
  std::unique_ptr<Scene> load(const std::string& xml, bool buildMaterials = true) {
    files["vfs/scene.xml"] = xml;
    return loadHydraScene("vfs/scene.xml", options(buildMaterials));
  }
  // The error message of loading xml ("" if it loads).
  std::string error(const std::string& xml, bool buildMaterials = true) {
    try {
      load(xml, buildMaterials);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  }
};

// A unit quad in the XZ plane (y = 0), normals −Y, two triangles with material ids a and b.
inline Mesh quadMesh(uint32_t a = 0, uint32_t b = 0, bool normals = true, bool tangents = false) {
  Mesh m;
  m.positions = {{-1, 0, -1}, {1, 0, -1}, {1, 0, 1}, {-1, 0, 1}};
  if (normals) m.normals.assign(4, Vec3(0, -1, 0));
  if (tangents) m.tangents.assign(4, Vec3(1, 0, 0));
  m.texcoords = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m.indices = {0, 2, 1, 0, 3, 2};
  m.materialIds = {a, b};
  return m;
}

}  // namespace hf::test
