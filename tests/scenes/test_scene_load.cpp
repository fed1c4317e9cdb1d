// Every scene in scenes/ loads, with the expected counts. HydraCore3's three real scenes have
// hand-checked counts; every other scene is checked against counts read independently from its
// XML (meshes, instances, materials, instance_lights, triNum attributes). Scenes whose material
// types are not registered in this binary are skipped with a message (materials land separately).
#include <gtest/gtest.h>

#include <filesystem>
#include <pugixml.hpp>

#include "scene_io/hydra/hydra_loader.h"

namespace hf {
namespace {

namespace fs = std::filesystem;
const std::string kScenes = std::string(HF_SOURCE_DIR) + "/scenes";

// HydraCore3's test_spectral scenes resolve loc against scenes/hydracore3 (its -scn_dir).
std::string sceneDirFor(const std::string& path) {
  if (path.find("/hydracore3/test_spectral/") != std::string::npos) return kScenes + "/hydracore3";
  return "";
}

// Skips when a material type of the file is not registered.
bool skipIfMaterialsMissing(const std::string& path, std::string* why) {
  pugi::xml_document doc;
  doc.load_file(path.c_str(), pugi::parse_default | pugi::parse_fragment);
  std::set<std::string> missing;
  for (auto n : doc.select_nodes("//materials_lib/material")) {
    std::string t = n.node().attribute("type").value();
    if (!MaterialRegistry::instance().has(t)) missing.insert(t);
  }
  if (missing.empty()) return false;
  *why = "material types not registered in this binary yet: " + joinNames(missing);
  return true;
}

struct Expected {
  // materials and textures: those the scene uses (unused library entries are skipped)
  size_t meshes, instances, triangles, materials, lights, spectra, textures;
};

void checkScene(const std::string& rel, const Expected& e, const std::vector<std::string>& lightTypes) {
  std::string path = kScenes + "/" + rel;
  std::string why;
  if (skipIfMaterialsMissing(path, &why)) GTEST_SKIP() << rel << ": " << why;
  LoadOptions opt;
  opt.sceneDir = sceneDirFor(path);
  std::unique_ptr<Scene> s;
  ASSERT_NO_THROW(s = loadHydraScene(path, opt)) << rel;
  try {
    s = loadHydraScene(path, opt);
  } catch (const Error& err) {
    FAIL() << err.what();
  }
  EXPECT_EQ(s->meshes.size(), e.meshes);
  EXPECT_EQ(s->instances.size(), e.instances);
  EXPECT_EQ(s->triangleCount(), e.triangles);
  EXPECT_EQ(s->materials.size(), e.materials);
  EXPECT_EQ(s->lights.size(), e.lights);
  EXPECT_EQ(s->spectra.size(), e.spectra);
  EXPECT_EQ(s->textures.size(), e.textures);
  for (size_t i = 0; i < lightTypes.size() && i < s->lights.size(); ++i) EXPECT_EQ(s->lights[i]->typeName(), lightTypes[i]);
  for (const auto& l : s->lights) {
    EXPECT_GT(l->power(), -1e-6f);
    EXPECT_TRUE(std::isfinite(l->power()));
  }
  // Every triangle of every instance resolves to a material.
  for (const Instance& in : s->instances)
    for (uint32_t id : s->meshes[in.mesh].materialIds) ASSERT_GE(s->resolveMaterial(in, id), 0);
}

TEST(HydraCore3Scenes, SpectralCornellConductor) {  // needs diffuse, rough_conductor, hydra_material
  checkScene("hydracore3/test_spectral/spectral_cornell_conductor.xml", {3, 3, 10 + 16384 + 2, 5, 1, 7, 0}, {"area"});
}

TEST(HydraCore3Scenes, SpectralCornellLightTiedToMesh) {
  LoadOptions opt;
  opt.sceneDir = kScenes + "/hydracore3";
  opt.buildMaterials = false;
  auto s = loadHydraScene(kScenes + "/hydracore3/test_spectral/spectral_cornell_conductor.xml", opt);
  ASSERT_EQ(s->lights.size(), 1u);
  EXPECT_EQ(s->instances[2].light, 0);
  EXPECT_EQ(s->instances[0].light, -1);
  // The sphere's material 0 is remapped to the conductor (id 4).
  EXPECT_EQ(s->resolveMaterial(s->instances[1], 0), s->materialIndexById.at(4));
  // D50 spectrum as given: its emission peaks near 100.
  ASSERT_EQ(s->lights[0]->emission().kind(), SpectralParam::Kind::Spectrum);
  EXPECT_GT(s->lights[0]->emission().tabulated()->maxValue(), 90.0f);
  // The visible mesh (area_light.vsgf scaled 0.5: 1 x 1 at y = 3.85) is the emitter.
  const auto* tris = s->lights[0]->triangles();
  ASSERT_TRUE(tris);
  ASSERT_EQ(tris->size(), 2u);
  for (const auto& t : *tris) EXPECT_NEAR(t.p0.y, 3.85f, 1e-5f);
  LightSample ls;
  ASSERT_TRUE(s->lights[0]->sample({0, 0, 0}, {0.5f, 0.5f}, ls));
  EXPECT_GT(ls.wi.y, 0.9f);
  EXPECT_EQ(s->camera.position.z, 14.0f);
  EXPECT_EQ(s->settings.width, 1024);
  EXPECT_EQ(s->settings.spp, 8192);
}

TEST(HydraCore3Scenes, Test035Textured) {  // needs hydra_material
  checkScene("hydracore3/test_035/statex_00001.xml", {3, 3, 12 + 10 + 2, 5, 2, 0, 1}, {"sky", "area"});
}

TEST(HydraCore3Scenes, Test035Motion) {
  checkScene("hydracore3/test_035/motion_test.xml", {3, 3, 12 + 10 + 2, 5, 1, 0, 1}, {"area"});
}

TEST(HydraCore3Scenes, Test228Ies) {  // needs hydra_material
  checkScene("hydracore3/test_228/statex_00001.xml", {3, 3, 10 + 4096 + 4096, 1, 1, 0, 0}, {"point"});
  LoadOptions opt;
  opt.buildMaterials = false;
  auto s = loadHydraScene(kScenes + "/hydracore3/test_228/statex_00001.xml", opt);
  const Light& L = *s->lights[0];
  EXPECT_TRUE(L.isDelta());
  // Straight below the light (0, 8.95, -5): IES value at 0° = 8379/8564 of the peak.
  LightSample ls;
  ASSERT_TRUE(L.sample({0, 0.95f, -5}, {0, 0}, ls));
  EXPECT_NEAR(ls.weight, 31.4159279f * (8379.0f / 8564.0f) / 64.0f, 1e-4f);
  EXPECT_EQ(s->settings.diffTraceDepth, 4);
}

// Every other scene under scenes/: counts from the XML itself.
TEST(AllScenes, LoadWithCountsFromTheirXml) {
  int n = 0;
  std::vector<std::string> skipped;
  for (const auto& entry : fs::recursive_directory_iterator(kScenes)) {
    if (entry.path().extension() != ".xml") continue;
    std::string path = entry.path().string();
    SCOPED_TRACE(path);
    std::string why;
    if (skipIfMaterialsMissing(path, &why)) {
      skipped.push_back(path + " (" + why + ")");
      continue;
    }
    pugi::xml_document doc;
    ASSERT_TRUE(doc.load_file(path.c_str(), pugi::parse_default | pugi::parse_fragment));
    std::map<int, size_t> triNum;
    for (auto m : doc.select_nodes("//geometry_lib/mesh")) triNum[m.node().attribute("id").as_int()] = m.node().attribute("triNum").as_ullong();
    size_t tris = 0, inst = 0;
    for (auto i : doc.select_nodes("//scenes/scene/instance")) ++inst, tris += triNum[i.node().attribute("mesh_id").as_int()];
    LoadOptions opt;
    opt.sceneDir = sceneDirFor(path);
    std::unique_ptr<Scene> s;
    try {
      s = loadHydraScene(path, opt);
    } catch (const Error& e) {
      ADD_FAILURE() << e.what();
      continue;
    }
    ++n;
    EXPECT_EQ(s->meshes.size(), doc.select_nodes("//geometry_lib/mesh").size());
    EXPECT_EQ(s->instances.size(), inst);
    EXPECT_EQ(s->triangleCount(), tris);
    // Only the materials the instances use are built (unused ones are skipped), each a library entry.
    EXPECT_LE(s->materials.size(), doc.select_nodes("//materials_lib/material").size());
    EXPECT_GT(s->materials.size(), 0u);
    for (const auto& [id, index] : s->materialIndexById)
      EXPECT_TRUE(doc.select_node(("//materials_lib/material[@id='" + std::to_string(id) + "']").c_str())) << id;
    EXPECT_EQ(s->lights.size(), doc.select_nodes("//scenes/scene/instance_light").size());
    EXPECT_EQ(s->spectra.size(), doc.select_nodes("//spectra_lib/spectrum").size());
    EXPECT_GT(s->lights.size(), 0u);
  }
  for (const auto& sk : skipped) std::printf("[ SKIPPED  ] %s\n", sk.c_str());
  EXPECT_GT(n + int(skipped.size()), 5);
  if (n == 0) GTEST_SKIP() << "no scene could be built: material types missing";
}

}  // namespace
}  // namespace hf
