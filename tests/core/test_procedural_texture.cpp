// Procedural textures of the 3ds Max exporter (textures/*.cpp), loaded through the real
// XML loader from texref_proc references and checked against hand computations; AmbOcc against a
// fake ray query and against the real BVH (analytic occlusion under a ceiling); the coefficient
// lattice of a procedurally textured parameter against the projected wavelength value.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "hydra_core/geometry/accel.h"
#include "scene_io/hydra/hydra_loader.h"
#include "hydra_core/shading/procedural_texture.h"
#include "scene_io/hydra/vsgf.h"
#include "hydra_fourier/projection.h"
#include "materials/spectral_coeffs.h"
#include "test_loader_util.h"

namespace hf {
namespace {

// Reads one textured spectral parameter "color".
class ProcTestMaterial : public Material {
 public:
  explicit ProcTestMaterial(MaterialInput& in) { color = in.getSpectral("color", SpectralParam::constant(1.0f), RGBUsage::Albedo); }
  std::string typeName() const override { return "proc_test_mat"; }
  uint32_t flags() const override { return kReflection | kDiffuse; }
  bool sample(const ShadingContext&, const Vec3&, float, Vec2, float, BSDFSample&) const override { return false; }
  float pdf(const ShadingContext&, const Vec3&, const Vec3&) const override { return 0; }
  void eval(const ShadingContext&, const Vec3&, const Vec3&, const BSDFSample*, const SpectralQuery& q, float* out) const override {
    for (int i = 0; i < q.n; ++i) out[i] = 0;
  }
  SpectralParam color;
};
HF_REGISTER_MATERIAL(ProcTestMaterial, "proc_test_mat", "test-only material of test_procedural_texture.cpp");

// The exporter's library entry of a procedural texture (its C source is never read).
std::string procEntry(int id, const std::string& file) {
  return "<texture id=\"" + std::to_string(id) + "\" name=\"p\" type=\"proc\"><code file=\"c:/[Hydra]/pluginFiles/ProceduralTextures/" +
         file + "\" main=\"main\" loc=\"data/proctex_0000" + std::to_string(id) + ".c\"/></texture>\n";
}

// A scene whose quad (material 0) uses `colorXml` (a <color> element) and an optional ceiling quad
// at height `ceiling` (material 1, plain).
std::string sceneXml(const std::string& textures, const std::string& colorXml, float ceiling = -1) {
  std::string inst = R"(<instance id="0" mesh_id="0" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"/>)";
  if (ceiling > 0)
    inst += "<instance id=\"1\" mesh_id=\"1\" matrix=\"3 0 0 0 0 1 0 " + std::to_string(ceiling) + " 0 0 3 0 0 0 0 1\"/>";
  return "<textures_lib>" + textures + "</textures_lib>\n<materials_lib>\n<material id=\"0\" name=\"m\" type=\"proc_test_mat\">" +
         colorXml + "</material>\n<material id=\"1\" name=\"plain\" type=\"proc_test_mat\"/>\n</materials_lib>\n" +
         R"(<geometry_lib><mesh id="0" name="floor" type="vsgf" loc="floor.vsgf"/><mesh id="1" name="ceiling" type="vsgf" loc="ceiling.vsgf"/></geometry_lib>
<scenes><scene id="0">)" + inst + "</scene></scenes>\n";
}

struct Procedural : ::testing::Test {
  test::Vfs vfs;
  void SetUp() override {
    vfs.files["vfs/floor.vsgf"] = writeVsgf(test::quadMesh(0, 0));
    vfs.files["vfs/ceiling.vsgf"] = writeVsgf(test::quadMesh(1, 1));
    // 2x1 image: left texel red, right texel blue (gamma 2.2 decodes 255 -> 1 and 0 -> 0)
    std::string img(16, '\0');
    int32_t wh[2] = {2, 1};
    std::memcpy(&img[0], wh, 8);
    const unsigned char px[8] = {255, 0, 0, 255, 0, 0, 255, 255};
    std::memcpy(&img[8], px, 8);
    vfs.files["vfs/rb.image4ub"] = img;
  }
  std::unique_ptr<Scene> scene;
  const SpectralParam& load(const std::string& xml) {
    scene = vfs.load(xml);
    return dynamic_cast<const ProcTestMaterial&>(*scene->materials[scene->materialIndexById.at(0)]).color;
  }
};

Vec4 evalAt(const SpectralParam& p, const TexturePoint& tp) {
  EXPECT_TRUE(p.texture().procedural);
  return p.texture().sample(tp);
}

TEST_F(Procedural, FalloffMixesByTheViewAngle) {
  const SpectralParam& c = load(sceneXml(procEntry(1, "falloff.c"), R"(<color val="1 1 1"><texture id="1" type="texref_proc">
      <arg id="0" name="color1" type="float4" size="1" val="0 0 0 1"/>
      <arg id="1" name="color2" type="float4" size="1" val="0.2 0.6 1 1"/></texture></color>)"));
  EXPECT_TRUE(scene->warnings.empty());
  TexturePoint tp;
  tp.ns = {0, 1, 0};
  tp.wo = normalize(Vec3(1, 1, 0));  // cos 45°
  Vec4 v = evalAt(c, tp);
  const float k = std::sqrt(0.5f);
  EXPECT_NEAR(v.x, 0.2f * k, 1e-6f);
  EXPECT_NEAR(v.y, 0.6f * k, 1e-6f);
  EXPECT_NEAR(v.z, 1.0f * k, 1e-6f);
  tp.wo = {0, -1, 0};  // from below: |cos| = 1
  EXPECT_NEAR(evalAt(c, tp).y, 0.6f, 1e-6f);
  // The spectral parameter multiplies base by the value (RGB domain).
  float out[3];
  c.eval(tp, SpectralQuery{SpectralQuery::RGB, nullptr, 3}, out);
  EXPECT_NEAR(out[2], 1.0f, 1e-6f);
}

TEST_F(Procedural, HexaplanarProjectsByTheNormal) {
  const SpectralParam& c = load(sceneXml(procEntry(2, "hexaplanar.c") + R"(<texture id="5" name="rb" loc="rb.image4ub" offset="8"/>)",
                                         R"(<color val="1 1 1"><texture id="2" type="texref_proc">
      <arg id="0" name="texX1" type="sampler2D" size="1" val="-1"/><arg id="1" name="texY1" type="sampler2D" size="1" val="-1"/>
      <arg id="2" name="texZ1" type="sampler2D" size="1" val="-1"/><arg id="3" name="texX2" type="sampler2D" size="1" val="-1"/>
      <arg id="4" name="texY2" type="sampler2D" size="1" val="5"/><arg id="5" name="texZ2" type="sampler2D" size="1" val="-1"/>
      <arg id="6" name="blendSize" type="float" size="1" val="2"/><arg id="7" name="mapScale" type="float" size="1" val="2"/>
      </texture></color>)"));
  EXPECT_TRUE(scene->warnings.empty());
  TexturePoint tp;
  // Straight up: only the Y2 image, at uv = (p.x, p.z) / 2 = (0.25, 0.5) -> the left (red) texel centre.
  tp.ns = {0, 1, 0};
  tp.p = {0.5f, 7.0f, 1.0f};
  Vec4 v = evalAt(c, tp);
  EXPECT_NEAR(v.x, 1.0f, 1e-4f);
  EXPECT_NEAR(v.z, 0.0f, 1e-4f);
  tp.p = {1.5f, 7.0f, 1.0f};  // uv.x = 0.75: the blue texel
  EXPECT_NEAR(evalAt(c, tp).z, 1.0f, 1e-4f);
  // Straight down: the Y1 slot is -1 (white).
  tp.ns = {0, -1, 0};
  EXPECT_NEAR(evalAt(c, tp).y, 1.0f, 1e-4f);
  // 45° between +x (white) and +y (red at this point): weights |n|^2 = 1/2 each, w/(w·w) then
  // normalised: equal -> (1 + 1)/2, (1 + 0)/2, (1 + 0)/2.
  tp.ns = normalize(Vec3(1, 1, 0));
  tp.p = {0.5f, 7.0f, 1.0f};
  v = evalAt(c, tp);
  EXPECT_NEAR(v.x, 1.0f, 1e-4f);
  EXPECT_NEAR(v.y, 0.5f, 1e-4f);
  EXPECT_NEAR(v.z, 0.5f, 1e-4f);
}

// Counts queries; answers "occluded" for the first k of every 4.
struct FakeRays : RayQuery {
  mutable int calls = 0, lastGeometry = -2;
  int occludedOf4 = 0;
  bool occludedBy(const Vec3&, const Vec3& d, float tmax, int onlyGeometry) const override {
    lastGeometry = onlyGeometry;
    EXPECT_NEAR(length(d), 1.0f, 1e-5f);
    EXPECT_FLOAT_EQ(tmax, 0.5f);
    return (calls++ % 4) < occludedOf4;
  }
};

const char* kAoRef = R"(<color val="1 1 1"><texture id="3" type="texref_proc">
      <arg id="0" name="colorHit" type="float3" size="1" val="0.1 0.2 0.3"/><arg id="1" name="texHit" type="sampler2D" size="1" val="-1"/>
      <arg id="2" name="colorMiss" type="float3" size="1" val="0.9 0.8 0.7"/><arg id="3" name="texMiss" type="sampler2D" size="1" val="-1"/>
      <arg id="4" name="falloffPower" type="float" size="1" val="2"/>
      <ao length="0.5" local="LOCAL" hemisphere="up"/></texture></color>)";

std::string aoRef(const char* local) {
  std::string s = kAoRef;
  s.replace(s.find("LOCAL"), 5, local);
  return s;
}

TEST_F(Procedural, AmbientOcclusionFromFourRaysMemoisedPerHit) {
  const SpectralParam& c = load(sceneXml(procEntry(3, "AmbOcc.c"), aoRef("1")));
  EXPECT_TRUE(scene->warnings.empty());
  FakeRays rays;
  rays.occludedOf4 = 1;  // ao = 3/4
  TexturePoint tp;
  tp.ns = tp.ng = {0, 1, 0};
  tp.rays = &rays;
  tp.geometry = 7;
  tp.seed = 42;
  Vec4 v = evalAt(c, tp);
  const float a = 0.75f * 0.75f;  // ao^falloffPower
  EXPECT_NEAR(v.x, 0.1f + a * 0.8f, 1e-6f);
  EXPECT_NEAR(v.y, 0.2f + a * 0.6f, 1e-6f);
  EXPECT_NEAR(v.z, 0.3f + a * 0.4f, 1e-6f);
  EXPECT_EQ(rays.calls, 4);
  EXPECT_EQ(rays.lastGeometry, 7);  // local: only the hit's own instance
  // A second lookup at the same hit traces nothing and agrees.
  Vec4 w = evalAt(c, tp);
  EXPECT_EQ(rays.calls, 4);
  EXPECT_EQ(w.x, v.x);
  // Everything occluded -> colorHit; nothing -> colorMiss; no ray queries -> colorMiss.
  rays.occludedOf4 = 4;
  TexturePoint tp2 = tp;
  tp2.memoKey[0] = tp2.memoKey[1] = nullptr;
  EXPECT_NEAR(evalAt(c, tp2).y, 0.2f, 1e-6f);
  TexturePoint none;
  EXPECT_NEAR(evalAt(c, none).z, 0.7f, 1e-6f);
  // local="false" (HydraCore2 reads local as an integer): every instance occludes.
  const SpectralParam& g = load(sceneXml(procEntry(3, "AmbOcc.c"), aoRef("false")));
  TexturePoint tp3 = tp;
  tp3.memoKey[0] = tp3.memoKey[1] = nullptr;
  evalAt(g, tp3);
  EXPECT_EQ(rays.lastGeometry, -1);
}

TEST_F(Procedural, AmbientOcclusionUnderACeilingWithTheRealBvh) {
  // The floor (y = 0) under a 6x6 ceiling at height h, AO rays of length L = 0.5 around +y
  // (hemisphere="down" = against the floor's file normal −y). A cosine-distributed ray is blocked
  // iff cos θ >= h / L (the ceiling is wide enough for every ray shorter than L), so the expected
  // unoccluded fraction is (h / L)²; above L nothing is ever hit.
  std::string ref = aoRef("0");
  ref.replace(ref.find("hemisphere=\"up\""), 15, "hemisphere=\"down\"");
  for (float h : {0.25f, 0.7f}) {
    scene = vfs.load(sceneXml(procEntry(3, "AmbOcc.c"), ref, h));
    const SpectralParam& c = dynamic_cast<const ProcTestMaterial&>(*scene->materials[scene->materialIndexById.at(0)]).color;
    Accel accel(*scene);
    const int N = 400;
    double sum = 0;
    for (int seed = 0; seed < N; ++seed) {
      TexturePoint tp;
      tp.p = {0.1f, 0, -0.2f};
      tp.ns = tp.ng = {0, -1, 0};
      tp.rays = &accel;
      tp.seed = uint32_t(seed);
      Vec4 v = evalAt(c, tp);
      sum += std::sqrt(std::max(0.0f, (v.x - 0.1f) / 0.8f));  // value = hit + ao² (miss − hit)
    }
    const double want = h < 0.5f ? (h / 0.5) * (h / 0.5) : 1.0;
    // 4 N Bernoulli rays: σ of the mean = sqrt(p (1 − p) / 4N) ≈ 0.011 for p = 0.25
    EXPECT_NEAR(sum / N, want, h < 0.5f ? 0.05 : 1e-6) << h;
  }
}

TEST_F(Procedural, ArgumentsAndElementsAreChecked) {
  // An argument the native implementation does not know: a located warning, the rest is used.
  std::string xml = sceneXml(procEntry(1, "falloff.c"), R"(<color val="1 1 1"><texture id="1" type="texref_proc">
      <arg id="0" name="color1" type="float4" size="1" val="0 0 0 1"/>
      <arg id="2" name="colour3" type="float4" size="1" val="1 1 1 1"/></texture></color>)");
  scene = vfs.load(xml);
  ASSERT_EQ(scene->warnings.size(), 1u);
  EXPECT_NE(scene->warnings[0].message.find("colour3"), std::string::npos) << scene->warnings[0].message;
  EXPECT_EQ(scene->warnings[0].loc.line, 1 + int(std::count(xml.begin(), xml.begin() + xml.find("colour3"), '\n')));
  // A wrong number of values, an unknown element: errors.
  EXPECT_NE(vfs.error(sceneXml(procEntry(1, "falloff.c"), R"(<color val="1"><texture id="1" type="texref_proc">
      <arg id="0" name="color1" type="float4" size="1" val="0 0 1"/></texture></color>)")).find("must be 4 number(s)"), std::string::npos);
  EXPECT_NE(vfs.error(sceneXml(procEntry(1, "falloff.c"), R"(<color val="1"><texture id="1" type="texref_proc">
      <aoo length="1"/></texture></color>)")).find("unknown element <aoo>"), std::string::npos);
  EXPECT_NE(vfs.error(sceneXml(procEntry(3, "AmbOcc.c"), R"(<color val="1"><texture id="3" type="texref_proc">
      <ao length="1" hemisphere="sideways"/></texture></color>)")).find("hemisphere"), std::string::npos);
  // A sampler2D naming a missing image entry: a dangling id.
  EXPECT_NE(vfs.error(sceneXml(procEntry(2, "hexaplanar.c"), R"(<color val="1"><texture id="2" type="texref_proc">
      <arg id="0" name="texX1" type="sampler2D" size="1" val="9"/></texture></color>)")).find("texture id 9 is not in textures_lib"),
            std::string::npos);
}

TEST_F(Procedural, CoefficientLatticeMatchesTheProjectedWavelengthValue) {
  const SpectralParam& c = load(sceneXml(procEntry(1, "falloff.c"), R"(<color val="0.8 0.5 0.3"><texture id="1" type="texref_proc">
      <arg id="0" name="color1" type="float4" size="1" val="0 0 0 1"/>
      <arg id="1" name="color2" type="float4" size="1" val="0.25 0.5625 1 1"/></texture></color>)"));
  const int n = 12;
  CoeffParam cp(c, n);
  ASSERT_TRUE(cp.textured());
  std::vector<float> lam(fourier::kGridCount), wl(fourier::kGridCount);
  for (int i = 0; i < fourier::kGridCount; ++i) lam[i] = float(fourier::kLambdaMin + i);
  SpectralQuery q{SpectralQuery::Wavelengths, lam.data(), fourier::kGridCount};
  TexturePoint tp;
  tp.ns = {0, 0, 1};
  const fourier::CoeffsD base = projectSpectralBase(c, n);
  for (float cosv : {1.0f, 0.6f}) {
    tp.wo = {std::sqrt(1 - cosv * cosv), 0, cosv};
    c.eval(tp, q, wl.data());
    // The wavelength domain's value base(λ) × up(rgb)(λ), projected.
    fourier::CoeffsD want = fourier::projectGrid(std::vector<double>(wl.begin(), wl.end()).data(), n);
    fourier::Coeffs got;
    cp.eval(tp, got);
    double err = 0;
    for (int k = 0; k < n; ++k) err = std::max(err, std::abs(double(got[k]) - want[k]));
    if (cosv == 1.0f) {
      // (0.25, 0.5625, 1) is a node of the RGB lattice (largest component 1, ratios 0.25 and
      // 0.5625 at √ = 0.5, 0.75): the lookup is the projection of up(rgb), and the non-constant
      // base enters as the truncated product with its projection.
      const Vec4 rgb = c.texture().sample(tp);
      const RGBSpectrum up = rgbToSpectrum(Vec3(rgb.x, rgb.y, rgb.z), RGBUsage::Albedo);
      std::vector<double> g(fourier::kGridCount);
      for (int i = 0; i < fourier::kGridCount; ++i) g[i] = up.eval(lam[i]);
      const fourier::CoeffsD prod = fourier::product(base, fourier::projectGrid(g.data(), n));
      double perr = 0;
      for (int k = 0; k < n; ++k) perr = std::max(perr, std::abs(double(got[k]) - prod[k]));
      EXPECT_LT(perr, 1e-5);
      EXPECT_LT(err, 1e-3);  // the truncated product against the projected product
    } else {
      EXPECT_LT(err, 1.5e-2) << cosv;  // between nodes: trilinear in the lattice
    }
  }
}

}  // namespace
}  // namespace hf
