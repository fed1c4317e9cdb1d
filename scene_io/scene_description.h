// A scene described in the Hydra format's own terms, before any plugin is built: meshes, texture
// files, material and light elements (as in-memory parameter trees with Hydra XML's names and
// attribute syntax), instances, camera and render settings. Loaders of other formats (glTF,
// gltf_loader.h) translate into it; buildScene() turns it into a Scene through the same material and
// light plugins, with the same parameter semantics, as the Hydra XML loader; writeHydraScene()
// writes it as a Hydra XML scene (+ .vsgf meshes + texture files) that the Hydra loader reads back
// into an identical Scene (bit for bit: numbers are written with round-trip precision).
#pragma once
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "hydra_core/base/diagnostics.h"
#include "hydra_core/base/number_format.h"
#include "hydra_core/render/scene.h"
#include "scene_io/param_node.h"

namespace hf {

struct TextureSource {
  std::string name;  // a file name with the image's extension (e.g. "image3_albedo.png")
  std::string file;  // an image file on disk, or empty when `bytes` holds the encoded image
  std::string bytes; // the encoded image (PNG/JPEG/...) for embedded images
};

struct MaterialDef {
  int id = 0;        // materials_lib id (Mesh::materialIds refer to it)
  std::string name, type;
  ParamNode node;    // the <material> element (its children are the parameters)
};

struct LightDef {
  std::string name, type;
  ParamNode node;    // the <light> element (shape/distribution attributes, children)
  Mat4 matrix;       // the instance_light matrix
  bool visible = true;
};

struct SceneDescription {
  std::string path;  // the source file
  std::vector<Mesh> meshes;
  std::vector<TextureSource> textures;  // textures_lib id = index
  std::vector<MaterialDef> materials;   // ids 0..n-1 in this order
  std::vector<LightDef> lights;         // each has one instance_light, in this order
  std::vector<Instance> instances;      // Instance::light = index into lights (visible mesh of an area light)
  Camera camera;
  bool hasCamera = true;
  RenderSettings settings;
  IntegratorSpec integrator;
  std::vector<Warning> warnings;   // recognised-but-unsupported features (diagnostics.h); become Scene::warnings
  std::vector<std::string> notes;  // informational (e.g. ignored occlusion textures), "file: note: ..."
  bool strict = false;             // plugins' unsupported() warnings are errors (--strict)
};

// The description as a Hydra document (scene_io/param_node.h): textures_lib, materials_lib,
// geometry_lib, lights_lib, cam_lib, render_lib and scenes, as writeHydraScene writes them.
ParamNode hydraDocument(const SceneDescription& desc);

// Builds the Scene: hydraDocument(desc) read by the scene builder that reads Hydra XML
// (scene_io/hydra/hydra_loader.h), with the meshes and textures taken from desc instead of files.
// `dir` becomes Scene::dir. Errors name desc.path and the material or light.
std::unique_ptr<Scene> buildScene(SceneDescription desc, const std::string& dir);

// Writes outDir/scene.xml, outDir/meshes/*.vsgf and outDir/textures/* (created as needed).
// Returns the path of the XML file.
std::string writeHydraScene(const SceneDescription& desc, const std::string& outDir);

}  // namespace hf
