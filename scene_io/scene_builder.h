// The scene builder: a scene document (scene_io/param_node.h) -> Scene, through the material, light
// and texture plugins. Hydra XML (scene_io/hydra/hydra_loader.h) is parsed into a document and glTF
// (scene_io/gltf/) is translated into one; both are built here, with one reader for numbers,
// spectra and texture references, one set of messages ("file:line: what is wrong", the valid names
// listed) and one accounting of what nothing read (a located warning naming the nearest known name,
// an error under --strict). Internals: scene_io/builder/.
#pragma once
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hydra_core/render/scene.h"
#include "hydra_core/base/diagnostics.h"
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

struct SceneDescription;
// The scene builder on a document made in memory (scene_io/scene_description.h's hydraDocument):
// `mem` supplies geometry_lib mesh i as mem.meshes[i] and textures_lib entry i as mem.textures[i] (its file or its bytes); its path names the source in messages, its warnings come
// first in Scene::warnings, its `strict` is --strict. `dir` becomes Scene::dir.
std::unique_ptr<Scene> buildSceneFromDocument(ParamNode doc, SceneDescription& mem, const std::string& dir);
// A <render_settings> element read as a scene's are (the same checks and messages; `file` names it):
// the settings it gives override `settings`, its <integrator> replaces `integrator`; returns the
// warnings (a setting nothing reads, with the nearest name), each an error when `strict`.
std::vector<Warning> applyRenderSettings(const ParamNode& renderSettings, const std::string& file,
                                         RenderSettings& settings, IntegratorSpec& integrator, bool strict);
// Reads a file through opt.readFile or the disk; fails "loc: cannot open 'path'".
std::string readFileBytes(const std::string& path, const LoadOptions& opt, const SourceLoc& loc);

}  // namespace hf
