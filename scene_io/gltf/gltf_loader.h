// glTF 2.0 scenes (.gltf with external or data: URIs, .glb) through Debian's libtinygltf, into the
// same Scene model the Hydra loader produces. docs/gltf.md documents every mapping, default and error.
//
//   hf::GltfOptions opt;
//   opt.camera = "Camera.001";                 // or opt.cameraIndex = 1; default: the first camera
//   auto scene = hf::loadGltfScene("model.glb", opt);
//
// The glTF is first translated into a SceneDescription (scene_description.h: meshes, texture files,
// Hydra-style material and light elements), then built by the material/light plugins exactly as a
// Hydra XML scene would be; `hydra-fourier convert model.glb dir/` writes that description as a
// Hydra XML scene, which renders bit for bit like the glTF itself.
//
// Errors (hf::Error) are located: "file: accessor 4 (indices of mesh 0 'Box' primitive 0): ...
// byte offset ...". Recognised-but-unsupported features are warnings in SceneDescription::warnings
// (with strict = true, errors).
#pragma once
#include <memory>
#include <string>

#include "hydra_core/render/scene.h"
#include "scene_io/scene_description.h"

namespace hf {

struct GltfOptions {
  int cameraIndex = -1;      // -cam_id: index into the file's cameras (-1 = the first one placed by a node)
  std::string camera;        // --camera NAME: a camera's name or the name of the node that holds it
  bool defaultLight = true;  // add the default environment (uniform white sky, radiance 1) if the file has no light
  float defaultLightRadiance = 1.0f;
  bool strict = false;       // warnings become errors
  int width = 512;           // image width the camera's aspect ratio turns into a height
};

// True for .gltf / .glb paths (case-insensitive).
bool isGltfPath(const std::string& path);

SceneDescription describeGltf(const std::string& path, const GltfOptions& opt = {});
std::unique_ptr<Scene> loadGltfScene(const std::string& path, const GltfOptions& opt = {});

}  // namespace hf
