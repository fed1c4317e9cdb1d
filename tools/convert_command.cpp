// hydra-fourier convert IN.coeffs.exr OUT.{exr,png} [--color series|lut|zeroth|mese] [-gamma 2.2]
// Turns a coefficient image (written by the fourier integrator with write_coefficients=true) into
// colour by any of the conversion methods, so one render serves every method. Any other image (a
// render's own EXR: R, G, B[, A] or Y, with or without its exact-sum layer) is converted as it is,
// so that `convert render.exr render.png` writes the PNG the render would have written.
// hydra-fourier convert scene.gltf|scene.glb OUT_DIR ...: a glTF scene as Hydra XML (gltf_convert.h).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <cstring>
#include <string>
#include <vector>

#include "gltf_convert.h"
#include "scene_io/gltf/gltf_loader.h"
#include "hydra_core/film/image.h"
#include "scene_io/image/image_files.h"
#include "tools/args.h"
#include "tools/command.h"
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
    bool colorGiven = false;
    float gamma = 0;
    cli::CommandArgs args("hydra-fourier convert", kUsage);
    args.option({"--color"}, 1,
                [&](const std::string&, const cli::CommandArgs::Values& v) {
                  color = v[0];
                  colorGiven = true;
                  return std::string();
                })
        .option({"-gamma", "--gamma"}, 1,
                [&](const std::string& flag, const cli::CommandArgs::Values& v) {
                  const std::string& g = v[0];
                  char* end = nullptr;
                  gamma = g == "srgb" ? 0.0f : std::strtof(g.c_str(), &end);
                  if (g != "srgb" && (end == g.c_str() || *end != '\0' || !(gamma > 0) || !std::isfinite(gamma)))
                    return flag + " expects 'srgb' or a positive number (e.g. 2.2), got '" + g + "'";
                  return std::string();
                })
        .positional(in)
        .positional(out);
    if (auto status = args.parse(argc, argv)) return *status;
    if (in.empty() || out.empty()) return args.usageError("needs an input and an output file");
    if (color != "series" && color != "lut" && color != "zeroth" && color != "mese")
      return args.usageError("unknown --color '" + color + "'; valid choices are: series, lut, zeroth, mese");
    std::string ext = std::filesystem::path(out).extension().string();
    for (char& c : ext) c = char(std::tolower((unsigned char)c));
    if (ext != ".exr" && ext != ".png" && ext != ".jpg" && ext != ".jpeg" && ext != ".bmp")
      return args.usageError("output '" + out + "': unknown image format '" + ext + "'; use .exr, .png, .jpg or .bmp");
    try {
      Image src = readImage(in);
      if (!hasCoefficientChannels(src)) return convertImage(src, in, out, gamma, colorGiven);
      CoefficientImage ci = coefficientImageOf(std::move(src), in);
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
  // An image with a channel c00..cMM is a coefficient image; anything else is an ordinary image.
  static bool hasCoefficientChannels(const Image& img) {
    for (const std::string& n : img.channelNames)
      if (parseCoefficientChannel(n) >= 0) return true;
    return false;
  }
  // R, G, B (and A) by name, or Y; the exact-sum layer and other channels are dropped.
  static int convertImage(const Image& src, const std::string& in, const std::string& out, float gamma,
                          bool colorGiven) {
    auto index = [&](const char* name) {
      for (size_t c = 0; c < src.channelNames.size(); ++c)
        if (src.channelNames[c] == name) return int(c);
      return -1;
    };
    std::vector<int> pick;
    std::vector<std::string> names;
    if (index("R") >= 0 && index("G") >= 0 && index("B") >= 0) {
      for (const char* n : {"R", "G", "B", "A"})
        if (index(n) >= 0) pick.push_back(index(n)), names.emplace_back(n);
    } else if (index("Y") >= 0) {
      pick = {index("Y")};
      names = {"Y"};
    } else if (src.channelNames.empty()) {
      for (int c = 0; c < std::min(src.channels, 4); ++c) pick.push_back(c);  // unnamed channels
      for (int c : pick) names.push_back(c < int(src.channelNames.size()) ? src.channelNames[c] : std::to_string(c));
    }
    if (pick.empty()) fail(in + ": neither coefficient channels (c00..cMM) nor R, G, B or Y: nothing to convert");
    Image img(src.width, src.height, int(pick.size()));
    img.channelNames = names;
    for (size_t p = 0; p < size_t(src.width) * src.height; ++p)
      for (size_t k = 0; k < pick.size(); ++k) img.data[p * pick.size() + k] = src.data[p * src.channels + pick[k]];
    for (const auto& kv : src.attributes)
      if (kv.first.rfind("hydra_fourier:", 0) == 0 && kv.first != "hydra_fourier:film") img.attributes.push_back(kv);
    writeImage(out, img, gamma);
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    std::printf("%s: %dx%d, image (%s) -> %s\n", in.c_str(), img.width, img.height, list.c_str(), out.c_str());
    if (colorGiven)
      std::fprintf(stderr, "hydra-fourier convert: note: %s is not a coefficient image; --color does not apply\n",
                   in.c_str());
    return 0;
  }

  static constexpr const char* kUsage =
      "usage: hydra-fourier convert IN.coeffs.exr OUT.{exr,png,jpg,bmp} [--color series|lut|zeroth|mese]\n"
      "                             [-gamma 2.2|srgb]\n"
      "       hydra-fourier convert IMAGE.{exr,png,...} OUT.{exr,png,jpg,bmp} [-gamma 2.2|srgb]\n"
      "       hydra-fourier convert SCENE.{gltf,glb} OUT_DIR/ ...\n";
};

}  // namespace
HF_REGISTER_COMMAND(ConvertCommand, "convert", "coefficient EXR -> RGB image by any colour method; glTF -> Hydra XML scene");
}  // namespace hf
