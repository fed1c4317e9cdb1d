// Speed/accuracy measurements of the Fourier integrators against the wavelength baselines
// (the paper's Table 1 and Figures 6/10). Not a test: run on an idle machine.
//
//   bench_scenes --scene scenes/fourier/scene2_peaks.xml --out out/scene2 [--width 128 --height 128]
//                [--spp 64] [--ref-spp 4096] [--experiments table,spp,m] [--coefficients N|0=auto]
//                [--repeats R (best of R timings)]
//   bench_scenes --scene ... --experiments speed --repeats 5 [--out DIR]
//                time only (no reference): spectral, spec32 and fourier configurations (automatic M
//                unless --coefficients), repetitions interleaved round-robin; prints the median
//                and minimum per configuration and the median ratios fourier/spec32 and
//                fourier/spectral; writes speed.csv. The SIMD level is the process's (HF_SIMD).
//                The time is prepare() + render() (load excluded); prepare() alone is printed
//                beside it. [--configs spectral,spec32,fourier-zeroth-coefficients] runs only
//                those configurations (labels as printed; a ratio of a missing one is nan).
//
// Writes CSV files into --out (table.csv, spp.csv, m.csv) and the reference EXR (cached: reused
// if it exists with the same size and spp). Every configuration renders the same scene, same
// resolution, same seed, in this one process. Metrics are those of `hydra-fourier compare`
// (hydra_core/film/image_metrics.h) plus the relative deviation of the image's mean colour per channel.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "bench_common.h"
#include "hydra_core/film/image_metrics.h"
#include "hydra_fourier/simd.h"
#include "scene_io/image/image_files.h"

using namespace hf;

using bench::Config;
using bench::meanColour;

struct Result {
  double seconds = 0, meanDE = 0, maxDE = 0, psnr = 0, rmse = 0;
  Vec3 meanDev;  // relative deviation of the mean colour per channel
  std::string description;
};

static bench::SceneOptions gOpt{"bench", std::string(HF_SOURCE_DIR) + "/scenes/fourier/scene2_peaks.xml", "",
                                "out/bench_scenes", 128, 128, 64, 4096};

static Result measure(const Config& c, const Image& ref, int spp, uint64_t seed) {
  Result r;
  Image img = bench::render(gOpt, c, spp, seed, &r.seconds, &r.description);
  CompareResult cr = compareImages(img, ref, CropRect{});
  r.meanDE = cr.meanDeltaE;
  r.maxDE = cr.maxDeltaE;
  r.psnr = cr.psnr;
  r.rmse = cr.rmse;
  Vec3 m = meanColour(img), mr = meanColour(ref);
  for (int k = 0; k < 3; ++k) r.meanDev[k] = mr[k] != 0 ? m[k] / mr[k] - 1 : 0;
  return r;
}

int main(int argc, char** argv) {
  std::string experiments = "table,spp,m";
  int repeats = 1;
  std::string coeffs = "0";  // fourier M+1 for the table and spp sweep (0 = automatic)
  std::string onlyConfigs;   // speed: ",label,label," of the configurations to run (empty: all)
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto next = [&]() { return std::string(i + 1 < argc ? argv[++i] : ""); };
    if (gOpt.parse(a, next)) continue;
    if (a == "--repeats") repeats = std::stoi(next());
    else if (a == "--experiments") experiments = next();
    else if (a == "--coefficients") coeffs = next();
    else if (a == "--configs") onlyConfigs = "," + next() + ",";
    else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  const std::string& out = gOpt.out;
  const int W = gOpt.width, H = gOpt.height, spp = gOpt.spp, refSpp = gOpt.refSpp;
  std::filesystem::create_directories(out);
  if (experiments == "speed") {
    // Time only, no reference. Round-robin repetitions so that a change of machine load hits
    // every configuration alike.
    std::vector<Config> cfgs = {
        {"spectral", "spectral", {}},
        {"spec32", "spec32", {}},
        {"fourier-zeroth-coefficients", "fourier", {{"coefficients", coeffs}}},
        {"fourier-zeroth-coefficients-unfolded", "fourier", {{"coefficients", coeffs}, {"fold_products", "false"}}},
        {"fourier-zeroth-rgb", "fourier", {{"coefficients", coeffs}, {"framebuffer", "rgb"}}},
        {"fourier-series-rgb", "fourier", {{"coefficients", coeffs}, {"framebuffer", "rgb"}, {"color", "series"}}},
        {"fourier-lut-rgb", "fourier", {{"coefficients", coeffs}, {"framebuffer", "rgb"}, {"color", "lut"}}},
    };
    std::vector<std::vector<double>> t(cfgs.size()), tp(cfgs.size());
    std::vector<std::string> desc(cfgs.size());
    auto wanted = [&](size_t i) { return onlyConfigs.empty() || onlyConfigs.find("," + cfgs[i].label + ",") != std::string::npos; };
    for (int r = 0; r < std::max(1, repeats); ++r)
      for (size_t i = 0; i < cfgs.size(); ++i) {
        if (!wanted(i)) continue;
        double sec = 0, prep = 0;
        bench::render(gOpt, cfgs[i], spp, 1, &sec, &desc[i], &prep);
        t[i].push_back(sec);
        tp[i].push_back(prep);
      }
    auto median = [](std::vector<double> v) {
      if (v.empty()) return std::nan("");
      std::sort(v.begin(), v.end());
      const size_t m = v.size() / 2;
      return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
    };
    std::printf("scene %s, %dx%d, %d spp, %d repetitions, kernels %s\n", gOpt.scene.c_str(), W, H, spp,
                std::max(1, repeats), fourier::kernelSummary().c_str());
    std::printf("%-38s %9s %9s %10s  %s\n", "config", "median s", "min s", "prepare s", "description");
    std::ofstream csv(out + "/speed.csv");
    csv << "config,median_seconds,min_seconds,median_prepare_seconds,repeats,kernels,description\n";
    std::vector<double> med(cfgs.size());
    for (size_t i = 0; i < cfgs.size(); ++i) {
      med[i] = median(t[i]);
      if (t[i].empty()) continue;
      const double mn = *std::min_element(t[i].begin(), t[i].end()), mp = median(tp[i]);
      std::printf("%-38s %9.3f %9.3f %10.4f  %s\n", cfgs[i].label.c_str(), med[i], mn, mp, desc[i].c_str());
      csv << cfgs[i].label << "," << med[i] << "," << mn << "," << mp << "," << t[i].size() << ",\""
          << fourier::kernelSummary() << "\",\"" << desc[i] << "\"\n";
    }
    std::printf("fourier/spec32 %.3f  fourier/spectral %.3f  unfolded/spec32 %.3f  "
                "series-rgb/zeroth-rgb %.3f  lut-rgb/zeroth-rgb %.3f\n",
                med[2] / med[1], med[2] / med[0], med[3] / med[1], med[5] / med[4], med[6] / med[4]);
    return 0;
  }
  // Reference: spec32 at high spp, cached.
  std::string refPath = out + "/reference_spec32_" + std::to_string(W) + "x" + std::to_string(H) + "_" +
                        std::to_string(refSpp) + "spp.exr";
  Image ref;
  if (std::filesystem::exists(refPath)) {
    ref = readImage(refPath);
    std::printf("reference: %s (cached)\n", refPath.c_str());
  } else {
    double sec = 0;
    ref = bench::render(gOpt, {"ref", "spec32", {}}, refSpp, 987654321ull, &sec);
    writeImage(refPath, ref);
    std::printf("reference: spec32 %d spp in %.1f s -> %s\n", refSpp, sec, refPath.c_str());
    // Its own noise: a second reference with another seed at a quarter of the spp, scaled by 1/2.
    double sec2 = 0;
    Image ref2 = bench::render(gOpt, {"ref", "spec32", {}}, refSpp / 4, 123456789ull, &sec2);
    CompareResult cr = compareImages(ref2, ref, CropRect{});
    std::printf("reference noise: a %d-spp spec32 render differs from it by mean dE %.4f, PSNR %.2f dB; "
                "the reference itself is about half as noisy\n", refSpp / 4, cr.meanDeltaE, cr.psnr);
  }

  auto has = [&](const char* e) { return experiments.find(e) != std::string::npos; };
  if (has("table")) {
    std::vector<Config> cfgs;
    for (const char* fb : {"coefficients", "rgb"})
      for (const char* col : {"series", "lut", "zeroth", "mese"})
        cfgs.push_back({std::string("fourier-") + col + "-" + fb, "fourier",
                        {{"color", col}, {"framebuffer", fb}, {"coefficients", coeffs}}});
    cfgs.push_back({"spectral", "spectral", {}});
    cfgs.push_back({"spec32", "spec32", {}});
    std::ofstream csv(out + "/table.csv");
    csv << "config,seconds,mean_dE,max_dE,psnr,rmse,mean_dev_r,mean_dev_g,mean_dev_b,description\n";
    std::printf("\n%-30s %8s %9s %8s %8s %22s\n", "config", "time s", "mean dE", "PSNR", "RMSE", "mean colour dev (RGB)");
    for (const Config& c : cfgs) {
      Result best;
      for (int r = 0; r < repeats; ++r) {
        Result x = measure(c, ref, spp, 1);
        if (r == 0 || x.seconds < best.seconds) best = x;
      }
      std::printf("%-30s %8.3f %9.4f %8.2f %8.4f   %+6.2f%% %+6.2f%% %+6.2f%%\n", c.label.c_str(), best.seconds,
                  best.meanDE, best.psnr, best.rmse, 100 * best.meanDev[0], 100 * best.meanDev[1],
                  100 * best.meanDev[2]);
      csv << c.label << "," << best.seconds << "," << best.meanDE << "," << best.maxDE << "," << best.psnr << ","
          << best.rmse << "," << best.meanDev[0] << "," << best.meanDev[1] << "," << best.meanDev[2] << ",\""
          << best.description << "\"\n";
    }
  }
  if (has("spp")) {
    std::ofstream csv(out + "/spp.csv");
    csv << "config,spp,seconds,mean_dE,psnr\n";
    std::vector<Config> cfgs = {{"fourier", "fourier", {{"coefficients", coeffs}}},
                                {"spec32", "spec32", {}},
                                {"spectral", "spectral", {}}};
    std::printf("\n%-10s %6s %8s %9s %8s\n", "config", "spp", "time s", "mean dE", "PSNR");
    for (const Config& c : cfgs)
      for (int s = 1; s <= 256; s *= 2) {
        Result x = measure(c, ref, s, 1);
        std::printf("%-10s %6d %8.3f %9.4f %8.2f\n", c.label.c_str(), s, x.seconds, x.meanDE, x.psnr);
        csv << c.label << "," << s << "," << x.seconds << "," << x.meanDE << "," << x.psnr << "\n";
      }
  }
  if (has("m")) {
    std::ofstream csv(out + "/m.csv");
    csv << "coefficients,seconds,mean_dE,psnr,mean_dev_r,mean_dev_g,mean_dev_b\n";
    std::printf("\n%6s %8s %9s %8s %22s\n", "M+1", "time s", "mean dE", "PSNR", "mean colour dev (RGB)");
    for (int n : {4, 6, 8, 12, 16, 24, 32}) {
      Result x = measure({"fourier", "fourier", {{"coefficients", std::to_string(n)}}}, ref, spp, 1);
      std::printf("%6d %8.3f %9.4f %8.2f   %+6.2f%% %+6.2f%% %+6.2f%%\n", n, x.seconds, x.meanDE, x.psnr,
                  100 * x.meanDev[0], 100 * x.meanDev[1], 100 * x.meanDev[2]);
      csv << n << "," << x.seconds << "," << x.meanDE << "," << x.psnr << "," << x.meanDev[0] << "," << x.meanDev[1]
          << "," << x.meanDev[2] << "\n";
    }
  }
  return 0;
}
