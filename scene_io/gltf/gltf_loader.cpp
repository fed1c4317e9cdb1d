// glTF 2.0 -> SceneDescription -> Scene. See gltf_loader.h and docs/gltf.md.
//
// Structure: tinygltf parses the JSON/GLB and reads buffers and image bytes (images are kept
// encoded, "as is", and decoded later by OpenImageIO exactly as the Hydra loader decodes texture
// files). Everything this file reads from the model is validated here first (indices into every
// array, accessor/bufferView/buffer extents, strides, index values, finite positions), so that a
// malformed file is a located error, never a crash. Then: the scene's node tree is walked (TRS or
// matrix, column-major in glTF, row-major Mat4 here), each (mesh, primitive) becomes one Mesh (built
// once, instanced by every node that uses it), each material a `gltf` material element, each
// KHR_lights_punctual light and each emissive primitive instance a light element, the chosen camera
// the Camera.
#include "scene_io/gltf/gltf_loader.h"

#include "scene_io/gltf/gltf_translator.h"

#include <tiny_gltf.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace hf {

namespace fs = std::filesystem;

bool isGltfPath(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  return ext == ".gltf" || ext == ".glb";
}


SceneDescription describeGltf(const std::string& path, const GltfOptions& opt) {
  gltf_detail::Gltf g;
  g.path = path;
  g.opt = opt;
  g.d.path = path;
  g.d.strict = opt.strict;
  g.run();
  return std::move(g.d);
}

std::unique_ptr<Scene> loadGltfScene(const std::string& path, const GltfOptions& opt) {
  std::string dir = fs::path(path).parent_path().string();
  return buildScene(describeGltf(path, opt), dir.empty() ? "." : dir);
}

}  // namespace hf
