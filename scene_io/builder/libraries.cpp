// Spectra, meshes and materials of a scene document.
#include "scene_io/builder/builder.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <unistd.h>

#include "scene_io/hydra/spectrum_files.h"
#include "scene_io/hydra/vsgf.h"

namespace hf::scene_builder {

void Loader::loadSpectra() {
  for (auto& [id, n] : spectrumNodes) {
    checkAttributes(n, {"id", "name", "loc", "value", "type"}, {"loc", "value"});
    SourceLoc loc = x.loc(n);
    std::shared_ptr<TabulatedSpectrum> s;
    ParamAttrView val = n.attribute("value");
    ParamAttrView locA = n.attribute("loc");
    if (val) {
      auto v = toFloats(val.value(), loc, "spectrum value");
      if (v.size() < 2 || v.size() % 2) fail(loc, "spectrum value must be 'lambda value' pairs, got " + std::to_string(v.size()) + " numbers");
      std::vector<float> l, y;
      for (size_t i = 0; i < v.size(); i += 2) l.push_back(v[i]), y.push_back(v[i + 1]);
      s = std::make_shared<TabulatedSpectrum>(l, y, loc);  // its errors name loc already
    } else if (locA && !isBlank(locA.value())) {
      std::string path = resolve(locA.value());
      std::string bytes;
      if (inVfs(path, &bytes)) {
        s = std::make_shared<TabulatedSpectrum>(parseSpd(bytes, path));  // the one .spd parser (spectrum.h)
      } else {
        // "file.csv:column" names a column; the file is what precedes the last ':' after the last '/'.
        std::string file = path;
        size_t colon = path.rfind(':'), slash = path.rfind('/');
        if (colon != std::string::npos && (slash == std::string::npos || colon > slash) && !existsOnDisk(path))
          file = path.substr(0, colon);
        if (!existsOnDisk(file)) fail(loc, "spectrum file '" + file + "' not found");
        s = std::make_shared<TabulatedSpectrum>(loadSpectrumFile(path));
      }
    } else {
      fail(loc, "<spectrum> needs a 'loc' (file) or 'value' (\"lambda v lambda v ...\") attribute");
    }
    s->name = n.attribute("name").value();
    spectra[id] = s;
    scene->spectra.push_back(s);
  }
}

void Loader::loadMeshes() {
  for (auto& [id, n] : meshNodes) {
    // HydraAPI's own attributes (sizes, offsets, bbox of the chunk) are read and ignored.
    checkAttributes(n, {"id", "name", "type", "loc", "bytesize", "offset", "vertNum", "triNum", "dl", "path", "bbox",
                        "light_id"},
                    {"loc"});
    SourceLoc loc = x.loc(n);
    std::string type = n.attribute("type").as_string("vsgf");
    if (type != "vsgf") fail(loc, "unsupported mesh type '" + type + "' (supported: vsgf)");
    if (mem && id >= 0 && size_t(id) < mem->meshes.size()) {
      // As a .vsgf round trip does: normals repaired, texture coordinates always present.
      Mesh m = std::move(mem->meshes[size_t(id)]);
      repairNormals(m);
      if (m.texcoords.empty()) m.texcoords.assign(m.positions.size(), Vec2{});
      m.name = n.attribute("name").value();
      meshIndex[id] = int(scene->meshes.size());
      scene->meshes.push_back(std::move(m));
      continue;
    }
    std::string l = n.attribute("loc").value();
    if (isBlank(l.c_str())) fail(loc, "<mesh> needs a 'loc' attribute");
    std::string path = resolve(l);
    if (!opt.readFile && !existsOnDisk(path)) fail(loc, "mesh file '" + path + "' not found");
    std::string bytes;
    if (!inVfs(path, &bytes)) {
      if (!existsOnDisk(path)) fail(loc, "mesh file '" + path + "' not found");
      bytes = read(path, loc);
    }
    Mesh m = parseVsgf(bytes, path, loc);
    m.name = n.attribute("name").value();
    meshIndex[id] = int(scene->meshes.size());
    scene->meshes.push_back(std::move(m));
  }
}

// Materials that the instances use (after remaps) are built, in id order; materials they reference
// (blend children) on demand. Unused materials_lib entries are skipped without reading them.
void Loader::loadMaterials() {
  for (int id : usedMaterialIds) materialIndex(id, x.loc(materialNodes.at(id)));
  if (!opt.buildMaterials) return;
  for (int i = 0; i < int(materialByIndex.size()); ++i) buildMaterial(i);  // may append referenced ones
}

// The Scene::materials index of materials_lib id `id`, assigned on first use.
int Loader::materialIndex(int id, const SourceLoc& where) {
  auto it = scene->materialIndexById.find(id);
  if (it != scene->materialIndexById.end()) return it->second;
  auto n = materialNodes.find(id);
  if (n == materialNodes.end()) fail(where, "material id " + std::to_string(id) + " is not in materials_lib");
  const int index = int(materialByIndex.size());
  scene->materialIndexById[id] = index;
  scene->materialNames.push_back(n->second.attribute("name").value());
  materialByIndex.push_back(n->second);
  if (opt.buildMaterials) {
    scene->materials.emplace_back();
    materialState.push_back(0);
  }
  return index;
}

const Material* Loader::material(int id, const SourceLoc& where) {
  const int index = materialIndex(id, where);
  if (materialState[index] == 1) fail(where, "material id " + std::to_string(id) + " references itself (cycle)");
  buildMaterial(index);
  return scene->materials[index].get();
}

void Loader::buildMaterial(int index) {
  if (materialState[index] != 0) return;
  materialState[index] = 1;
  ParamNodeView n = materialByIndex[index];
  SourceLoc loc = x.loc(n);
  std::string type = n.attribute("type").value();
  std::string name = n.attribute("name").value();
  const auto& reg = MaterialRegistry::instance();
  if (type.empty()) fail(loc, "material '" + name + "' has no type attribute; registered material types: " + joinNames(reg.names()));
  if (!reg.has(type))
    fail(loc, "unsupported material type '" + type + "' (material '" + name + "'); registered material types: " +
                  (reg.names().empty() ? std::string("(none)") : joinNames(reg.names())));
  MaterialInputImpl in(*this, n, intAttr(n, "id", ""));
  auto m = reg.create("material", type, loc, in);
  if (opt.materialReads) opt.materialReads(in.id(), type, in.readPaths());
  in.finish("material '" + name + "' (type '" + type + "')", {"id", "name", "type", "light_id", "visible"});
  scene->materials[index] = std::move(m);
  materialState[index] = 2;
}

Mat4 Loader::matrixAttr(ParamNodeView n, const char* attr) {
  Mat4 m;
  ParamAttrView a = n.attribute(attr);
  if (!a || isBlank(a.value())) return m;
  auto v = toFloats(a.value(), x.loc(n), std::string("attribute '") + attr + "'");
  if (v.size() != 16) fail(x.loc(n), std::string("attribute '") + attr + "' must have 16 numbers, got " + std::to_string(v.size()));
  std::copy(v.begin(), v.end(), m.m);
  return m;
}

}  // namespace hf::scene_builder
