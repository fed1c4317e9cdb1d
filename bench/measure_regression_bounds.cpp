// The measurements behind the bounds of the image-regression tests (tests/regression/
// test_regression.cpp, docs/contributing.md "Regression references"):
//   seeds        every case rendered with seeds 1..8 against its stored reference: each seed's
//                metrics, and the best and worst over the seeds (a bound sits a modest margin
//                above the worst seed);
//   sensitivity  the smallest uniform brightness error (the test seed's image × k) that each case's
//                bounds detect: E/P = full-resolution mean ΔE / PSNR broken, e/p = 4×4-block ones.
//
//   ./build/bench/measure_regression_bounds [seeds|sensitivity|all]      (default: all)
#include <cstdio>
#include <cstring>

#include "tests/regression/regression_cases.h"

using namespace hf::test::regression;

namespace {

void seedSpread() {
  for (const Case& c : runnableCases()) {
    Metrics worst{0, 1e9, 0, 1e9}, best{1e9, 0, 1e9, 0};
    for (uint64_t seed = 1; seed <= 8; ++seed) {
      Metrics m = measure(render(c.scene, c.integrator, c.params, c.spp, seed), reference(c.scene));
      worst.meanDE = std::max(worst.meanDE, m.meanDE);
      worst.psnr = std::min(worst.psnr, m.psnr);
      worst.coarseMeanDE = std::max(worst.coarseMeanDE, m.coarseMeanDE);
      worst.coarsePSNR = std::min(worst.coarsePSNR, m.coarsePSNR);
      best.meanDE = std::min(best.meanDE, m.meanDE);
      best.psnr = std::max(best.psnr, m.psnr);
      best.coarseMeanDE = std::min(best.coarseMeanDE, m.coarseMeanDE);
      best.coarsePSNR = std::max(best.coarsePSNR, m.coarsePSNR);
      std::printf("  %-22s seed %d: %s\n", c.name.c_str(), int(seed), str(m).c_str());
    }
    std::printf("[ best     ] %-22s %s\n", c.name.c_str(), str(best).c_str());
    std::printf("[ worst    ] %-22s %s (bounds: mean dE %.2f, PSNR %.0f | blocks: %.2f, %.0f)\n", c.name.c_str(),
                str(worst).c_str(), c.maxMeanDE, c.minPSNR, c.maxCoarseMeanDE, c.minCoarsePSNR);
    std::fflush(stdout);
  }
}

void brightnessSensitivity() {
  for (const Case& c : runnableCases()) {
    Image img = render(c.scene, c.integrator, c.params, c.spp, kSeed);
    std::string line;
    for (float k : {1.01f, 1.02f, 1.03f, 1.04f, 1.05f, 1.07f}) {
      Metrics m = measure(scaled(img, k), reference(c.scene));
      std::string b;
      if (m.meanDE > c.maxMeanDE) b += "E";
      if (m.psnr < c.minPSNR) b += "P";
      if (m.coarseMeanDE > c.maxCoarseMeanDE) b += "e";
      if (m.coarsePSNR < c.minCoarsePSNR) b += "p";
      char buf[64];
      std::snprintf(buf, sizeof buf, "  x%.2f:%-4s", k, b.empty() ? "-" : b.c_str());
      line += buf;
    }
    std::printf("[ sensitiv ] %-22s%s\n", c.name.c_str(), line.c_str());
    std::fflush(stdout);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const char* what = argc > 1 ? argv[1] : "all";
  const bool all = !std::strcmp(what, "all");
  if (!all && std::strcmp(what, "seeds") && std::strcmp(what, "sensitivity")) {
    std::fprintf(stderr, "usage: %s [seeds|sensitivity|all]\n", argv[0]);
    return 2;
  }
  try {
    if (all || !std::strcmp(what, "seeds")) seedSpread();
    if (all || !std::strcmp(what, "sensitivity")) brightnessSensitivity();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", argv[0], e.what());
    return 1;
  }
  return 0;
}
