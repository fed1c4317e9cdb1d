// Hydra XML scene loader (HydraAPI / HydraCore3 "statex" files). See docs/scene-format.md for every
// element that is read, the units and the error messages.
//
//   hf::LoadOptions opt;
//   opt.sceneDir = "scenes/hydracore3";          // -scn_dir; empty = the scene file's folder
//   auto scene = hf::loadHydraScene("scenes/hydracore3/test_spectral/x.xml", opt);
//
// Every problem (malformed XML, dangling id, missing file, bad number, unknown material/light
// parameter or type) throws hf::Error with "file:line: what is wrong".
#pragma once
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hydra_core/render/scene.h"
#include "scene_io/param_node.h"

namespace hf {

struct LoadOptions {
  // Base folder of relative loc paths (HydraCore3's -scn_dir); empty = the scene file's folder.
  std::string sceneDir;
  // Optional virtual file system: returns a file's bytes, or nullopt to fall back to the disk.
  // Consulted for the scene file itself and for every referenced file (.vsgf, .spd, .image4ub,
  // .ies). Used for the embedded default scene and by tests.
  std::function<std::optional<std::string>(const std::string& path)> readFile;
  // false: parse and check everything but create no Material objects (Scene::materials stays
  // empty; materialIndexById/materialNames are still filled). Lights are always built.
  bool buildMaterials = true;
  // --strict: a recognised but unimplemented feature is an error instead of a warning
  // (Scene::warnings; see diagnostics.h).
  bool strict = false;
  // Optional: called for every material built, with its materials_lib id, its type and the paths
  // its plugin asked for, given or not, in the order asked, as the loader's "it reads:" list
  // writes them ("reflectance", "bsdf@type", "reflectivity/glossiness/texture",
  // "layers/layer[0]/thickness"). Lets tools and tests list what a material type reads.
  std::function<void(int id, const std::string& type, const std::vector<std::string>& paths)> materialReads;
};

std::unique_ptr<Scene> loadHydraScene(const std::string& path, const LoadOptions& opt = {});

struct SceneDescription;
// The scene builder on a document that is already in memory (scene_io/scene_description.h's
// hydraDocument): `mem` supplies geometry_lib mesh i as mem.meshes[i] and textures_lib entry i as
// mem.textures[i] (its file or its bytes); its path names the source in messages, its warnings come
// first in Scene::warnings, its `strict` is --strict. `dir` becomes Scene::dir.
std::unique_ptr<Scene> buildHydraDocument(ParamNode doc, SceneDescription& mem, const std::string& dir);
// Reads a file through opt.readFile or the disk; fails "loc: cannot open 'path'".
std::string readFileBytes(const std::string& path, const LoadOptions& opt, const SourceLoc& loc);

}  // namespace hf
