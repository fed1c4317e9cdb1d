// Hydra XML loader: every library and robustness to valid variations (id order, gaps, CRLF,
// comments, <root> wrapper, exponents). The error cases are test_loader_errors.cpp, the .vsgf
// reader test_vsgf.cpp.
#include <gtest/gtest.h>

#include <tuple>

#include <cstring>
#include <fstream>

#include "scene_io/hydra/hydra_loader.h"
#include "scene_io/hydra/vsgf.h"
#include "loader_test_scene.h"
#include "test_loader_util.h"

namespace hf {
namespace {

HF_REGISTER_MATERIAL(LoaderTestMaterial, "loader_test_mat", "test-only material of test_loader.cpp");


// ---------------------------------------------------------------------------------------------
// Valid files

TEST_F(LoaderTest, MinimalSceneEverything) {
  SceneText t;
  t.render = R"(<render_lib><render_settings id="0"><width>64</width><height>32</height><trace_depth>0</trace_depth>
      <maxRaysPerPixel>4</maxRaysPerPixel><qmc_variant>7</qmc_variant>
      <integrator type="fourier"><num_coeffs val="8"/><method>mese</method></integrator></render_settings></render_lib>)";
  std::string xml = t.str();
  auto s = vfs.load(xml);
  EXPECT_EQ(s->meshes.size(), 1u);
  EXPECT_EQ(s->instances.size(), 1u);
  EXPECT_EQ(s->triangleCount(), 2u);
  EXPECT_EQ(s->materials.size(), 1u);
  EXPECT_EQ(s->lights.size(), 1u);
  EXPECT_EQ(s->spectra.size(), 1u);
  EXPECT_EQ(s->lights[0]->typeName(), "point");
  EXPECT_EQ(s->camera.fovY, 40.0f);
  EXPECT_EQ(s->camera.position.z, 5.0f);
  EXPECT_EQ(s->settings.width, 64);
  EXPECT_EQ(s->settings.height, 32);
  EXPECT_EQ(s->settings.traceDepth, 6);  // 0 means 6
  EXPECT_EQ(s->settings.spp, 4);
  EXPECT_EQ(s->integrator.type, "fourier");
  EXPECT_EQ(s->integrator.params.getInt("num_coeffs", 0), 8);
  EXPECT_EQ(s->integrator.params.getString("method", ""), "mese");
  EXPECT_EQ(s->integrator.params.where("num_coeffs").line, lineOf(xml, "<num_coeffs"));
  EXPECT_EQ(s->integrator.params.where("num_coeffs").file, "vfs/scene.xml");
  EXPECT_EQ(s->resolveMaterial(s->instances[0], 0), 0);
  // Point light: weight = multiplier / d^2 at distance 3.
  LightSample ls;
  ASSERT_TRUE(s->lights[0]->sample({0, 0, 0}, {0.5f, 0.5f}, ls));
  EXPECT_NEAR(ls.weight, 2.0f / 9.0f, 1e-6f);
  EXPECT_TRUE(ls.delta);
  EXPECT_NEAR(ls.wi.y, 1.0f, 1e-6f);
}

TEST_F(LoaderTest, InlineSpectrumValues) {
  SceneText t;
  t.spectra = R"(<spectra_lib><spectrum id="0" name="ramp" value="400 0.1 500 0.3   600 5e-1 700 7.0E-01"/></spectra_lib>)";
  t.materials = R"(<materials_lib><material id="0" name="m0" type="loader_test_mat">
      <reflectance val="1"><spectrum id="0" type="ref"/></reflectance></material></materials_lib>)";
  auto s = vfs.load(t.str());
  ASSERT_EQ(s->spectra.size(), 1u);
  EXPECT_EQ(s->spectra[0]->lambdas(), (std::vector<float>{400, 500, 600, 700}));
  EXPECT_NEAR(s->spectra[0]->eval(550), 0.4f, 1e-6f);
  EXPECT_EQ(s->spectra[0]->name, "ramp");
  auto* m = dynamic_cast<const LoaderTestMaterial*>(s->materials[0].get());
  ASSERT_TRUE(m);
  EXPECT_EQ(m->refl.kind(), SpectralParam::Kind::Spectrum);
  EXPECT_EQ(m->refl.tabulated(), s->spectra[0].get());
  EXPECT_EQ(m->refl.scale(), 1.0f);
}

TEST_F(LoaderTest, SpdFileThroughVfsAndDisk) {
  vfs.files["vfs/spd/a.spd"] = "# comment\n400 0.25\r\n700 0.75 # trailing\n";
  SceneText t;
  t.spectra = R"(<spectra_lib><spectrum id="0" name="a" loc="spd/a.spd"/>
      <spectrum id="1" name="d50" loc=")" + std::string(HF_SOURCE_DIR) +
              R"(/scenes/hydracore3/data/spd/cie.stdillum.D5000.spd"/></spectra_lib>)";
  auto s = vfs.load(t.str());
  ASSERT_EQ(s->spectra.size(), 2u);
  EXPECT_NEAR(s->spectra[0]->eval(550), 0.5f, 1e-6f);
  EXPECT_GT(s->spectra[1]->maxValue(), 90.0f);  // D50 used as given (peaks near 100)
  // A CSV column on disk: "file.csv:column".
  std::string csv = ::testing::TempDir() + "/hf_loader_spec.csv";
  {
    std::ofstream f(csv);
    f << "lambda,a,b\n400,0.1,0.2\n700,0.3,0.4\n";
  }
  SceneText c;
  c.spectra = "<spectra_lib><spectrum id=\"0\" name=\"b\" loc=\"" + csv + ":b\"/></spectra_lib>";
  auto s2 = vfs.load(c.str());
  EXPECT_NEAR(s2->spectra[0]->eval(400), 0.2f, 1e-6f);
}

TEST_F(LoaderTest, IdsOutOfOrderWithGapsAndRemap) {
  vfs.files["vfs/quad.vsgf"] = writeVsgf(test::quadMesh(7, 3));
  SceneText t;
  t.materials = R"(<materials_lib>
      <material id="7" name="seven" type="loader_test_mat"><alpha val="0.7"/></material>
      <material id="3" name="three" type="loader_test_mat"><alpha val="0.3"/><ref id="7"/></material>
      <material id="12" name="twelve" type="loader_test_mat"><alpha val="1.2e0"/></material>
    </materials_lib>)";
  t.geometry = R"(<geometry_lib><mesh id="40" name="q40" type="vsgf" loc="quad.vsgf"/>
      <mesh id="5" name="q5" type="vsgf" loc="./quad.vsgf"/></geometry_lib>)";
  t.lights = R"(<lights_lib><light id="9" name="l9" type="point" distribution="omni"><intensity><color val="1"/>
      <multiplier>3</multiplier></intensity></light></lights_lib>)";
  t.scenes = R"(<scenes><scene id="0"><remap_lists><remap_list id="4" size="2" val="3 12"/></remap_lists>
      <instance_light id="2" light_id="9" matrix="1 0 0 0 0 1 0 3 0 0 1 0 0 0 0 1"/>
      <instance id="8" mesh_id="40" rmap_id="4" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"/>
      <instance id="1" mesh_id="5" rmap_id="-1" matrix="1 0 0 0 0 1 0 1 0 0 1 0 0 0 0 1"/></scene></scenes>)";
  auto s = vfs.load(t.str());
  ASSERT_EQ(s->materials.size(), 3u);
  ASSERT_EQ(s->instances.size(), 2u);
  EXPECT_EQ(s->meshes[s->instances[0].mesh].name, "q40");
  EXPECT_EQ(s->meshes[s->instances[1].mesh].name, "q5");
  EXPECT_EQ(s->instances[1].matrix.m[7], 1.0f);
  auto alphaOf = [&](const Instance& in, uint32_t id) {
    int k = s->resolveMaterial(in, id);
    EXPECT_GE(k, 0);
    return dynamic_cast<const LoaderTestMaterial*>(s->materials[k].get())->alpha;
  };
  EXPECT_FLOAT_EQ(alphaOf(s->instances[0], 7), 0.7f);
  EXPECT_FLOAT_EQ(alphaOf(s->instances[0], 3), 1.2f);  // remapped 3 -> 12
  EXPECT_FLOAT_EQ(alphaOf(s->instances[1], 3), 0.3f);
  // Material reference by id.
  auto* three = dynamic_cast<const LoaderTestMaterial*>(s->materials[s->materialIndexById.at(3)].get());
  EXPECT_EQ(three->other, s->materials[s->materialIndexById.at(7)].get());
  // Multiplier given as node text.
  LightSample ls;
  ASSERT_TRUE(s->lights[0]->sample({0, 0, 0}, {0, 0}, ls));
  EXPECT_NEAR(ls.weight, 3.0f / 9.0f, 1e-6f);
  EXPECT_EQ(s->triangleCount(), 4u);
}

TEST_F(LoaderTest, CrlfCommentsRootWrapperExponents) {
  SceneText t;
  t.camera = R"(<cam_lib><!-- a comment --><camera id="0" type="uvn"><fov>4.5e1</fov><position>0 1.0E+00 5</position>
      <look_at>0 0 1e-40</look_at><up>0 1 0</up><exposure_mult>2.5</exposure_mult>
      <enable_dof>1</enable_dof><dof_lens_radius>0.05</dof_lens_radius></camera></cam_lib>)";
  std::string xml = "<?xml version=\"1.0\"?>\n<!-- header comment -->\n<root>\n" + t.str().substr(22) + "</root>\n";
  std::string crlf;
  for (char c : xml) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  for (const std::string& text : {xml, crlf}) {
    auto s = vfs.load(text);
    EXPECT_EQ(s->camera.fovY, 45.0f);
    EXPECT_EQ(s->camera.position.y, 1.0f);
    EXPECT_EQ(s->camera.exposure, 2.5f);
    EXPECT_EQ(s->camera.lensRadius, 0.05f);
    EXPECT_NEAR(s->camera.focalDistance, std::sqrt(26.0f), 1e-5f);
    EXPECT_EQ(s->materials.size(), 1u);
  }
  // Line numbers survive CRLF: an error on a known line.
  std::string bad = crlf;
  bad.replace(bad.find("<fov>4.5e1</fov>"), 16, "<fov>4.5x1</fov>");
  try {
    vfs.load(bad);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("vfs/scene.xml:" + std::to_string(lineOf(bad, "<fov>"))), std::string::npos)
        << e.what();
  }
}

TEST_F(LoaderTest, BuildMaterialsOff) {
  SceneText t;
  t.materials = R"(<materials_lib><material id="0" name="x" type="not_registered_anywhere"/></materials_lib>)";
  auto s = vfs.load(t.str(), false);
  EXPECT_EQ(s->materials.size(), 0u);
  EXPECT_EQ(s->materialNames, (std::vector<std::string>{"x"}));
  EXPECT_EQ(s->materialIndexById.at(0), 0);
}

TEST_F(LoaderTest, TexturesImage4ubAndTexref) {
  // 2x1 RGBA8: texel 0 = (255, 0, 0, 255), texel 1 = (0, 255, 0, 128); header w, h.
  std::string img(8 + 8, '\0');
  int32_t wh[2] = {2, 1};
  std::memcpy(&img[0], wh, 8);
  const unsigned char px[8] = {255, 0, 0, 255, 0, 255, 0, 128};
  std::memcpy(&img[8], px, 8);
  vfs.files["vfs/tex/t.image4ub"] = img;
  SceneText t;
  t.textures = R"(<textures_lib><texture id="3" name="t" loc="tex/t.image4ub" offset="8" width="2" height="1"/></textures_lib>)";
  t.materials = R"(<materials_lib><material id="0" name="m0" type="loader_test_mat"><reflectance val="0.5 0.5 0.5">
      <texture id="3" type="texref" matrix="2 0 0 0.25 0 1 0 0 0 0 1 0 0 0 0 1" addressing_mode_u="clamp"
      addressing_mode_v="mirror" input_gamma="1.0" input_alpha="alpha"/></reflectance></material></materials_lib>)";
  auto s = vfs.load(t.str());
  auto* m = dynamic_cast<const LoaderTestMaterial*>(s->materials[0].get());
  ASSERT_TRUE(m && m->refl.hasTexture());
  const TextureRef& r = m->refl.texture();
  EXPECT_EQ(r.modeU, AddressMode::Clamp);
  EXPECT_EQ(r.modeV, AddressMode::Mirror);
  EXPECT_EQ(r.inputGamma, 1.0f);
  EXPECT_EQ(r.matrix[0], 2.0f);
  EXPECT_EQ(r.matrix[2], 0.25f);
  ASSERT_TRUE(r.texture);
  EXPECT_EQ(r.texture->width(), 2);
  EXPECT_NEAR(r.texture->texel(0, 0).x, 1.0f, 1e-6f);
  EXPECT_NEAR(r.texture->texel(1, 0).y, 1.0f, 1e-6f);
  EXPECT_NEAR(r.texture->texel(1, 0).w, 128 / 255.0f, 1e-6f);
  // Loaded once, at the gamma of its only reference.
  EXPECT_EQ(s->textures.size(), 1u);
}

TEST_F(LoaderTest, VisibleLightMeshTiedToLight) {
  SceneText t;
  t.materials = R"(<materials_lib><material id="0" name="m0" type="loader_test_mat"/>
      <material id="1" name="lightmat" type="loader_test_mat" light_id="0" visible="1"/></materials_lib>)";
  vfs.files["vfs/light.vsgf"] = writeVsgf(test::quadMesh(1, 1));
  t.geometry = R"(<geometry_lib><mesh id="0" name="quad" type="vsgf" loc="quad.vsgf"/>
      <mesh id="1" name="lightmesh" type="vsgf" loc="light.vsgf" light_id="0"/></geometry_lib>)";
  t.lights = R"(<lights_lib><light id="0" name="area" type="area" shape="rect" distribution="diffuse" visible="1"
      mat_id="1" mesh_id="1"><size half_length="1" half_width="1"/><intensity><color val="1 1 1"/>
      <multiplier val="5"/></intensity></light></lights_lib>)";
  t.scenes = R"(<scenes><scene id="0"><instance id="0" mesh_id="0" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"/>
      <instance_light id="0" light_id="0" matrix="1 0 0 0 0 1 0 2 0 0 1 0 0 0 0 1"/>
      <instance id="1" mesh_id="1" matrix="0.5 0 0 0 0 0.5 0 2 0 0 0.5 0 0 0 0 1" light_id="0" linst_id="0"/></scene></scenes>)";
  auto s = vfs.load(t.str());
  ASSERT_EQ(s->lights.size(), 1u);
  EXPECT_EQ(s->instances[0].light, -1);
  EXPECT_EQ(s->instances[1].light, 0);
  EXPECT_TRUE(s->lights[0]->visible());
  // The light uses the visible mesh's triangles (scaled by 0.5: area 1), not its own 2x2 rect.
  ASSERT_TRUE(s->lights[0]->triangles());
  float area = 0;
  for (const auto& tr : *s->lights[0]->triangles()) area += 0.5f * length(cross(tr.p1 - tr.p0, tr.p2 - tr.p0));
  EXPECT_NEAR(area, 1.0f, 1e-5f);
  EXPECT_NEAR((*s->lights[0]->triangles())[0].p0.y, 2.0f, 1e-6f);
  EXPECT_NEAR(s->lights[0]->power(), 5.0f * s->lights[0]->emission().average() * kPi, 1e-3f);
}

// ---------------------------------------------------------------------------------------------
// Errors: "file:line: what is wrong"

TEST(LoaderDisk, RelativePathsAgainstFileFolderOrSceneDir) {
  // Real files: test_spectral needs -scn_dir; with it the scene loads, without it the meshes are missing.
  std::string root = std::string(HF_SOURCE_DIR) + "/scenes/hydracore3";
  LoadOptions opt;
  opt.buildMaterials = false;
  try {
    loadHydraScene(root + "/test_spectral/spectral_cornell_conductor.xml", opt);
    FAIL() << "expected a missing file";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not found"), std::string::npos) << e.what();
  }
  opt.sceneDir = root;
  auto s = loadHydraScene(root + "/test_spectral/spectral_cornell_conductor.xml", opt);
  EXPECT_EQ(s->meshes.size(), 3u);
  EXPECT_EQ(s->dir, root);
}

// A misspelt texref attribute is an error naming the attributes a texref reads (it was silently
// ignored: addressing_mod_u="clamp" left the default wrap); so is an unknown input_alpha.
TEST(TextureFilter, PointFilterReadsTheNearestTexel) {
  Texture t(2, 1, {Vec4(0, 0, 0, 1), Vec4(1, 1, 1, 1)}, "two");
  TextureRef r;
  r.texture = std::make_shared<Texture>(t);
  EXPECT_NEAR(r.sample(Vec2(0.45f, 0.5f)).x, 0.4f, 1e-5f);  // bilinear between the texel centres ¼ and ¾
  r.nearest = true;
  EXPECT_EQ(r.sample(Vec2(0.45f, 0.5f)).x, 0.0f);
  EXPECT_EQ(r.sample(Vec2(0.55f, 0.5f)).x, 1.0f);
  EXPECT_EQ(r.sample(Vec2(1.05f, 0.5f)).x, 0.0f);  // wrap
  r.modeU = AddressMode::Clamp;
  EXPECT_EQ(r.sample(Vec2(1.05f, 0.5f)).x, 1.0f);
}

// The scene lists each spectral texture it uses once (what the memory check counts), its
// linear-sRGB image among the RGB textures.
TEST(LoaderDisk, SpectralTexturesAreListedOnce) {
  auto s = loadHydraScene(std::string(HF_SOURCE_DIR) + "/scenes/textures/spectral_chart.xml");
  ASSERT_EQ(s->spectralTextures.size(), 1u);
  ASSERT_NE(s->spectralTextures[0], nullptr);
  EXPECT_GT(s->spectralTextures[0]->memoryBytes(), 0u);
  bool rgb = false;
  for (const auto& t : s->textures) rgb = rgb || t == s->spectralTextures[0]->rgbImage();
  EXPECT_TRUE(rgb);
}

}  // namespace
}  // namespace hf
