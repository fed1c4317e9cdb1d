// hydra-fourier convert scene.gltf|scene.glb OUT_DIR [options]: the glTF as a Hydra XML scene
// (OUT_DIR/scene.xml + meshes/*.vsgf + textures/*). Called by the `convert` command for glTF inputs.
#pragma once

namespace hf {
int runGltfConvert(int argc, char** argv);  // argv[0] = "convert"
}
