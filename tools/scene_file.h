// Loading the scene a command line names, by its extension: a glTF 2.0 file (.gltf, .glb, docs/gltf.md)
// or a Hydra XML scene (anything else, docs/scene-format.md). "<embedded>/..." paths name the
// default scene compiled into the executable (embedded_scene.h). Used by the render command line
// and by `validate`.
#pragma once
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "hydra_core/render/scene.h"
#include "scene_io/gltf/gltf_loader.h"
#include "scene_io/hydra/hydra_loader.h"

namespace hf::cli {

struct SceneFileOptions {
  LoadOptions hydra;  // for a Hydra XML scene (its readFile is set to the embedded files by default)
  GltfOptions gltf;   // for a glTF file
  // Called with each note of the glTF translation (what was added or left out); nullptr: dropped.
  std::function<void(const std::string&)> note;
  SceneFileOptions();
};

// True when `path` names a glTF file (the loader loadSceneFile uses for it).
bool isGltfScene(const std::string& path);
std::unique_ptr<Scene> loadSceneFile(const std::string& path, const SceneFileOptions& opt);

// The loaders' virtual file system: the bytes of an "<embedded>/..." file, nullopt for any other
// path (the loader reads the disk).
std::optional<std::string> readEmbedded(const std::string& path);

}  // namespace hf::cli
