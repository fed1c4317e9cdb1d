// Progressive rendering (Integrator::startFilm/addSamples, Film::finish): for every integrator and
// framebuffer, the image of samples 0..N-1 is the same bit for bit whatever passes they are
// rendered in and whatever the thread count, equals render(), and the films of sample ranges
// rendered separately (as on several machines) add up exactly to the film of the whole range.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <optional>

#include "hydra_core/film/film.h"
#include "scene_io/hydra/hydra_loader.h"
#include "hydra_core/render/integrator.h"
#include "tests/integrators/render_util.h"

using namespace hf;

namespace {

struct Config {
  const char* name;
  const char* integrator;
  std::map<std::string, std::string> params;
};

const std::vector<Config> kConfigs = {
    {"rgb", "rgb", {}},
    {"spectral", "spectral", {}},
    {"spec32", "spec32", {}},
    {"fourier_coefficients", "fourier", {{"coefficients", "12"}, {"color", "series"}}},
    {"fourier_rgb", "fourier", {{"coefficients", "12"}, {"framebuffer", "rgb"}}},
};

std::unique_ptr<Integrator> make(const Config& c) { return test::makeIntegrator(c.integrator, c.params); }

// Renders samples [0, N) in the given passes (sizes) with `threads` threads.
Image renderPasses(const Scene& scene, const Config& c, const std::vector<uint32_t>& passes, int threads,
                   RenderOptions opt) {
  std::optional<tbb::global_control> limit;
  limit.emplace(tbb::global_control::max_allowed_parallelism, size_t(threads));
  auto integ = make(c);
  integ->prepare(scene, opt);
  EXPECT_TRUE(integ->progressive()) << c.name;
  integ->startFilm(opt);
  uint32_t s = 0;
  for (uint32_t n : passes) {
    integ->addSamples(scene, opt, s, s + n);
    s += n;
    if (s == 3) {  // a checkpoint in between must not change anything
      integ->film().finish();
      (void)integ->film().image();
    }
  }
  integ->film().finish();
  return integ->film().image();
}

}  // namespace

TEST(Progressive, ImageDoesNotDependOnPassesOrThreads) {
  auto scene = test::loadScene("scenes/fourier/scene1_lamps.xml");
  const RenderOptions opt = test::renderOptions(20, 14, 16, 9);
  for (const Config& c : kConfigs) {
    const Image ref = renderPasses(*scene, c, {16}, 2, opt);
    double energy = 0;
    for (float v : ref.data) energy += std::abs(v);
    EXPECT_GT(energy, 0.0) << c.name;
    for (const auto& passes : std::vector<std::vector<uint32_t>>{{1, 2, 4, 9}, std::vector<uint32_t>(16, 1), {7, 9}})
      for (int threads : {1, 2}) {
        const Image img = renderPasses(*scene, c, passes, threads, opt);
        EXPECT_TRUE(img.data == ref.data) << c.name << ": " << passes.size() << " passes, " << threads << " threads";
      }
    // The one-call render() is the same image.
    auto integ = make(c);
    integ->prepare(*scene, opt);
    integ->render(*scene, opt);
    EXPECT_TRUE(integ->film().image().data == ref.data) << c.name << ": render()";
  }
}

TEST(Progressive, RangesRenderedSeparatelyAddUpToTheWholeFilm) {
  auto scene = test::loadScene("scenes/fourier/scene2_peaks.xml");
  const RenderOptions opt = test::renderOptions(12, 10, 12, 4);
  for (const Config& c : kConfigs) {
    if (std::string(c.name) == "fourier_coefficients") continue;  // its film is checked through the coefficient EXR
    auto whole = make(c);
    whole->prepare(*scene, opt);
    whole->startFilm(opt);
    whole->addSamples(*scene, opt, 0, 12);
    ASSERT_NE(whole->film().samples(), nullptr) << c.name;
    SampleFilm merged;
    for (auto [a, b] : std::vector<std::pair<uint32_t, uint32_t>>{{0, 5}, {5, 6}, {6, 12}}) {
      auto part = make(c);
      part->prepare(*scene, opt);
      part->startFilm(opt);
      part->addSamples(*scene, opt, a, b);
      if (merged.pixelCount() == 0) merged = *part->film().samples();
      else ASSERT_TRUE(merged.merge(*part->film().samples()));
    }
    const SampleFilm& w = *whole->film().samples();
    size_t differ = 0;
    for (size_t p = 0; p < w.pixelCount(); ++p) {
      differ += merged.count(p) != w.count(p);
      for (int k = 0; k < w.channels(); ++k) differ += !(merged.sums(p)[k] == w.sums(p)[k]);
    }
    EXPECT_EQ(differ, 0u) << c.name;
    EXPECT_TRUE(merged.image(whole->film().scale()).data == whole->film().image().data) << c.name;
  }
}
