#include "tools/scene_file.h"

#include <filesystem>

#include "tools/embedded_scene.h"

namespace hf::cli {

SceneFileOptions::SceneFileOptions() { hydra.readFile = readEmbedded; }

std::optional<std::string> readEmbedded(const std::string& path) {
  if (embedded::isEmbeddedPath(path)) return embedded::read(path);
  return std::nullopt;
}

bool isGltfScene(const std::string& path) { return isGltfPath(path); }

std::unique_ptr<Scene> loadSceneFile(const std::string& path, const SceneFileOptions& opt) {
  if (!isGltfScene(path)) return loadHydraScene(path, opt.hydra);
  SceneDescription desc = describeGltf(path, opt.gltf);
  if (opt.note)
    for (const auto& n : desc.notes) opt.note(n);
  std::string dir = std::filesystem::path(path).parent_path().string();
  return buildScene(std::move(desc), dir.empty() ? "." : dir);
}

}  // namespace hf::cli
