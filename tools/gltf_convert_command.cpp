// hydra-fourier convert scene.gltf|scene.glb OUT_DIR [-cam_id K] [--camera NAME] [--no-default-light]
//                                                    [-settings FILE] [--strict] [--quiet]
// Writes the Hydra XML equivalent of a glTF scene: OUT_DIR/scene.xml, OUT_DIR/meshes/<i>.vsgf,
// OUT_DIR/textures/<i>_<name> (the images as they are in the glTF: PNG/JPEG bytes, sRGB colour
// textures referenced with input_gamma="srgb"). Rendering OUT_DIR/scene.xml gives the same image,
// bit for bit, as rendering the glTF with the same options (tests/scenes/test_gltf.cpp).
#include "gltf_convert.h"

#include <cstdio>
#include <cstdlib>
#include <string>

#include "scene_io/gltf/gltf_loader.h"
#include "scene_io/hydra/render_settings_file.h"

namespace hf {

int runGltfConvert(int argc, char** argv) {
  const char* usage =
      "usage: hydra-fourier convert scene.gltf|scene.glb OUT_DIR [-cam_id K] [--camera NAME] [--no-default-light]\n"
      "                             [-settings FILE] [--strict] [--quiet]\n";
  std::string in, out, settings;
  GltfOptions opt;
  bool quiet = false;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "hydra-fourier convert: option %s needs a value\n%s", a.c_str(), usage);
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "-cam_id" || a == "--cam_id") {
      std::string v = value();
      char* end = nullptr;
      long k = std::strtol(v.c_str(), &end, 10);
      if (v.empty() || *end || k < 0) {
        std::fprintf(stderr, "hydra-fourier convert: -cam_id expects a non-negative integer, got '%s'\n", v.c_str());
        return 2;
      }
      opt.cameraIndex = int(k);
    } else if (a == "--camera" || a == "-camera") {
      opt.camera = value();
    } else if (a == "--no-default-light" || a == "-no-default-light") {
      opt.defaultLight = false;
    } else if (a == "-settings" || a == "--settings") {
      settings = value();
    } else if (a == "--strict" || a == "-strict") {
      opt.strict = true;
    } else if (a == "--quiet" || a == "-quiet" || a == "-q") {
      quiet = true;
    } else if (a == "--help" || a == "-h") {
      std::fputs(usage, stdout);
      return 0;
    } else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "hydra-fourier convert: unknown option '%s'\n%s", a.c_str(), usage);
      return 2;
    } else if (in.empty()) {
      in = a;
    } else if (out.empty()) {
      out = a;
    } else {
      std::fprintf(stderr, "hydra-fourier convert: unexpected argument '%s'\n%s", a.c_str(), usage);
      return 2;
    }
  }
  if (in.empty() || out.empty()) {
    std::fputs(usage, stderr);
    return 2;
  }
  try {
    SceneDescription d = describeGltf(in, opt);
    if (!settings.empty())
      for (const Warning& w : applyRenderSettingsFile(settings, d.settings, d.integrator, opt.strict)) d.warnings.push_back(w);
    if (!quiet) {
      for (const auto& w : summarizeWarnings(d.warnings)) std::fprintf(stderr, "hydra-fourier: %s\n", w.c_str());
      for (const auto& n : d.notes) std::fprintf(stderr, "hydra-fourier: %s\n", n.c_str());
    }
    std::string xml = writeHydraScene(d, out);
    if (!quiet)
      std::printf("%s -> %s (%zu meshes, %zu materials, %zu lights, %zu textures, %zu instances)\n", in.c_str(), xml.c_str(),
                  d.meshes.size(), d.materials.size(), d.lights.size(), d.textures.size(), d.instances.size());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hydra-fourier: %s\n", e.what());
    return 1;
  }
}

}  // namespace hf
