// hydra-fourier convert IN.coeffs.exr OUT.{exr,png} [--color series|lut|zeroth|mese] [-gamma 2.2]
// Turns a coefficient image (written by the fourier integrator with write_coefficients=true) into
// colour by any of the conversion methods, so one render serves every method.
// hydra-fourier convert scene.gltf|scene.glb OUT_DIR ...: a glTF scene as Hydra XML (gltf_convert.h).
#include <cstdio>
#include <cstring>
#include <string>

#include "gltf_convert.h"
#include "hydra_core/gltf_loader.h"
#include "hydra_core/image.h"
#include "hydra_core/integrator.h"
#include "integrators/fourier_common.h"

namespace hf {
namespace {

struct ConvertCommand : Command {
  int run(int argc, char** argv) override {
    for (int i = 1; i < argc; ++i)
      if (argv[i][0] != '-') {
        if (isGltfPath(argv[i])) return runGltfConvert(argc, argv);
        break;
      }
    std::string in, out, color = "zeroth";
    float gamma = 0;
    for (int i = 1; i < argc; ++i) {
      std::string a = argv[i];
      if (a == "--color" && i + 1 < argc) {
        color = argv[++i];
      } else if (a == "-gamma" && i + 1 < argc) {
        std::string g = argv[++i];
        gamma = g == "srgb" ? 0.0f : std::stof(g);
      } else if (a == "--help" || a == "-h") {
        std::puts("usage: hydra-fourier convert IN.coeffs.exr OUT.{exr,png} [--color series|lut|zeroth|mese] [-gamma 2.2|srgb]");
        return 0;
      } else if (in.empty()) {
        in = a;
      } else if (out.empty()) {
        out = a;
      } else {
        std::fprintf(stderr, "hydra-fourier convert: unexpected argument '%s'\n", a.c_str());
        return 2;
      }
    }
    if (in.empty() || out.empty()) {
      std::fprintf(stderr, "usage: hydra-fourier convert IN.coeffs.exr OUT.{exr,png} [--color METHOD]\n");
      return 2;
    }
    if (color != "series" && color != "lut" && color != "zeroth" && color != "mese") {
      std::fprintf(stderr, "hydra-fourier convert: unknown --color '%s'; valid choices are: series, lut, zeroth, mese\n",
                   color.c_str());
      return 2;
    }
    CoefficientImage ci = readCoefficientExr(in);
    const fourier::CoeffFramebuffer& fb = ci.fb;
    ParamSet none;
    FourierSetup setup(none);
    fourier::MeseCounts mese;
    Image img = setup.framebufferToRGB(fb, parseColorMethod(color), 1.0f, &mese);
    // The render's description (scene, samples, partial state) goes along, with the method used.
    for (const auto& kv : ci.attributes)
      if (kv.first.rfind("hydra_fourier:", 0) == 0 && kv.first != "hydra_fourier:film") img.attributes.push_back(kv);
    img.attributes.emplace_back("hydra_fourier:color", color + " (hydra-fourier convert " + in + ")");
    writeImage(out, img, gamma);
    std::printf("%s: %dx%d, M+1 = %d, colour by %s -> %s\n", in.c_str(), fb.width(), fb.height(), fb.size(),
                color.c_str(), out.c_str());
    if (color == "mese") std::printf("%s\n", meseSummaryLine(mese, "pixels").c_str());
    return 0;
  }
};

}  // namespace
HF_REGISTER_COMMAND(ConvertCommand, "convert", "coefficient EXR -> RGB image by any colour method; glTF -> Hydra XML scene");
}  // namespace hf
