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
#include "tools/args.h"
#include "scene_io/hydra/render_settings_file.h"

namespace hf {

int runGltfConvert(int argc, char** argv) {
  const char* usage =
      "usage: hydra-fourier convert scene.gltf|scene.glb OUT_DIR [-cam_id K] [--camera NAME] [--no-default-light]\n"
      "                             [-settings FILE] [--strict] [--quiet]\n";
  std::string in, out, settings;
  GltfOptions opt;
  bool quiet = false;
  cli::CommandArgs args("hydra-fourier convert", usage);
  args.option({"-cam_id", "--cam_id"}, 1,
              [&](const std::string&, const cli::CommandArgs::Values& v) {
                char* end = nullptr;
                long k = std::strtol(v[0].c_str(), &end, 10);
                if (v[0].empty() || *end || k < 0) return "-cam_id expects a non-negative integer, got '" + v[0] + "'";
                opt.cameraIndex = int(k);
                return std::string();
              })
      .text({"--camera", "-camera"}, opt.camera)
      .option({"--no-default-light", "-no-default-light"}, 0,
              [&](const std::string&, const cli::CommandArgs::Values&) {
                opt.defaultLight = false;
                return std::string();
              })
      .text({"-settings", "--settings"}, settings)
      .flag({"--strict", "-strict"}, opt.strict)
      .flag({"--quiet", "-quiet", "-q"}, quiet)
      .unknownOption([](const std::string& a) { return "unknown option '" + a + "'"; })
      .missingValue([](const std::string& a) { return "option " + a + " needs a value"; })
      .positional(in)
      .positional(out);
  if (auto status = args.parse(argc, argv)) return *status;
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
