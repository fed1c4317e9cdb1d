// Determinism of a render for a seed (docs/CLI.md --seed): the image is a function of the scene
// file, the seed and the sample range alone, not of the run, the load, the thread count or what
// else the process loaded. Scenes with features that draw random numbers of their own at a hit
// (AmbOcc procedural textures inside nested hydra_blend masks: scenes/cornell/cornell_ao_blend.xml,
// the structure of the public corpus scene 328_AO_2_blends) must key them by something stable:
// keying by an object's address made every run (ASLR) and every load give another image.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <optional>

#include "hydra_core/integrator.h"
#include "tests/integrators/render_util.h"

using namespace hf;

namespace {

const char* const kAoBlendScene = "scenes/cornell/cornell_ao_blend.xml";

Image renderWithThreads(const Scene& scene, const std::string& integrator,
                        const std::map<std::string, std::string>& params, int threads) {
  std::optional<tbb::global_control> limit;
  limit.emplace(tbb::global_control::max_allowed_parallelism, size_t(threads));
  return test::renderLoaded(scene, integrator, params, 24, 24, 3, /*seed=*/7).image;
}

size_t differingValues(const Image& a, const Image& b) {
  if (a.data.size() != b.data.size()) return std::max(a.data.size(), b.data.size());
  size_t n = 0;
  for (size_t i = 0; i < a.data.size(); ++i) n += a.data[i] != b.data[i];
  return n;
}

}  // namespace

// Two loads of the same file alive at once (their textures at different addresses), 1 and 2
// threads: every image is the same bit for bit, in a wavelength and in the coefficient integrator.
TEST(RenderDeterminism, AmbientOcclusionBlendsDoNotDependOnTheLoadOrTheThreads) {
  auto first = test::loadScene(kAoBlendScene);
  auto second = test::loadScene(kAoBlendScene);
  ASSERT_TRUE(first->warnings.empty());
  for (const auto& [integ, params] : std::vector<std::pair<std::string, std::map<std::string, std::string>>>{
           {"spectral", {}}, {"fourier", {{"coefficients", "8"}}}}) {
    const Image ref = renderWithThreads(*first, integ, params, 1);
    ASSERT_TRUE(test::allFinite(ref)) << integ;
    EXPECT_EQ(differingValues(ref, renderWithThreads(*first, integ, params, 2)), 0u) << integ << ": 1 vs 2 threads";
    EXPECT_EQ(differingValues(ref, renderWithThreads(*second, integ, params, 1)), 0u) << integ << ": another load";
    EXPECT_EQ(differingValues(ref, renderWithThreads(*second, integ, params, 2)), 0u)
        << integ << ": another load, 2 threads";
  }
}

// The AO masks matter in this scene (the test above is not vacuous): without them (masks 1, the
// boxes plain "body") the image differs, and another seed gives another image.
TEST(RenderDeterminism, TheAmbientOcclusionSceneDependsOnItsMasksAndTheSeed) {
  auto scene = test::loadScene(kAoBlendScene);
  std::string xml = test::sourceText(kAoBlendScene);
  const std::string ao = "<ao length=\"0.5\"";
  ASSERT_NE(xml.find(ao), std::string::npos);
  xml.replace(xml.find(ao), ao.size(), "<ao length=\"0\"");  // length 0: unoccluded, mask = colorMiss = 1
  const std::string path = ::testing::TempDir() + "/cornell_ao_blend_no_edges.xml";
  {
    std::ofstream(path) << xml;
  }
  LoadOptions lo;
  lo.sceneDir = test::scenePath("scenes/cornell");
  auto plain = loadHydraScene(path, lo);
  const Image a = renderWithThreads(*scene, "spectral", {}, 2);
  EXPECT_GT(differingValues(a, renderWithThreads(*plain, "spectral", {}, 2)), 50u);
  EXPECT_GT(differingValues(a, test::renderLoaded(*scene, "spectral", {}, 24, 24, 3, /*seed=*/8).image), 50u);
}
