// The HydraCore3 scenes' materials, built through the real XML loader (MaterialInput).
#include <gtest/gtest.h>

#include <tuple>

#include "scene_io/hydra/hydra_loader.h"

namespace hf {
namespace {

// test_spectral resolves loc paths against -scn_dir = HydraCore3's scenes/ folder; the legacy
// statex scenes against their own folder.
std::unique_ptr<Scene> load(const std::string& rel, bool scnDir = false) {
  LoadOptions opt;
  std::string root = std::string(HF_SOURCE_DIR) + "/scenes/hydracore3";
  if (scnDir) opt.sceneDir = root;
  return loadHydraScene(root + "/" + rel, opt);
}

TEST(SceneMaterials, SpectralCornellConductor) {
  auto scene = load("test_spectral/spectral_cornell_conductor.xml", true);
  // Material 0 (mysimplemat) is in materials_lib but no triangle uses it: skipped.
  ASSERT_EQ(scene->materials.size(), 5u);
  EXPECT_EQ(scene->materialIndexById.count(0), 0u);
  const char* types[] = {"hydra_material", "diffuse", "diffuse", "diffuse", "rough_conductor", "hydra_material"};
  for (int id = 1; id < 6; ++id) {
    const Material& m = *scene->materials[scene->materialIndexById.at(id)];
    EXPECT_EQ(m.typeName(), types[id]) << id;
  }
  EXPECT_NE(scene->materials[scene->materialIndexById.at(5)]->emission(), nullptr);
  EXPECT_EQ(scene->materials[scene->materialIndexById.at(1)]->emission(), nullptr);
}

TEST(SceneMaterials, LegacyHydraMaterials) {
  // test_228's emissive material belongs to its point light (no mesh uses it: skipped).
  for (auto [f, used, emissiveUsed] : {std::tuple{"test_035/statex_00001.xml", 5u, 1}, std::tuple{"test_228/statex_00001.xml", 1u, 0}}) {
    auto scene = load(f);
    EXPECT_EQ(scene->materials.size(), used) << f;
    int emissive = 0;
    for (const auto& m : scene->materials) {
      EXPECT_EQ(m->typeName(), "hydra_material") << f;
      if (m->emission()) ++emissive;
    }
    EXPECT_EQ(emissive, emissiveUsed) << f;
  }
}

}  // namespace
}  // namespace hf
