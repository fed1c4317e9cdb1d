// The worked examples of docs/architecture.md ("Adding a plugin"): docs/examples/*.cpp are compiled
// into this executable (tests/CMakeLists.txt), so every one of them must build against the current
// interfaces; each test here uses one example the way the program would (by its registered name, or
// through buildScene) and checks what it computes. The first test checks that the page quotes
// every example file exactly as it is, so that the page cannot drift from the compiled code.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "hydra_core/shading/procedural_texture.h"
#include "scene_io/scene_description.h"
#include "tests/core/test_loader_util.h"
#include "tests/integrators/render_util.h"
#include "tests/materials/fake_input.h"
#include "tools/command.h"

namespace hf {
namespace example {
std::unique_ptr<Scene> loadTriangleText(const std::string& text, const std::string& path);  // example_input_format.cpp
}  // namespace example

namespace {

namespace fs = std::filesystem;

std::string readText(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// The ```cpp blocks of a Markdown text whose first line is "// docs/examples/<name>.cpp...": <name>.cpp
// -> the block's text (every line with its newline).
std::map<std::string, std::vector<std::string>> quotedExamples(const std::string& md) {
  std::map<std::string, std::vector<std::string>> blocks;
  std::istringstream in(md);
  std::string line, body;
  bool inCpp = false, first = false;
  std::string name;
  while (std::getline(in, line)) {
    if (!inCpp && line == "```cpp") {
      inCpp = first = true;
      body.clear();
      name.clear();
      continue;
    }
    if (inCpp && line == "```") {
      inCpp = false;
      if (!name.empty()) blocks[name].push_back(body);
      continue;
    }
    if (!inCpp) continue;
    if (first) {
      const std::string prefix = "// docs/examples/";
      if (line.rfind(prefix, 0) == 0) {
        const size_t end = line.find_first_of(": ", prefix.size());
        name = line.substr(prefix.size(), end == std::string::npos ? std::string::npos : end - prefix.size());
      }
      first = false;
    }
    body += line + "\n";
  }
  EXPECT_FALSE(inCpp) << "a ```cpp block of docs/architecture.md is never closed";
  return blocks;
}

TEST(ArchitectureDoc, QuotesEveryExampleFileAsItIs) {
  const fs::path src(HF_SOURCE_DIR);
  const auto blocks = quotedExamples(readText(src / "docs/architecture.md"));
  std::set<std::string> files;
  for (const auto& e : fs::directory_iterator(src / "docs/examples"))
    if (e.path().extension() == ".cpp") files.insert(e.path().filename().string());
  EXPECT_EQ(files.size(), 6u) << "docs/examples/ holds the six worked examples of docs/architecture.md";
  for (const std::string& f : files) {
    auto it = blocks.find(f);
    ASSERT_NE(it, blocks.end()) << "docs/architecture.md does not quote docs/examples/" << f;
    EXPECT_EQ(it->second.size(), 1u) << "docs/examples/" << f << " is quoted more than once";
    EXPECT_EQ(it->second[0], readText(src / "docs/examples" / f))
        << "the ```cpp block of docs/examples/" << f << " in docs/architecture.md differs from the file";
  }
  for (const auto& [name, b] : blocks) EXPECT_TRUE(files.count(name)) << "docs/architecture.md quotes docs/examples/" << name << ", which does not exist";
}

// ------------------------------------------------------------------ an integrator
TEST(ArchitectureExamples, IntegratorRendersLikeSpec32) {
  ASSERT_TRUE(IntegratorRegistry::instance().has("spec8"));
  auto r8 = test::renderScene("scenes/cornell/cornell.xml", "spec8", {}, 16, 16, 16, 3);
  auto r32 = test::renderScene("scenes/cornell/cornell.xml", "spec32", {}, 16, 16, 16, 3);
  EXPECT_EQ(r8.description.rfind("spec8: 8 wavelengths", 0), 0u) << r8.description;
  ASSERT_TRUE(test::allFinite(r8.image));
  // The same estimator with fewer wavelengths: the same mean brightness, to the noise of 16x16x16 paths.
  const float y8 = test::luminance(test::meanRGB(r8.image)), y32 = test::luminance(test::meanRGB(r32.image));
  EXPECT_GT(y8, 0.0f);
  EXPECT_NEAR(y8 / y32, 1.0f, 0.1f) << y8 << " vs " << y32;
}

// ------------------------------------------------------------------ a material
TEST(ArchitectureExamples, MaterialIsLambertian) {
  test::FakeMaterialInput in("tinted");
  in.set("reflectance", Vec3(0.8f, 0.4f, 0.2f));
  auto m = MaterialRegistry::instance().create("material", "tinted_diffuse", in.loc(), in);
  EXPECT_TRUE(in.unused().empty());
  EXPECT_EQ(m->typeName(), "tinted_diffuse");
  ShadingContext sc;
  sc.ng = sc.ns = Vec3(0, 0, 1);
  sc.frame = Frame::fromNormal(sc.ns);
  const Vec3 wo = normalize(Vec3(0.3f, 0.1f, 1.0f)), wi = normalize(Vec3(-0.5f, 0.2f, 0.7f));
  float v[3];
  m->eval(sc, wo, wi, nullptr, SpectralQuery{SpectralQuery::RGB, nullptr, 3}, v);
  const float cosI = wi.z;
  EXPECT_NEAR(v[0], 0.8f * cosI / kPi, 1e-6f);
  EXPECT_NEAR(v[1], 0.4f * cosI / kPi, 1e-6f);
  EXPECT_NEAR(v[2], 0.2f * cosI / kPi, 1e-6f);
  BSDFSample s;
  ASSERT_TRUE(m->sample(sc, wo, 0.5f, Vec2(0.3f, 0.7f), 550.0f, s));
  EXPECT_NEAR(s.pdf, m->pdf(sc, wo, s.wi), 1e-6f);
  EXPECT_NEAR(s.pdf, s.wi.z / kPi, 1e-6f);
  EXPECT_FLOAT_EQ(m->pdf(sc, wo, Vec3(0, 0, -1)), 0.0f);  // nothing below the surface
}

// A 2x2 quad at y = 0 (diffuse, reflectance 0.5) seen from above, lit by `light`.
SceneDescription quadUnder(LightDef light) {
  SceneDescription d;
  d.path = "quad";
  d.meshes.push_back(test::quadMesh(0, 0));
  MaterialDef m;
  m.name = "grey";
  m.type = "diffuse";
  m.node.name = "material";
  m.node.add("reflectance").setVal(0.5f);
  d.materials.push_back(m);
  Instance inst;
  inst.mesh = 0;
  d.instances.push_back(inst);
  d.lights.push_back(std::move(light));
  d.camera.position = {0, 3, 0};
  d.camera.lookAt = {0, 0, 0};
  d.camera.up = {0, 0, 1};
  return d;
}

// ------------------------------------------------------------------ a light
TEST(ArchitectureExamples, LightGivesTheIrradianceOfAParallelBeam) {
  for (float mult : {1.0f, 3.0f}) {
    LightDef l;
    l.name = "sun";
    l.type = "constant_direction";  // shines along -Y: straight down onto the quad
    l.node.name = "light";
    l.node.set("shape", "point");
    ParamNode& intensity = l.node.add("intensity");
    intensity.add("color").setVal(Vec3(1.0f));
    intensity.add("multiplier").setVal(mult);
    auto scene = buildScene(quadUnder(l), "");
    ASSERT_EQ(scene->lights.size(), 1u);
    EXPECT_EQ(scene->lights[0]->typeName(), "constant_direction");
    EXPECT_TRUE(scene->lights[0]->isDelta());
    auto r = test::renderLoaded(*scene, "rgb", {}, 8, 8, 4);
    // A Lambertian surface of albedo 0.5 under irradiance E (normal incidence): radiance 0.5 E / pi.
    const float* c = r.image.at(4, 4);
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(c[ch], 0.5f * mult / kPi, 1e-3f * mult) << "channel " << ch;
  }
}

// ------------------------------------------------------------------ a procedural texture
class FakeProceduralInput : public ProceduralInput {
 public:
  std::map<std::string, std::vector<float>> floats;
  std::set<std::string> read;
  const std::string& file() const override { return file_; }
  SourceLoc loc() const override { return {"test", 1}; }
  bool has(const std::string& arg) const override { return floats.count(arg) != 0; }
  std::vector<float> getFloats(const std::string& arg, const std::vector<float>& def) override {
    read.insert(arg);
    auto it = floats.find(arg);
    return it == floats.end() ? def : it->second;
  }
  TextureRef getTexture(const std::string&) override { return {}; }
  bool hasElement(const std::string&) const override { return false; }
  std::string getAttr(const std::string&, const std::string&, const std::string& def) override { return def; }
  void unsupported(const std::string&, const std::string&) override {}
  uint64_t streamKey() const override { return 1; }

 private:
  std::string file_ = "checker.c";
};

TEST(ArchitectureExamples, TextureIsACheckerboard) {
  FakeProceduralInput in;
  in.floats["color1"] = {1, 0, 0, 1};
  in.floats["color2"] = {0, 0, 1, 1};
  in.floats["scale"] = {0.5f};
  auto t = ProceduralRegistry::instance().create("procedural texture", "checker", in.loc(), in);
  EXPECT_EQ(in.read, (std::set<std::string>{"color1", "color2", "scale"}));
  TexturePoint tp;
  tp.uv = Vec2(0.25f, 0.25f);  // square (0, 0)
  EXPECT_EQ(t->eval(tp).x, 1.0f);
  tp.uv = Vec2(0.75f, 0.25f);  // square (1, 0)
  EXPECT_EQ(t->eval(tp).z, 1.0f);
  EXPECT_EQ(t->eval(tp).x, 0.0f);
  tp.uv = Vec2(0.75f, 0.75f);  // square (1, 1)
  EXPECT_EQ(t->eval(tp).x, 1.0f);
  const Vec4 a = t->average();
  EXPECT_FLOAT_EQ(a.x, 0.5f);
  EXPECT_FLOAT_EQ(a.z, 0.5f);
  EXPECT_FLOAT_EQ(a.w, 1.0f);
}

// ------------------------------------------------------------------ a sub-command
TEST(ArchitectureExamples, CommandGreetsAndRejectsAMissingName) {
  auto c = CommandRegistry::instance().create("command", "hello", SourceLoc{});
  char name[] = "hello", who[] = "world";
  char* good[] = {name, who};
  testing::internal::CaptureStdout();
  EXPECT_EQ(c->run(2, good), 0);
  EXPECT_EQ(testing::internal::GetCapturedStdout(), "hello, world\n");
  char* bad[] = {name};
  testing::internal::CaptureStderr();
  EXPECT_EQ(c->run(1, bad), 2);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("usage: hydra-fourier hello NAME"), std::string::npos);
}

// ------------------------------------------------------------------ an input format
const char* const kTriangleScene = R"(# a 2x2 quad at y = 0 under a point light
camera 0 2 2  0 0 0  45
diffuse 0.5 0.5 0.5
triangle -1 0 -1  1 0 1  1 0 -1
triangle -1 0 -1  -1 0 1  1 0 1
point 0 1 0  1 1 1  2
)";

TEST(ArchitectureExamples, InputFormatBuildsARenderableScene) {
  auto scene = example::loadTriangleText(kTriangleScene, "quad.tri");
  ASSERT_EQ(scene->meshes.size(), 1u);
  EXPECT_EQ(scene->meshes[0].triangleCount(), 2u);
  ASSERT_EQ(scene->materials.size(), 1u);
  EXPECT_EQ(scene->materials[0]->typeName(), "diffuse");
  ASSERT_EQ(scene->lights.size(), 1u);
  EXPECT_EQ(scene->lights[0]->typeName(), "point");
  EXPECT_FLOAT_EQ(scene->camera.position.z, 2.0f);
  auto r = test::renderLoaded(*scene, "rgb", {}, 8, 8, 4);
  ASSERT_TRUE(test::allFinite(r.image));
  // The middle of the image is the quad's centre, right below the light; the corner misses the quad.
  EXPECT_GT(r.image.at(4, 4)[1], 0.0f);
  EXPECT_GT(r.image.at(4, 4)[1], r.image.at(0, 0)[1]);  // brighter below the light than at the edge
}

TEST(ArchitectureExamples, InputFormatErrorsNameTheLine) {
  auto error = [](const std::string& text) -> std::string {
    try {
      example::loadTriangleText(text, "bad.tri");
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(error("diffuse 1 1 1\npoint 1 2 3\n"), "bad.tri:2: 'point' needs 7 numbers");
  EXPECT_EQ(error("# comment\n\nsphere 1\n"),
            "bad.tri:3: unknown statement 'sphere'; valid choices are: camera, diffuse, point, triangle");
  EXPECT_EQ(error("triangle 0 0 0 1 0 0 0 1 0\n"), "bad.tri:1: a triangle before any material");
  EXPECT_EQ(error("diffuse 1 1 1 1\n"), "bad.tri:1: unexpected '1' after 'diffuse'");
}

}  // namespace
}  // namespace hf
