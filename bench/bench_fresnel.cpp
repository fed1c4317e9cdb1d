// Measurement (not a test) of the rough_conductor Fresnel choices (docs/materials.md): renders the
// material scenes scenes/materials/fresnel_spheres_{fl11,a}.xml with
//   fourier (M+1 = --coefficients) x {exact, schlick, belcour}   and   spec32 x {exact, schlick, belcour}
// at --spp and at --ref-spp, and compares each with a spec32 exact reference at --ref-spp (another
// seed). Also the mean ΔE against the exact-Fresnel render of the same integrator, spp and seed
// ("vs exact"): the same paths, so it isolates the Fresnel model's bias from the noise. Reports mean / max ΔE76 (hydra_core/film/image_metrics.h, as `hydra-fourier compare`), the render
// time (best of --repeats, prepare included) and the coefficient memory of the conductors
// (CoefficientMaterial::coefficientMemoryBytes, summed over the 4 conductors).
// The Fresnel choice is switched by rewriting <fresnel type="exact"/> in the scene text in memory
// (LoadOptions::readFile), so the files on disk are never touched.
//
//   ./build/bench/bench_fresnel [--spp 64] [--ref-spp 2048] [--coefficients 16]
//        [--repeats 3] [--scenes fl11,a] [--csv out/fresnel.csv]
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "hydra_core/base/error.h"
#include "scene_io/hydra/hydra_loader.h"
#include "hydra_core/film/image_metrics.h"
#include "hydra_core/render/integrator.h"
#include "materials/coefficient_material.h"

using namespace hf;

struct Run {
  Image img;
  double seconds = 0;
  size_t coeffBytes = 0;
  std::string desc;
};

static std::string slurp(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  if (!f) fail("cannot open " + p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

static Run render(const std::string& scenePath, const std::string& fresnel, const std::string& integrator,
                  int coeffs, int spp, uint64_t seed) {
  std::string text = slurp(scenePath);
  const std::string from = "<fresnel type=\"exact\" />", to = "<fresnel type=\"" + fresnel + "\" />";
  int replaced = 0;
  for (size_t p = text.find(from); p != std::string::npos; p = text.find(from, p + to.size())) {
    text.replace(p, from.size(), to);
    ++replaced;
  }
  if (replaced == 0) fail(scenePath + ": no <fresnel type=\"exact\" /> to switch");
  LoadOptions lo;
  lo.readFile = [&](const std::string& path) -> std::optional<std::string> {
    if (path == scenePath) return text;
    return std::nullopt;
  };
  auto scene = loadHydraScene(scenePath, lo);
  ParamSet ps;
  if (integrator == "fourier") ps.set("coefficients", std::to_string(coeffs), SourceLoc{"bench", 0});
  auto integ = IntegratorRegistry::instance().create("integrator", integrator, SourceLoc{"bench", 0}, ps);
  ps.checkUnused("integrator");
  RenderOptions opt;
  opt.width = 96;
  opt.height = 96;
  opt.spp = spp;
  opt.seed = seed;
  Run r;
  auto t0 = std::chrono::steady_clock::now();
  integ->prepare(*scene, opt);
  integ->render(*scene, opt);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.img = integ->film().image();
  r.desc = integ->describe();
  for (const auto& m : scene->materials)
    if (m->typeName() == "rough_conductor")
      if (auto* cm = dynamic_cast<const CoefficientMaterial*>(m.get())) r.coeffBytes += cm->coefficientMemoryBytes();
  return r;
}

int main(int argc, char** argv) {
  int spp = 64, refSpp = 2048, coeffs = 16, repeats = 3;
  std::string scenes = "fl11,a", csvPath = "out/fresnel.csv";
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto next = [&]() { return std::string(i + 1 < argc ? argv[++i] : ""); };
    if (a == "--spp") spp = std::stoi(next());
    else if (a == "--ref-spp") refSpp = std::stoi(next());
    else if (a == "--coefficients") coeffs = std::stoi(next());
    else if (a == "--repeats") repeats = std::stoi(next());
    else if (a == "--scenes") scenes = next();
    else if (a == "--csv") csvPath = next();
    else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  std::ofstream csv(csvPath);
  if (csv) csv << "scene,integrator,fresnel,spp,seconds,mean_dE,max_dE,psnr,mean_dE_vs_exact,coeff_bytes\n";
  std::stringstream sl(scenes);
  std::string sc;
  try {
    while (std::getline(sl, sc, ',')) {
      std::string path = std::string(HF_SOURCE_DIR) + "/scenes/materials/fresnel_spheres_" + sc + ".xml";
      Run ref = render(path, "exact", "spec32", 0, refSpp, 987654321ull);
      std::printf("\n== %s: reference spec32 exact %d spp (%.1f s), 96x96; fourier M+1 = %d\n", sc.c_str(), refSpp,
                  ref.seconds, coeffs);
      std::printf("%-8s %-8s %6s %9s %9s %8s %8s %10s %12s\n", "integr.", "fresnel", "spp", "time s", "mean dE",
                  "max dE", "PSNR", "vs exact", "coef bytes");
      for (int s : {spp, refSpp})
        for (const char* integ : {"fourier", "spec32"}) {
          Image exactImg;
          for (const char* fr : {"exact", "schlick", "belcour"}) {
            Run best;
            int reps = s == spp ? repeats : 1;
            for (int r = 0; r < reps; ++r) {
              Run x = render(path, fr, integ, coeffs, s, 1);
              if (r == 0 || x.seconds < best.seconds) best = std::move(x);
            }
            CompareResult cr = compareImages(best.img, ref.img, CropRect{});
            if (std::string(fr) == "exact") exactImg = best.img;
            double vsExact = compareImages(best.img, exactImg, CropRect{}).meanDeltaE;
            std::printf("%-8s %-8s %6d %9.3f %9.4f %8.3f %8.2f %10.4f %12zu\n", integ, fr, s, best.seconds,
                        cr.meanDeltaE, cr.maxDeltaE, cr.psnr, vsExact, best.coeffBytes);
            std::fflush(stdout);
            if (csv)
              csv << sc << "," << integ << "," << fr << "," << s << "," << best.seconds << "," << cr.meanDeltaE << ","
                  << cr.maxDeltaE << "," << cr.psnr << "," << vsExact << "," << best.coeffBytes << "\n";
          }
        }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_fresnel: %s\n", e.what());
    return 1;
  }
  return 0;
}
