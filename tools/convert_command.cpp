// hydra-fourier convert IN.coeffs.exr OUT.{exr,png} [--color series|lut|zeroth|mese] [-gamma 2.2]
// Turns a coefficient image (written by the fourier integrator with write_coefficients=true) into
// colour by any of the conversion methods, so one render serves every method.
// hydra-fourier convert scene.gltf|scene.glb OUT_DIR ...: a glTF scene as Hydra XML (gltf_convert.h).
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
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
      } else if ((a == "-gamma" || a == "--gamma") && i + 1 < argc) {
        std::string g = argv[++i];
        char* end = nullptr;
        gamma = g == "srgb" ? 0.0f : std::strtof(g.c_str(), &end);
        if (g != "srgb" && (end == g.c_str() || *end != '\0' || !(gamma > 0) || !std::isfinite(gamma)))
          return usage(a + " expects 'srgb' or a positive number (e.g. 2.2), got '" + g + "'");
      } else if (a == "--help" || a == "-h") {
        std::fputs(kUsage, stdout);
        return 0;
      } else if (!a.empty() && a[0] == '-') {
        return usage("unknown or incomplete option '" + a + "'");
      } else if (in.empty()) {
        in = a;
      } else if (out.empty()) {
        out = a;
      } else {
        return usage("unexpected argument '" + a + "'");
      }
    }
    if (in.empty() || out.empty()) return usage("needs an input and an output file");
    if (color != "series" && color != "lut" && color != "zeroth" && color != "mese")
      return usage("unknown --color '" + color + "'; valid choices are: series, lut, zeroth, mese");
    std::string ext = std::filesystem::path(out).extension().string();
    for (char& c : ext) c = char(std::tolower((unsigned char)c));
    if (ext != ".exr" && ext != ".png" && ext != ".jpg" && ext != ".jpeg" && ext != ".bmp")
      return usage("output '" + out + "': unknown image format '" + ext + "'; use .exr, .png, .jpg or .bmp");
    try {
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
    } catch (const Error& e) {
      std::fprintf(stderr, "hydra-fourier convert: %s\n", e.what());
      return 1;
    }
    return 0;
  }

 private:
  static constexpr const char* kUsage =
      "usage: hydra-fourier convert IN.coeffs.exr OUT.{exr,png,jpg,bmp} [--color series|lut|zeroth|mese]\n"
      "                             [-gamma 2.2|srgb]\n";
  static int usage(const std::string& msg) {
    std::fprintf(stderr, "hydra-fourier convert: %s\n%s", msg.c_str(), kUsage);
    return 2;
  }
};

}  // namespace
HF_REGISTER_COMMAND(ConvertCommand, "convert", "coefficient EXR -> RGB image by any colour method; glTF -> Hydra XML scene");
}  // namespace hf
