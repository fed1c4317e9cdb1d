// hydra-fourier validate scene.xml [-scn_dir DIR]
// Loads a Hydra scene and builds everything (meshes, textures, spectra, material and light
// plugins) without rendering; prints the counts and exits 0, or prints "file:line: what is wrong"
// and exits 1; a bad command line exits 2.
#include <cstdio>
#include <cstring>
#include <iostream>

#include "hydra_core/base/diagnostics.h"
#include "hydra_core/render/integrator.h"
#include "tools/args.h"
#include "tools/command.h"
#include "tools/scene_file.h"

namespace hf {
namespace {

struct ValidateCommand : Command {
  int run(int argc, char** argv) override {
    std::string scenePath;
    cli::SceneFileOptions so;  // "<embedded>/..." paths name the default scene compiled into the executable
    LoadOptions& opt = so.hydra;
    cli::CommandArgs args("hydra-fourier validate", kUsage, kHelp);
    args.text({"-scn_dir", "--scn_dir"}, opt.sceneDir)
        .flag({"--strict", "-strict"}, opt.strict)
        .text({"-in"}, scenePath)
        .positional(scenePath)
        .extraArgument([&](const std::string& a) {
          return "more than one scene file given ('" + scenePath + "', '" + a + "')";
        });
    if (auto status = args.parse(argc, argv)) return *status;
    if (scenePath.empty()) return args.usageError("missing the scene file");
    try {
      so.gltf.strict = opt.strict;
      std::unique_ptr<Scene> s = cli::loadSceneFile(scenePath, so);
      size_t meshTris = 0;
      for (const auto& m : s->meshes) meshTris += m.triangleCount();
      std::printf("scene:       %s (paths relative to %s)\n", scenePath.c_str(), s->dir.c_str());
      std::printf("meshes:      %zu (%zu triangles)\n", s->meshes.size(), meshTris);
      std::printf("instances:   %zu (%zu triangles)\n", s->instances.size(), s->triangleCount());
      std::printf("materials:   %zu:", s->materials.size());
      for (size_t i = 0; i < s->materials.size(); ++i)
        std::printf("%s %s(%s)", i ? "," : "", s->materialNames[i].c_str(), s->materials[i]->typeName().c_str());
      std::printf("\n");
      std::printf("lights:      %zu:", s->lights.size());
      for (size_t i = 0; i < s->lights.size(); ++i)
        std::printf("%s %s (power %.4g%s)", i ? "," : "", s->lights[i]->typeName().c_str(), s->lights[i]->power(),
                    s->lights[i]->visible() ? "" : ", invisible");
      std::printf("\n");
      std::printf("spectra:     %zu\n", s->spectra.size());
      std::printf("textures:    %zu\n", s->textures.size());
      const Camera& c = s->camera;
      std::printf("camera:      fov %g, position (%g %g %g), look_at (%g %g %g), up (%g %g %g), exposure %g%s\n", c.fovY,
                  c.position.x, c.position.y, c.position.z, c.lookAt.x, c.lookAt.y, c.lookAt.z, c.up.x, c.up.y, c.up.z,
                  c.exposure, c.lensRadius > 0 ? ", depth of field" : "");
      const RenderSettings& r = s->settings;
      std::printf("settings:    %dx%d, %d spp, trace_depth %d, diff_trace_depth %d\n", r.width, r.height, r.spp,
                  r.traceDepth, r.diffTraceDepth);
      // The integrator and its parameters are checked too, and it is prepared for the scene
      // (acceleration structure, projections, the automatic choices), so that what is printed
      // is what a render of this scene uses (e.g. the fourier integrator's M+1).
      const auto& integrators = IntegratorRegistry::instance();
      ParamSet params = s->integrator.params;  // a copy: the queried-marks stay local
      std::string described = s->integrator.type;
      if (!integrators.names().empty()) {
        auto integ = integrators.create("integrator", s->integrator.type, s->integrator.loc, params);
        params.checkUnused("integrator '" + s->integrator.type + "'");
        RenderOptions ro;
        ro.width = r.width;
        ro.height = r.height;
        ro.spp = r.spp;
        integ->prepare(*s, ro);
        described = integ->describe();
      }
      std::printf("integrator:  %s", described.c_str());
      for (const auto& n : params.names()) std::printf(" %s=%s", n.c_str(), params.getString(n, "").c_str());
      std::printf("\n");
      auto warnings = summarizeWarnings(s->warnings);
      for (const auto& w : warnings) std::fprintf(stderr, "%s\n", w.c_str());
      std::printf("warnings:    %zu\n", s->warnings.size());
      std::printf("OK\n");
      return 0;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "hydra-fourier validate: %s\n", e.what());
      return 1;
    }
  }

 private:
  static constexpr const char* kUsage = "usage: hydra-fourier validate scene.xml [-scn_dir DIR]\n";
  static constexpr const char* kHelp =
      "usage: hydra-fourier validate scene.xml|scene.gltf|scene.glb [-scn_dir DIR] [--strict]\n"
      "Loads the scene, builds every material and light, renders nothing; prints the\n"
      "warnings (recognised features that are not implemented, and what is done instead).\n"
      "--strict makes every such warning an error.\n";
};

}  // namespace

HF_REGISTER_COMMAND(ValidateCommand, "validate", "load a scene and build everything without rendering; print counts");

}  // namespace hf
