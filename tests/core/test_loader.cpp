// Hydra XML loader: every library, robustness to valid variations (id order, gaps, CRLF, comments,
// <root> wrapper, exponents) and every error case with its file:line.
#include <gtest/gtest.h>

#include <tuple>

#include <cstring>
#include <fstream>

#include "scene_io/hydra/hydra_loader.h"
#include "scene_io/hydra/vsgf.h"
#include "test_loader_util.h"

namespace hf {
namespace {

// A test-only material: reads a spectral "reflectance", optional "alpha" and an optional
// <ref id/> to another material.
class LoaderTestMaterial : public Material {
 public:
  explicit LoaderTestMaterial(MaterialInput& in) {
    refl = in.getSpectral("reflectance", SpectralParam::constant(0.5f), RGBUsage::Albedo);
    alpha = in.getFloat("alpha", 0.1f);
    if (in.has("ref")) other = in.getMaterial("ref");
    id = in.id();
  }
  std::string typeName() const override { return "loader_test_mat"; }
  uint32_t flags() const override { return kReflection | kDiffuse; }
  bool sample(const ShadingContext&, const Vec3&, float, Vec2, float, BSDFSample&) const override { return false; }
  float pdf(const ShadingContext&, const Vec3&, const Vec3&) const override { return 0; }
  void eval(const ShadingContext&, const Vec3&, const Vec3&, const BSDFSample*, const SpectralQuery& q,
            float* out) const override {
    for (int i = 0; i < q.n; ++i) out[i] = 0;
  }
  SpectralParam refl;
  float alpha = 0;
  const Material* other = nullptr;
  int id = -1;
};
HF_REGISTER_MATERIAL(LoaderTestMaterial, "loader_test_mat", "test-only material of test_loader.cpp");

// A minimal valid scene; pieces can be replaced by the tests.
struct SceneText {
  std::string spectra = R"(<spectra_lib><spectrum id="0" name="flat" value="400 0.5 700 0.5"/></spectra_lib>)";
  std::string textures = "";
  std::string materials =
      R"(<materials_lib><material id="0" name="m0" type="loader_test_mat"><reflectance val="0.5"/></material></materials_lib>)";
  std::string geometry = R"(<geometry_lib><mesh id="0" name="quad" type="vsgf" loc="quad.vsgf"/></geometry_lib>)";
  std::string lights = R"(<lights_lib><light id="0" name="l" type="point" shape="point" distribution="uniform">
      <intensity><color val="1 1 1"/><multiplier val="2"/></intensity></light></lights_lib>)";
  std::string camera = R"(<cam_lib><camera id="0" name="c" type="uvn"><fov>40</fov><nearClipPlane>0.01</nearClipPlane>
      <farClipPlane>100</farClipPlane><position>0 1 5</position><look_at>0 0 0</look_at><up>0 1 0</up></camera></cam_lib>)";
  std::string render = R"(<render_lib><render_settings type="HydraModern" id="0"><width>64</width><height>32</height>
      <trace_depth>5</trace_depth><diff_trace_depth>3</diff_trace_depth><maxRaysPerPixel>4</maxRaysPerPixel>
      <method_primary>pathtracing</method_primary></render_settings></render_lib>)";
  std::string scenes = R"(<scenes><scene id="0" name="s">
      <instance id="0" mesh_id="0" rmap_id="-1" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"/>
      <instance_light id="0" light_id="0" matrix="1 0 0 0 0 1 0 3 0 0 1 0 0 0 0 1"/></scene></scenes>)";
  std::string str() const {
    return "<?xml version=\"1.0\"?>\n" + textures + "\n" + spectra + "\n" + materials + "\n" + geometry + "\n" + lights +
           "\n" + camera + "\n" + render + "\n" + scenes + "\n";
  }
};

struct LoaderTest : ::testing::Test {
  test::Vfs vfs;
  void SetUp() override { vfs.files["vfs/quad.vsgf"] = writeVsgf(test::quadMesh()); }
};

// Line of the first occurrence of needle in text (1-based).
int lineOf(const std::string& text, const std::string& needle) {
  size_t p = text.find(needle);
  EXPECT_NE(p, std::string::npos) << needle;
  return 1 + int(std::count(text.begin(), text.begin() + p, '\n'));
}

// ---------------------------------------------------------------------------------------------
// .vsgf

// Builds .vsgf bytes by hand (independently of writeVsgf) with the given flags.
std::string handVsgf(uint32_t flags, uint64_t fileSizeField) {
  const uint32_t V = 3, I = 3;
  std::string b;
  auto put = [&](const void* p, size_t n) { b.append(static_cast<const char*>(p), n); };
  put(&fileSizeField, 8);
  put(&V, 4);
  put(&I, 4);
  uint32_t mats = 1;
  put(&mats, 4);
  put(&flags, 4);
  float P[3][4] = {{0, 0, 0, 1}, {1, 0, 0, 1}, {0, 1, 0, 1}};
  put(P, sizeof P);
  if (!(flags & 8)) {
    float N[3][4] = {{0, 0, 2, 0}, {0, 0, 2, 0}, {0, 0, 2, 0}};  // not unit: the parser normalises
    put(N, sizeof N);
  }
  if (flags & 1) {
    float T[3][4] = {{1, 0, 0, 1}, {1, 0, 0, 1}, {1, 0, 0, 1}};
    put(T, sizeof T);
  }
  float UV[3][2] = {{0, 0}, {1, 0}, {0, 1}};
  put(UV, sizeof UV);
  uint32_t idx[3] = {0, 1, 2};
  put(idx, sizeof idx);
  uint32_t mid = 7;
  put(&mid, 4);
  return b;
}

TEST(Vsgf, FlagsSelectTheArrays) {
  for (uint32_t flags : {0u, 1u, 8u, 9u}) {
    SCOPED_TRACE(flags);
    // The fileSize field is ignored (writers disagree): give a wrong one.
    Mesh m = parseVsgf(handVsgf(flags, 12345), "hand.vsgf");
    ASSERT_EQ(m.positions.size(), 3u);
    EXPECT_EQ(m.positions[1].x, 1.0f);
    EXPECT_EQ(m.positions[2].y, 1.0f);
    EXPECT_EQ(m.normals.size(), (flags & 8) ? 0u : 3u);
    if (!(flags & 8)) {
      EXPECT_NEAR(m.normals[0].z, 1.0f, 1e-6f);
    }
    EXPECT_EQ(m.tangents.size(), (flags & 1) ? 3u : 0u);
    ASSERT_EQ(m.texcoords.size(), 3u);
    EXPECT_EQ(m.texcoords[2].y, 1.0f);
    EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2}));
    EXPECT_EQ(m.materialIds, (std::vector<uint32_t>{7}));
  }
}

TEST(Vsgf, WriterRoundTrip) {
  for (bool n : {false, true})
    for (bool t : {false, true}) {
      Mesh a = test::quadMesh(3, 5, n, t);
      Mesh b = parseVsgf(writeVsgf(a), "rt.vsgf");
      EXPECT_EQ(b.positions.size(), 4u);
      EXPECT_EQ(b.normals.size(), n ? 4u : 0u);
      EXPECT_EQ(b.tangents.size(), t ? 4u : 0u);
      EXPECT_EQ(b.indices, a.indices);
      EXPECT_EQ(b.materialIds, a.materialIds);
    }
}

TEST(Vsgf, Errors) {
  std::string good = handVsgf(0, 0);
  EXPECT_THROW(parseVsgf(good.substr(0, 20), "short.vsgf"), Error);
  EXPECT_THROW(parseVsgf(good.substr(0, good.size() - 1), "cut.vsgf"), Error);
  std::string bad = good;
  uint32_t big = 9;
  std::memcpy(&bad[24 + 48 + 48 + 24 + 4], &big, 4);  // second index -> out of range
  try {
    parseVsgf(bad, "bad.vsgf", SourceLoc{"s.xml", 3});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("s.xml:3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos) << e.what();
  }
}

TEST(Vsgf, RealAreaLightFile) {
  std::ifstream f(std::string(HF_SOURCE_DIR) + "/scenes/hydracore3/data/area_light.vsgf", std::ios::binary);
  ASSERT_TRUE(f);
  std::string b((std::istreambuf_iterator<char>(f)), {});
  Mesh m = parseVsgf(b, "area_light.vsgf");
  EXPECT_EQ(m.positions.size(), 4u);
  EXPECT_EQ(m.triangleCount(), 2u);
  EXPECT_EQ(m.normals.size(), 4u);
  EXPECT_EQ(m.tangents.size(), 4u);
  for (const auto& n : m.normals) EXPECT_NEAR(n.y, -1.0f, 1e-5f);  // emits towards -Y
  for (const auto& p : m.positions) EXPECT_EQ(p.y, 0.0f);
}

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

struct ErrorCase {
  std::string what;       // expected substring
  std::string lineMark;   // text on the line the error must name ("" = no line check)
};

void expectError(test::Vfs& vfs, const std::string& xml, const ErrorCase& c) {
  std::string e = vfs.error(xml);
  ASSERT_FALSE(e.empty()) << "expected an error containing '" << c.what << "'";
  EXPECT_NE(e.find(c.what), std::string::npos) << e;
  if (!c.lineMark.empty()) {
    EXPECT_EQ(e.rfind("vfs/scene.xml:" + std::to_string(lineOf(xml, c.lineMark)) + ": ", 0), 0u) << e;
  }
}

TEST_F(LoaderTest, MalformedXmlLineNumber) {
  std::string xml = SceneText().str();
  size_t p = xml.find("<cam_lib>");
  xml.insert(p, "<broken attr=\"1\">\n</notbroken>\n");
  std::string e = vfs.error(xml);
  EXPECT_NE(e.find("malformed XML"), std::string::npos) << e;
  EXPECT_EQ(e.rfind("vfs/scene.xml:" + std::to_string(lineOf(xml, "</notbroken>")) + ":", 0), 0u) << e;
}

// One library of the minimal scene replaced by a broken one, and the error it must give.
struct BrokenLibrary {
  std::string SceneText::*library;
  std::string text;
  ErrorCase error;
};
void expectErrors(test::Vfs& vfs, const std::vector<BrokenLibrary>& cases) {
  for (const BrokenLibrary& c : cases) {
    SCOPED_TRACE(c.error.what);
    SceneText t;
    t.*c.library = c.text;
    expectError(vfs, t.str(), c.error);
  }
}
// materials_lib with the one material m0 of type loader_test_mat whose children are `body` (on
// the next line).
std::string materialM0(const std::string& body) {
  return "<materials_lib><material id=\"0\" name=\"m0\" type=\"loader_test_mat\">\n      " + body +
         "</material></materials_lib>";
}
// scenes with one scene whose children are `body` (on the next line).
std::string sceneWith(const std::string& body) { return "<scenes><scene id=\"0\">\n      " + body + "</scene></scenes>"; }

TEST_F(LoaderTest, DanglingIds) {
  expectErrors(vfs, {
      {&SceneText::scenes, sceneWith(R"(<instance id="0" mesh_id="3" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"/>)"),
       {"mesh_id 3 is not in geometry_lib", "mesh_id=\"3\""}},
      {&SceneText::scenes,
       sceneWith(R"(<instance id="0" mesh_id="0" rmap_id="2" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"/>)"),
       {"rmap_id 2 is not in remap_lists", "rmap_id=\"2\""}},
  });
  {
    vfs.files["vfs/quad.vsgf"] = writeVsgf(test::quadMesh(0, 6));
    SceneText t;
    expectError(vfs, t.str(), {"uses material id 6 which is not in materials_lib", "mesh_id=\"0\""});
    vfs.files["vfs/quad.vsgf"] = writeVsgf(test::quadMesh());
  }
  expectErrors(vfs, {
      {&SceneText::materials, materialM0(R"(<reflectance val="1"><spectrum id="9" type="ref"/></reflectance>)"),
       {"spectrum id 9 is not in spectra_lib", "<spectrum id=\"9\""}},
      {&SceneText::materials, materialM0(R"(<reflectance val="1"><texture id="4" type="texref"/></reflectance>)"),
       {"texture id 4 is not in textures_lib", "<texture id=\"4\""}},
      {&SceneText::materials, materialM0(R"(<ref id="5"/>)"),
       {"material id 5 is not in materials_lib", "<ref id=\"5\""}},
      {&SceneText::scenes, sceneWith(R"(<instance_light id="0" light_id="4" matrix="1 0 0 0 0 1 0 3 0 0 1 0 0 0 0 1"/>)"),
       {"light_id 4 is not in lights_lib", "light_id=\"4\""}},
      {&SceneText::scenes,
       sceneWith(R"(<instance id="0" mesh_id="0" light_id="2" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"/>)"),
       {"light_id 2 is not in lights_lib", "light_id=\"2\""}},
      {&SceneText::scenes, R"(<scenes><scene id="0"><remap_lists>
      <remap_list id="0" size="2" val="0 77"/></remap_lists></scene></scenes>)",
       {"maps to material id 77", "val=\"0 77\""}},
  });
}

TEST_F(LoaderTest, MissingFiles) {
  expectErrors(vfs, {
      {&SceneText::geometry, R"(<geometry_lib>
      <mesh id="0" name="quad" type="vsgf" loc="nope.vsgf"/></geometry_lib>)",
       {"nope.vsgf' not found", "nope.vsgf"}},
      {&SceneText::spectra, R"(<spectra_lib>
      <spectrum id="0" name="x" loc="spd/missing.spd"/></spectra_lib>)",
       {"missing.spd' not found", "missing.spd"}},
  });
  {
    SceneText t;
    t.textures = R"(<textures_lib>
      <texture id="0" name="x" loc="missing.image4ub" offset="8"/></textures_lib>)";
    EXPECT_EQ(vfs.error(t.str()), "");  // unused: never read
    t.materials = materialM0(R"(<reflectance val="1"><texture id="0" type="texref"/></reflectance>)");
    expectError(vfs, t.str(), {"missing.image4ub' not found", "missing.image4ub"});
  }
  EXPECT_THROW(loadHydraScene("/definitely/not/here.xml", {}), Error);
}

TEST_F(LoaderTest, BadNumbers) {
  expectErrors(vfs, {
      {&SceneText::materials, materialM0(R"(<alpha val="0.x5"/>)"), {"bad number '0.x5'", "0.x5"}},
      {&SceneText::scenes, sceneWith(R"(<instance id="0" mesh_id="0" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0"/>)"),
       {"must have 16 numbers", "<instance"}},
      {&SceneText::render, R"(<render_lib><render_settings id="0">
      <width>6x4</width></render_settings></render_lib>)",
       {"bad integer '6x4'", "<width>"}},
      {&SceneText::materials, materialM0(R"(<alpha val="1e60"/>)"), {"out of the float range", "1e60"}},
  });
  for (const char* v : {"1e-60", "1.5e-42", "3.0e38", "-2.5E+37", "+0.5", ".25"}) {  // tiny and huge are fine
    SceneText t;
    t.materials = std::string(R"(<materials_lib><material id="0" name="m0" type="loader_test_mat"><alpha val=")") + v +
                  R"("/></material></materials_lib>)";
    EXPECT_EQ(vfs.error(t.str()), "") << v;
  }
}

TEST_F(LoaderTest, UnknownMaterialParameter) {
  SceneText t;
  t.materials = R"(<materials_lib><material id="0" name="m0" type="loader_test_mat">
      <reflectance val="0.5"/>
      <alpah val="0.2"/></material></materials_lib>)";
  std::string xml = t.str();
  expectError(vfs, xml, {"unknown parameter 'alpah' in material 'm0' (type 'loader_test_mat')", "<alpah"});
  std::string e = vfs.error(xml);
  EXPECT_NE(e.find("alpha"), std::string::npos) << e;  // names what it reads
  // An unread child of a read element is unknown too.
  SceneText t2;
  t2.materials = R"(<materials_lib><material id="0" name="m0" type="loader_test_mat"><reflectance val="0.5">
      <spektrum id="0" type="ref"/></reflectance></material></materials_lib>)";
  expectError(vfs, t2.str(), {"unknown parameter 'reflectance/spektrum'", "<spektrum"});
}

TEST_F(LoaderTest, UnknownMaterialTypeNamesTheRegisteredOnes) {
  SceneText t;
  t.materials = R"(<materials_lib>
      <material id="0" name="m0" type="velvet"/></materials_lib>)";
  std::string xml = t.str();
  expectError(vfs, xml, {"unsupported material type 'velvet'", "type=\"velvet\""});
  std::string e = vfs.error(xml);
  EXPECT_NE(e.find("loader_test_mat"), std::string::npos) << e;
}

TEST_F(LoaderTest, UnknownLightParameterAndType) {
  {
    SceneText t;
    t.lights = R"(<lights_lib><light id="0" name="l" type="point" distribution="uniform">
      <intensity><color val="1"/><multiplier val="1"/></intensity>
      <falloff val="3"/></light></lights_lib>)";
    expectError(vfs, t.str(), {"unknown parameter 'falloff' in light 'l' (type 'point')", "<falloff"});
  }
  {
    SceneText t;
    t.lights = R"(<lights_lib>
      <light id="0" name="l" type="laser"/></lights_lib>)";
    std::string xml = t.str();
    expectError(vfs, xml, {"unsupported light type 'laser'", "type=\"laser\""});
    EXPECT_NE(vfs.error(xml).find("area"), std::string::npos);
  }
}

TEST_F(LoaderTest, UnknownAttributeOfAnAttributeStyleElement) {
  SceneText t;
  t.lights = R"(<lights_lib><light id="0" name="a" type="area" shape="rect">
      <size half_lenght="1" half_width="1"/><intensity><color val="1"/><multiplier val="1"/></intensity></light></lights_lib>)";
  expectError(vfs, t.str(), {"unknown attribute 'half_lenght' of <size> in light 'a' (type 'area')", "half_lenght"});
}

TEST_F(LoaderTest, DuplicateIds) {
  SceneText t;
  t.materials = R"(<materials_lib><material id="0" name="a" type="loader_test_mat"/>
      <material id="0" name="b" type="loader_test_mat"/></materials_lib>)";
  expectError(vfs, t.str(), {"duplicate material id 0", "name=\"b\""});
}

// ---------------------------------------------------------------------------------------------
// Leniency: unused library entries are skipped; recognised-but-unimplemented features warn
// (errors under strict); malformed input stays an error.

// A procedural texture entry as the 3ds Max exporter writes one (the .c file is never read).
std::string procTexture(int id, const std::string& cfile) {
  return "<texture id=\"" + std::to_string(id) + "\" name=\"p\" type=\"proc\">\n"
         "  <code file=\"c:/[Hydra]/pluginFiles/ProceduralTextures/" + cfile + "\" main=\"main\" loc=\"data/proctex_0000" +
         std::to_string(id) + ".c\">\n"
         "    <generated><arg id=\"0\" type=\"float\" name=\"x\" size=\"1\" wsize=\"1\" woffset=\"0\"/><return type=\"float4\"/>"
         "</generated>\n  </code>\n</texture>\n";
}

TEST_F(LoaderTest, UnusedLibraryEntriesAreSkippedWithoutWarnings) {
  SceneText t;
  t.textures = "<textures_lib>\n" + procTexture(1, "falloff.c") + procTexture(2, "some_unknown_noise.c") +
               R"(<texture id="3" name="gone" loc="data/not_there.image4ub" offset="8"/></textures_lib>)";
  t.materials = R"(<materials_lib><material id="0" name="m0" type="loader_test_mat"><reflectance val="0.5"/></material>
      <material id="5" name="unused" type="hydra_material"><reflectivity><no_such_thing val="1"/></reflectivity>
        <diffuse><color val="1 1 1"><texture id="2" type="texref_proc"/></color></diffuse></material>
      <material id="6" name="unused2" type="a_type_nobody_registered"/></materials_lib>)";
  auto s = vfs.load(t.str());
  EXPECT_TRUE(s->warnings.empty()) << s->warnings.front().str();
  ASSERT_EQ(s->materials.size(), 1u);
  EXPECT_EQ(s->materialNames, (std::vector<std::string>{"m0"}));
  EXPECT_EQ(s->materialIndexById.count(5), 0u);
  EXPECT_TRUE(s->textures.empty());
  // Strict changes nothing for unused entries.
  LoadOptions strict = vfs.options();
  strict.strict = true;
  EXPECT_NO_THROW(loadHydraScene("vfs/scene.xml", strict));
}

TEST_F(LoaderTest, UsedUnsupportedProceduralTextureWarnsOnceAndFailsUnderStrict) {
  SceneText t;
  t.textures = "<textures_lib>\n" + procTexture(2, "some_unknown_noise.c") + "</textures_lib>";
  vfs.files["vfs/quad.vsgf"] = writeVsgf(test::quadMesh(0, 1));
  t.materials = R"(<materials_lib><material id="0" name="m0" type="loader_test_mat"><reflectance val="0.5 0.5 0.5">
        <texture id="2" type="texref_proc"><arg id="0" name="x" type="float" size="1" val="1"/></texture>
      </reflectance></material>
      <material id="1" name="m1" type="loader_test_mat"><reflectance val="0.5">
        <texture id="2" type="texref_proc"><arg id="0" name="x" type="float" size="1" val="2"/></texture>
      </reflectance></material></materials_lib>)";
  const std::string xml = t.str();
  auto s = vfs.load(xml);
  ASSERT_EQ(s->warnings.size(), 2u);  // two references, one kind: summarised as one line
  const Warning& w = s->warnings[0];
  EXPECT_EQ(w.loc.file, "vfs/scene.xml");
  EXPECT_EQ(w.loc.line, lineOf(xml, "<texture id=\"2\" type=\"texref_proc\">"));
  EXPECT_NE(w.message.find("some_unknown_noise.c"), std::string::npos) << w.message;
  EXPECT_NE(w.message.find("untextured"), std::string::npos) << w.message;  // what is done instead
  auto lines = summarizeWarnings(s->warnings);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].rfind("vfs/scene.xml:" + std::to_string(w.loc.line) + ": warning: ", 0), 0u) << lines[0];
  // The parameter keeps its own value (no texture).
  auto* m = dynamic_cast<const LoaderTestMaterial*>(s->materials[0].get());
  ASSERT_TRUE(m);
  EXPECT_FALSE(m->refl.hasTexture());
  // --strict: the same text as an error.
  LoadOptions strict = vfs.options();
  strict.strict = true;
  try {
    loadHydraScene("vfs/scene.xml", strict);
    FAIL() << "no error under strict";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("vfs/scene.xml:" + std::to_string(w.loc.line) + ": ", 0), 0u) << msg;
    EXPECT_NE(msg.find("some_unknown_noise.c"), std::string::npos) << msg;
    EXPECT_NE(msg.find("--strict"), std::string::npos) << msg;
  }
}

// A render setting nobody reads is a located warning naming it and the nearest known one (an
// error under --strict); HydraCore2/3's own settings are read and ignored without a word.
TEST_F(LoaderTest, UnknownRenderSettingWarnsWithTheNearestName) {
  SceneText t;
  t.render = R"(<render_lib><render_settings type="HydraModern" id="0"><width>64</width><height>32</height>
      <maxRaysPerPixel>4</maxRaysPerPixel><method_primary>pathtracing</method_primary><pt_error>2</pt_error>
      <maxRaysPerPixels>1024</maxRaysPerPixels></render_settings></render_lib>)";
  const std::string xml = t.str();
  auto s = vfs.load(xml);
  ASSERT_EQ(s->warnings.size(), 1u);
  EXPECT_EQ(s->warnings[0].loc.line, lineOf(xml, "<maxRaysPerPixels>"));
  EXPECT_NE(s->warnings[0].message.find("<maxRaysPerPixels> is not known"), std::string::npos) << s->warnings[0].message;
  EXPECT_NE(s->warnings[0].message.find("did you mean <maxRaysPerPixel>?"), std::string::npos) << s->warnings[0].message;
  EXPECT_EQ(s->settings.spp, 4);
  LoadOptions strict = vfs.options();
  strict.strict = true;
  EXPECT_THROW(loadHydraScene("vfs/scene.xml", strict), Error);
}

// Attribute typos never pass silently: an attribute nothing reads is a located warning with the
// nearest name (an error under --strict); a value or a required attribute that is absent while a
// near miss is present is an error naming both.
TEST_F(LoaderTest, MisspelledAttributesWarnOrFailWithTheNearestName) {
  auto warningsOf = [&](const SceneText& t) {
    auto s = vfs.load(t.str());
    std::string all;
    for (const Warning& w : s->warnings) all += w.str() + "\n";
    return all;
  };
  {  // a stray attribute beside the value
    SceneText t;
    t.materials = R"(<materials_lib><material id="0" name="m0" type="loader_test_mat"><reflectance val="0.5" vla="0.9"/></material></materials_lib>)";
    const std::string w = warningsOf(t);
    EXPECT_NE(w.find("attribute 'vla' of <reflectance> in material 'm0'"), std::string::npos) << w;
    EXPECT_NE(w.find("did you mean 'val'?"), std::string::npos) << w;
    LoadOptions strict = vfs.options();
    strict.strict = true;
    EXPECT_THROW(loadHydraScene("vfs/scene.xml", strict), Error);
  }
  {  // the value itself misspelt: no value at all, an error
    SceneText t;
    t.materials = R"(<materials_lib><material id="0" name="m0" type="loader_test_mat"><reflectance vall="0.9"/></material></materials_lib>)";
    expectError(vfs, t.str(), {"'reflectance' has no value: attribute 'vall' is not read (did you mean 'val'?)", "<reflectance vall"});
  }
  {  // a light's and a material's own attributes
    SceneText t;
    t.lights = R"(<lights_lib><light id="0" name="l" type="point" shape="point" distribution="uniform" visibel="0">
      <intensity><color val="1 1 1"/><multiplier val="2"/></intensity></light></lights_lib>)";
    const std::string w = warningsOf(t);
    EXPECT_NE(w.find("attribute 'visibel' of <light> in light 'l'"), std::string::npos) << w;
    EXPECT_NE(w.find("did you mean 'visible'?"), std::string::npos) << w;
  }
  {  // instance attributes: required ones with a near miss are errors, strays are warnings
    const std::string good = R"(<instance id="0" mesh_id="0" rmap_id="-1" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"/>)";
    for (const auto& [from, to, what] : std::vector<std::tuple<std::string, std::string, std::string>>{
             {"rmap_id=", "rmap_idd=", "<instance> has no attribute 'rmap_id' but an unknown 'rmap_idd' (did you mean 'rmap_id'?)"},
             {"matrix=", "matrx=", "<instance> has no attribute 'matrix' but an unknown 'matrx' (did you mean 'matrix'?)"},
             {"mesh_id=", "mesh_idd=", "<instance> has no attribute 'mesh_id' but an unknown 'mesh_idd'"}}) {
      SceneText t;
      std::string inst = good;
      inst.replace(inst.find(from), from.size(), to);
      t.scenes.replace(t.scenes.find(good), good.size(), inst);
      expectError(vfs, t.str(), {what, "<instance id=\"0\""});
    }
    SceneText t;
    t.scenes.replace(t.scenes.find(good), good.size(),
                     R"(<instance id="0" mesh_id="0" rmap_id="-1" scn_idd="0" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"/>)");
    const std::string w = warningsOf(t);
    EXPECT_NE(w.find("attribute 'scn_idd' of <instance> is not read; it is ignored (did you mean 'scn_id'?)"), std::string::npos) << w;
  }
  {  // library entries: a mesh's loc and a spectrum's value
    SceneText t;
    t.geometry = R"(<geometry_lib><mesh id="0" name="quad" type="vsgf" locc="quad.vsgf"/></geometry_lib>)";
    expectError(vfs, t.str(), {"<mesh> has no attribute 'loc' but an unknown 'locc' (did you mean 'loc'?)", "<mesh id"});
    SceneText u;
    u.spectra = R"(<spectra_lib><spectrum id="0" name="flat" vaule="400 0.5 700 0.5"/></spectra_lib>)";
    expectError(vfs, u.str(), {"<spectrum> has no attribute 'value' but an unknown 'vaule' (did you mean 'value'?)", "<spectrum id"});
  }
}

TEST_F(LoaderTest, MisspelledParameterOfAUsedMaterialIsStillAnError) {
  SceneText t;
  t.textures = "<textures_lib>\n" + procTexture(1, "falloff.c") + "</textures_lib>";
  t.materials = R"(<materials_lib><material id="0" name="m0" type="loader_test_mat">
      <reflectanse val="0.5"/></material></materials_lib>)";
  expectError(vfs, t.str(), {"unknown parameter 'reflectanse' in material 'm0'", "<reflectanse"});
  // A dangling texture id stays an error, also for a procedural reference.
  t.materials = R"(<materials_lib><material id="0" name="m0" type="loader_test_mat"><reflectance val="0.5">
      <texture id="9" type="texref_proc"/></reflectance></material></materials_lib>)";
  expectError(vfs, t.str(), {"texture id 9 is not in textures_lib", "<texture id=\"9\""});
}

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
TEST_F(LoaderTest, TexrefAttributesAreChecked) {
  vfs.files["vfs/tex/t.image4ub"] = std::string(8 + 4, '\0').replace(0, 8, std::string("\1\0\0\0\1\0\0\0", 8));
  auto scene = [](const std::string& attrs) {
    SceneText t;
    t.textures = R"(<textures_lib><texture id="3" name="t" loc="tex/t.image4ub" offset="8" width="1" height="1"/></textures_lib>)";
    t.materials = R"(<materials_lib><material id="0" name="m0" type="loader_test_mat"><reflectance val="0.5 0.5 0.5">
      <texture id="3" type="texref" )" + attrs + R"(/></reflectance></material></materials_lib>)";
    return t.str();
  };
  EXPECT_NO_THROW(vfs.load(scene(R"(addressing_mode_u="clamp")")));
  expectError(vfs, scene(R"(addressing_mod_u="clamp")"), {"unknown attribute 'addressing_mod_u'", "addressing_mod_u"});
  EXPECT_NE(vfs.error(scene(R"(addressing_mod_u="clamp")")).find("addressing_mode_u"), std::string::npos);
  expectError(vfs, scene(R"(input_alpha="blue")"), {"input_alpha must be alpha, rgb or luminance", "input_alpha"});
  // filter (the 3ds Max exporter writes filter="point"): nearest texel; a bad value is an error
  EXPECT_NO_THROW(vfs.load(scene(R"(filter="point")")));
  EXPECT_NO_THROW(vfs.load(scene(R"(filter="bilinear")")));
  expectError(vfs, scene(R"(filter="pointy")"), {"filter must be point, nearest, bilinear or linear", "pointy"});
}

// filter="point": the texel containing uv (no blend with its neighbours); bilinear otherwise.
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

}  // namespace
}  // namespace hf
