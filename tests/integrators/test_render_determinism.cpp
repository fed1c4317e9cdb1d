// Determinism of a render for a seed (docs/cli.md --seed): the image is a function of the scene
// file, the seed and the sample range alone, not of the run, the load, the thread count or what
// else the process loaded. Scenes with features that draw random numbers of their own at a hit
// (AmbOcc procedural textures inside nested hydra_blend masks: scenes/cornell/cornell_ao_blend.xml,
// the structure of the public corpus scene 328_AO_2_blends) must key them by something stable:
// keying by an object's address made every run (ASLR) and every load give another image.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cstring>
#include <optional>

#include "hydra_core/render/integrator.h"
#include "scene_io/hydra/vsgf.h"
#include "tests/core/test_loader_util.h"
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

// The automatic M of the fourier integrator looks at every distinct texel of every texture. Its
// texel lists were cached in a process-wide map keyed by the Texture's address: a scene loaded
// after another was freed could find the old scene's texels under a reused address (glibc hands
// the same block back), and its M (and image) depended on what the process had loaded before.
// Scenes alternate between a texture of two distinct texels and one of a single colour (same size,
// so the allocations are alike): the reflectance count differs by one every time.
TEST(RenderDeterminism, AutomaticCoefficientCountDoesNotRememberFreedTextures) {
  auto image4ub = [](const std::vector<unsigned char>& rgba) {
    std::string s(8, '\0');
    const int32_t wh[2] = {2, 1};
    std::memcpy(&s[0], wh, 8);
    s.append(reinterpret_cast<const char*>(rgba.data()), rgba.size());
    return s;
  };
  const std::string xml = R"(<textures_lib><texture id="0" name="t" loc="t.image4ub"/></textures_lib>
<materials_lib><material id="0" name="m" type="hydra_material"><diffuse brdf_type="lambert">
  <color val="1 1 1"><texture id="0" type="texref"/></color></diffuse></material></materials_lib>
<geometry_lib><mesh id="0" name="quad" type="vsgf" loc="quad.vsgf"/></geometry_lib>
<lights_lib><light id="0" name="sky" type="sky" shape="point" distribution="uniform">
  <intensity><color val="1 1 1"/><multiplier val="1"/></intensity></light></lights_lib>
<scenes><scene id="0"><instance id="0" mesh_id="0" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"/>
  <instance_light id="0" light_id="0" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"/></scene></scenes>
)";
  auto reflectanceCount = [&](bool twoColours) -> int {
    test::Vfs vfs;
    vfs.files["vfs/quad.vsgf"] = writeVsgf(test::quadMesh(0, 0));
    vfs.files["vfs/t.image4ub"] = twoColours ? image4ub({250, 30, 20, 255, 20, 40, 230, 255})
                                             : image4ub({250, 30, 20, 255, 250, 30, 20, 255});
    auto scene = vfs.load(xml);
    auto integ = test::makeIntegrator("fourier", {});
    integ->prepare(*scene, test::renderOptions(4, 4, 1));
    for (const std::string& line : integ->summary()) {
      const size_t at = line.find(" reflectance spectra");
      if (at == std::string::npos) continue;
      const size_t from = line.rfind(' ', at - 1);
      return std::stoi(line.substr(from + 1, at - from - 1));
    }
    ADD_FAILURE() << "no auto M summary line";
    return -1;
  };
  for (int i = 0; i < 8; ++i) {
    const int two = reflectanceCount(true), one = reflectanceCount(false);
    EXPECT_EQ(two, one + 1) << "round " << i;
  }
}

// A colour with a procedural texture (here AmbOcc on the boxes' body colour), rendered by fourier
// with the automatic M: the choice counts the texture's mean colour (it has no texels; the lookup
// of its texels dereferenced a null image and crashed).
TEST(RenderDeterminism, AutomaticCoefficientCountWithAProceduralColourTexture) {
  std::string xml = test::sourceText(kAoBlendScene);
  const std::string body = R"(<color val="0.7 0.7 0.7" />)";
  ASSERT_NE(xml.find(body), std::string::npos);
  xml.replace(xml.find(body), body.size(), R"(<color val="0.7 0.7 0.7"><texture id="1" type="texref_proc">
    <arg id="0" name="colorHit" type="float3" size="1" val="0 0 0" /><arg id="2" name="colorMiss" type="float3" size="1" val="1 1 1" />
    <ao length="0.8" local="false" hemisphere="up" /></texture></color>)");
  const std::string path = ::testing::TempDir() + "/cornell_ao_body_colour.xml";
  {
    std::ofstream(path) << xml;
  }
  LoadOptions lo;
  lo.sceneDir = test::scenePath("scenes/cornell");
  auto scene = loadHydraScene(path, lo);
  auto integ = test::makeIntegrator("fourier", {});
  const RenderOptions opt = test::renderOptions(8, 8, 1);
  integ->prepare(*scene, opt);
  integ->render(*scene, opt);
  EXPECT_TRUE(test::allFinite(integ->film().image()));
  bool named = false;
  for (const std::string& line : integ->summary()) named |= line.find("auto M") != std::string::npos;
  EXPECT_TRUE(named);
}
