// glTF 2.0 scenes (scene_io/gltf/gltf_loader.h) on the project's own small files (tests/data/gltf,
// written by scripts/make_gltf_tests.py): what each loads into, renders in every integrator, the
// gltf material's white furnace from a glTF file, direct glTF vs converted Hydra XML bit identity,
// alpha cut-outs for intersect and occlusion rays, and the located errors of malformed files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "hydra_core/geometry/accel.h"
#include "scene_io/gltf/gltf_loader.h"
#include "scene_io/hydra/hydra_loader.h"
#include "hydra_core/render/integrator.h"
#include "hydra_core/shading/opacity.h"
#include "scene_io/scene_description.h"

namespace fs = std::filesystem;

namespace {

std::string data(const std::string& f) { return std::string(HF_SOURCE_DIR) + "/tests/data/gltf/" + f; }

hf::Image renderScene(hf::Scene& scene, const std::string& integrator, int w, int h, int spp,
                      const std::map<std::string, std::string>& params = {}, uint64_t seed = 7) {
  hf::ParamSet ps;
  for (const auto& [k, v] : params) ps.set(k, v, hf::SourceLoc{"test", 0});
  auto integ = hf::IntegratorRegistry::instance().create("integrator", integrator, hf::SourceLoc{"test", 0}, ps);
  hf::RenderOptions opt;
  opt.width = w;
  opt.height = h;
  opt.spp = spp;
  opt.seed = seed;
  integ->prepare(scene, opt);
  integ->render(scene, opt);
  return integ->film().image();
}

double meanChannel(const hf::Image& img, int x0, int y0, int x1, int y1) {
  double s = 0;
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x)
      for (int c = 0; c < 3; ++c) s += img.at(x, y)[c], ++n;
  return s / n;
}

bool finiteImage(const hf::Image& img) {
  for (float v : img.data)
    if (!std::isfinite(v)) return false;
  return true;
}

std::string loadError(const std::string& file) {
  try {
    hf::loadGltfScene(data(file));
  } catch (const hf::Error& e) {
    return e.what();
  }
  return "(no error)";
}

const std::vector<std::string> kIntegrators = {"rgb", "spectral", "spec32", "fourier"};
const std::vector<std::string> kFiles = {"textured_box.gltf", "multi_primitive.gltf", "hierarchy.gltf",
                                         "emissive_quad.gltf", "embedded.glb", "transmission.gltf"};

// The mean channel value over the pixels of a 32x32 render within 9 pixels of its centre (the
// furnace sphere).
double sphereMean(const hf::Image& img) {
  double sphere = 0;
  int n = 0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x)
      if ((x - 15.5) * (x - 15.5) + (y - 15.5) * (y - 15.5) < 9 * 9) sphere += meanChannel(img, x, y, x + 1, y + 1), ++n;
  return sphere / n;
}

}  // namespace

TEST(Gltf, TexturedBox) {
  auto s = hf::loadGltfScene(data("textured_box.gltf"));
  ASSERT_EQ(s->meshes.size(), 1u);
  EXPECT_EQ(s->meshes[0].triangleCount(), 12u);
  EXPECT_EQ(s->meshes[0].texcoords.size(), 24u);
  ASSERT_EQ(s->materials.size(), 1u);
  EXPECT_EQ(s->materials[0]->typeName(), "gltf");
  EXPECT_EQ(s->textures.size(), 1u);
  ASSERT_EQ(s->lights.size(), 1u);  // no light in the file: the default environment
  EXPECT_EQ(s->lights[0]->typeName(), "sky");
  // no camera: one that frames the bounds (looks at the box's centre)
  EXPECT_NEAR(s->camera.lookAt.x, 0, 1e-5);
  EXPECT_NEAR(s->camera.lookAt.y, 0, 1e-5);
  EXPECT_GT(s->camera.position.z, 1.0f);
  hf::GltfOptions noLight;
  noLight.defaultLight = false;
  EXPECT_TRUE(hf::loadGltfScene(data("textured_box.gltf"), noLight)->lights.empty());
}

TEST(Gltf, MultiPrimitiveMeshWithGeneratedNormals) {
  auto s = hf::loadGltfScene(data("multi_primitive.gltf"));
  ASSERT_EQ(s->meshes.size(), 3u);
  EXPECT_EQ(s->materials.size(), 3u);
  EXPECT_EQ(s->instances.size(), 3u);
  EXPECT_EQ(s->meshes[0].triangleCount(), 12u);  // indexed (uint8)
  EXPECT_EQ(s->meshes[2].triangleCount(), 2u);   // triangle strip of 4 vertices (uint32)
  // non-indexed, no NORMAL: generated (flat, since no vertex is shared), unit length, outwards
  const hf::Mesh& m = s->meshes[1];
  ASSERT_EQ(m.normals.size(), m.positions.size());
  for (size_t t = 0; t < m.triangleCount(); ++t) {
    const hf::Vec3 c = (m.positions[m.indices[3 * t]] + m.positions[m.indices[3 * t + 1]] + m.positions[m.indices[3 * t + 2]]) * (1.0f / 3);
    const hf::Vec3& n = m.normals[m.indices[3 * t]];
    const hf::Vec3 fn = hf::cross(m.positions[m.indices[3 * t + 1]] - m.positions[m.indices[3 * t]],
                                  m.positions[m.indices[3 * t + 2]] - m.positions[m.indices[3 * t]]);
    if (!(hf::length(fn) > 1e-9f)) continue;  // degenerate (the poles): any normal
    EXPECT_NEAR(hf::dot(n, hf::normalize(fn)), 1.0f, 1e-5f) << "triangle " << t;  // flat
    EXPECT_NEAR(hf::length(n), 1.0f, 1e-5f);
    EXPECT_GT(hf::dot(n, c - hf::Vec3(0.6f, 0, 0)), 0.0f) << "triangle " << t;
  }
  // per-primitive materials
  std::set<uint32_t> ids;
  for (const auto& mesh : s->meshes) ids.insert(mesh.materialIds[0]);
  EXPECT_EQ(ids.size(), 3u);
}

TEST(Gltf, HierarchyInstancingCameraAndPunctualLights) {
  auto s = hf::loadGltfScene(data("hierarchy.gltf"));
  EXPECT_EQ(s->meshes.size(), 2u);     // the cube, built once, and the floor
  ASSERT_EQ(s->instances.size(), 4u);  // cube x3 (left, right, back_box), floor
  int cubes = 0;
  for (const auto& i : s->instances) cubes += i.mesh == s->instances[0].mesh;
  EXPECT_EQ(cubes, 3);
  // left: translation (-0.8, 0, 0)
  hf::Vec3 p = s->instances[0].matrix.point(hf::Vec3(0.0f));
  EXPECT_NEAR(p.x, -0.8f, 1e-6f);
  // back_box: parent matrix (rotation about Y by 0.5, translation (0,0,-1)) x child TRS (translate (0, .25, 0), scale y 2)
  hf::Vec3 q = s->instances[2].matrix.point(hf::Vec3(1, 1, 0));
  EXPECT_NEAR(q.x, std::cos(0.5f), 1e-5f);
  EXPECT_NEAR(q.y, 2.25f, 1e-5f);
  EXPECT_NEAR(q.z, -1.0f - std::sin(0.5f), 1e-5f);
  ASSERT_EQ(s->lights.size(), 3u);
  EXPECT_EQ(s->lights[0]->typeName(), "point");
  EXPECT_EQ(s->lights[1]->typeName(), "point");  // spot
  EXPECT_EQ(s->lights[2]->typeName(), "directional");
  // camera: yfov 0.7 rad, at (0, 1.2, 3.5); aspect ratio 1.5 -> 512 x 341
  EXPECT_NEAR(s->camera.fovY, 0.7f * 180 / hf::kPi, 1e-4f);
  EXPECT_NEAR(s->camera.position.y, 1.2f, 1e-6f);
  EXPECT_NEAR(s->camera.position.z, 3.5f, 1e-6f);
  EXPECT_LT(s->camera.lookAt.y, s->camera.position.y);  // tilted down
  EXPECT_EQ(s->settings.width, 512);
  EXPECT_EQ(s->settings.height, 341);
  // the point light at node 'lamp' (0, 1.5, 1) lights a point below it with I/d^2
  hf::LightSample ls;
  ASSERT_TRUE(s->lights[0]->sample(hf::Vec3(0, -0.5f, 1), hf::Vec2(0.5f, 0.5f), ls));
  EXPECT_NEAR(ls.weight, 3.0f / 4.0f, 1e-5f);
  EXPECT_NEAR(ls.wi.y, 1.0f, 1e-6f);
  // the spot points down (-Y in the world: node rotation -90 deg about X of glTF's -Z)
  ASSERT_TRUE(s->lights[1]->sample(hf::Vec3(0, 0, 0), hf::Vec2(0.5f, 0.5f), ls));
  EXPECT_NEAR(ls.weight, 8.0f / 6.25f, 1e-4f);
  EXPECT_FALSE(s->lights[1]->sample(hf::Vec3(2.5f, 2.4f, 0), hf::Vec2(0.5f, 0.5f), ls) && ls.weight > 0);
}

TEST(Gltf, EmissiveQuadIsAnAreaLight) {
  // the emissive quad is a light; with no punctual light the default environment is added too
  EXPECT_EQ(hf::loadGltfScene(data("emissive_quad.gltf"))->lights.size(), 2u);
  hf::GltfOptions noDefault;
  noDefault.defaultLight = false;
  auto s = hf::loadGltfScene(data("emissive_quad.gltf"), noDefault);
  ASSERT_EQ(s->lights.size(), 1u);
  EXPECT_EQ(s->lights[0]->typeName(), "area");
  int tied = 0;
  for (const auto& i : s->instances) tied += i.light == 0;
  EXPECT_EQ(tied, 1);
  ASSERT_NE(s->lights[0]->triangles(), nullptr);
  EXPECT_EQ(s->lights[0]->triangles()->size(), 2u);
  // emissive (1, .8, .6) x strength 4, a 1 x 1 one-sided quad facing down
  EXPECT_NEAR(s->lights[0]->power(), 4.0f * s->lights[0]->emission().average() * 1.0f * hf::kPi, 1e-3f);
  hf::Vec2 uv;
  float pdf = 0;
  EXPECT_GT(s->lights[0]->evalHit(hf::Vec3(0, 0, 0), hf::Vec3(0, 1, 0), hf::Vec3(0, 1.5f, 0), hf::Vec3(0, -1, 0), 0, &uv, &pdf), 0.0f);
}

TEST(Gltf, GlbWithEmbeddedBuffersImagesAlphaAndNormalMap) {
  auto d = hf::describeGltf(data("embedded.glb"));
  EXPECT_EQ(d.textures.size(), 3u);
  for (const auto& t : d.textures) {
    EXPECT_TRUE(t.file.empty());
    EXPECT_FALSE(t.bytes.empty());
  }
  auto s = hf::buildScene(std::move(d), ".");
  ASSERT_EQ(s->meshes.size(), 2u);
  EXPECT_EQ(s->meshes[0].tangents.size(), 24u);
  ASSERT_EQ(s->materials.size(), 2u);
  EXPECT_EQ(s->materials[0]->opacity(), nullptr);
  EXPECT_NE(s->materials[0]->normalPerturbation(), nullptr);  // the normal map
  const hf::OpacityMask* m = s->materials[1]->opacity();
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->mode, hf::OpacityMask::Mode::Cutoff);
  EXPECT_TRUE(m->blocks(hf::Vec2(0.5f, 0.5f), 0.5f));     // inside the disc
  EXPECT_FALSE(m->blocks(hf::Vec2(0.02f, 0.02f), 0.5f));  // corner: cut out
}

TEST(Gltf, AlphaCutOutHonouredByIntersectAndOcclusion) {
  auto s = hf::loadGltfScene(data("embedded.glb"));
  hf::Accel accel(*s);
  const hf::Instance* card = nullptr;
  for (const auto& i : s->instances)
    if (i.mesh == 1) card = &i;
  ASSERT_NE(card, nullptr);
  auto through = [&](hf::Vec3 local, bool& hitCard) {
    hf::Vec3 p = card->matrix.point(local);
    hf::Vec3 n = card->matrix.normal(hf::Vec3(0, 0, 1));
    hf::Ray r;
    r.o = p + n * 5.0f;
    r.d = -n;
    hf::SurfaceHit h;
    bool any = accel.intersect(r, h);
    hitCard = any && std::abs(h.t - 5.0f) < 1e-3f;
    hf::Ray sh = r;
    sh.tmax = 5.0f + 1e-3f;  // just past the card: only the card can block
    return accel.occluded(sh);
  };
  bool hitCard = false;
  EXPECT_TRUE(through(hf::Vec3(0, 0, 0.9f), hitCard));  // the disc's centre: opaque
  EXPECT_TRUE(hitCard);
  EXPECT_FALSE(through(hf::Vec3(0.57f, 0.57f, 0.9f), hitCard));  // the cut-out corner
  EXPECT_FALSE(hitCard);
}

TEST(Gltf, CamerasByIndexAndNameOrthographicRefused) {
  hf::GltfOptions o;
  auto s = hf::loadGltfScene(data("cameras.gltf"), o);
  EXPECT_NEAR(s->camera.position.z, 4.0f, 1e-6f);
  o.camera = "Persp";
  EXPECT_NEAR(hf::loadGltfScene(data("cameras.gltf"), o)->camera.fovY, 0.6f * 180 / hf::kPi, 1e-4f);
  o.camera = "PerspNode";
  EXPECT_NO_THROW(hf::loadGltfScene(data("cameras.gltf"), o));
  o.camera = "Nope";
  try {
    hf::loadGltfScene(data("cameras.gltf"), o);
    FAIL();
  } catch (const hf::Error& e) {
    EXPECT_NE(std::string(e.what()).find("'Persp'"), std::string::npos) << e.what();
  }
  o.camera.clear();
  o.cameraIndex = 1;
  try {
    hf::loadGltfScene(data("cameras.gltf"), o);
    FAIL();
  } catch (const hf::Error& e) {
    EXPECT_NE(std::string(e.what()).find("orthographic"), std::string::npos) << e.what();
  }
  o.cameraIndex = 2;
  EXPECT_THROW(hf::loadGltfScene(data("cameras.gltf"), o), hf::Error);
}

// Every integrator renders every test file to the same image within its noise: per channel, the
// image mean and each of 4x3 blocks (6x6 pixels) against spec32 at 256 spp (another seed). Measured
// worst deviations over the files: image mean 2.0 % (rgb on transmission.gltf, which multiplies RGB
// triples instead of spectra through the glass; 1.8 % for the others), blocks 13 % (hierarchy.gltf,
// the same for spec32 against itself: the noise of 16 spp in a block with a small bright part).
// Bounds 2.5x and 2x those: a missing texture, light or colour channel breaks them. Blocks darker
// than a quarter of the average block are tested only for staying dark.
TEST(Gltf, RendersInEveryIntegrator) {
  constexpr int W = 24, H = 18, B = 6;
  auto blockMeans = [&](const hf::Image& img, int c) {
    std::vector<double> m;
    for (int by = 0; by < H / B; ++by)
      for (int bx = 0; bx < W / B; ++bx) {
        double s = 0;
        for (int y = by * B; y < (by + 1) * B; ++y)
          for (int x = bx * B; x < (bx + 1) * B; ++x) s += img.at(x, y)[c];
        m.push_back(s / (B * B));
      }
    return m;
  };
  for (const auto& f : kFiles) {
    auto s = hf::loadGltfScene(data(f));
    const hf::Image ref = renderScene(*s, "spec32", W, H, 256, {}, 1001);
    ASSERT_TRUE(finiteImage(ref)) << f;
    for (const auto& integ : kIntegrators) {
      hf::Image img = renderScene(*s, integ, W, H, integ == "spectral" ? 64 : 16);
      ASSERT_TRUE(finiteImage(img)) << f << " " << integ;
      const double meanTol = 0.05, blockTol = 0.25;
      double worstMean = 0, worstBlock = 0;
      for (int c = 0; c < 3; ++c) {
        const double mr = meanChannel(ref, 0, 0, W, H), mi = meanChannel(img, 0, 0, W, H);
        ASSERT_GT(mr, 0.005) << f << ": the reference is black";
        const std::vector<double> br = blockMeans(ref, c), bi = blockMeans(img, c);
        double cr = 0, ci = 0;
        for (size_t k = 0; k < br.size(); ++k) cr += br[k], ci += bi[k];
        worstMean = std::max(worstMean, std::abs(ci / cr - 1));
        for (size_t k = 0; k < br.size(); ++k)
          if (br[k] >= 0.25 * cr / br.size()) worstBlock = std::max(worstBlock, std::abs(bi[k] / br[k] - 1));
        EXPECT_NEAR(ci / cr, 1.0, meanTol) << f << " " << integ << " channel " << c << " (image mean " << mi << " vs "
                                           << mr << ")";
        for (size_t k = 0; k < br.size(); ++k) {
          if (br[k] < 0.25 * cr / br.size()) {
            EXPECT_LT(bi[k], 0.5 * cr / br.size() + 1e-4) << f << " " << integ << " block " << k << " channel " << c;
            continue;
          }
          EXPECT_NEAR(bi[k] / br[k], 1.0, blockTol) << f << " " << integ << " block " << k << " channel " << c;
        }
      }
      std::printf("[ measured ] %-22s %-9s largest deviation: image mean %.4f, block %.4f\n", f.c_str(), integ.c_str(),
                  worstMean, worstBlock);
    }
  }
}

// White furnace from a glTF file: a white dielectric gltf sphere (base colour 1, metallic 0,
// roughness 0.5) under the default environment (uniform radiance 1). It can only lose energy
// (single-scattering GGX) or, at grazing angles where glTF's Schlick mix is not exactly
// conserving, gain very little: every integrator sees 0.85..1.01 at the centre, 0.85..1.02 over
// the sphere and the environment's 1 around it.
TEST(Gltf, FurnaceOfTheGltfMaterialFromAGltfFile) {
  auto s = hf::loadGltfScene(data("furnace_sphere.gltf"));
  for (const auto& integ : kIntegrators) {
    hf::Image img = renderScene(*s, integ, 32, 32, 64);
    ASSERT_TRUE(finiteImage(img));
    double centre = meanChannel(img, 12, 12, 20, 20), corner = meanChannel(img, 0, 0, 3, 3);
    const double sphere = sphereMean(img);
    EXPECT_GT(centre, 0.85) << integ;
    EXPECT_LT(centre, 1.01) << integ;
    EXPECT_GT(sphere, 0.85) << integ;
    EXPECT_LT(sphere, 1.02) << integ;
    // the environment seen directly: exactly 1 in RGB; in the wavelength domains the white (a
    // D65-shaped spectrum) seen through a few wavelengths per sample has colour noise
    EXPECT_NEAR(corner, 1.0, integ == "rgb" ? 1e-4 : 0.03) << integ;
  }
}

// The same for a clear glass sphere (KHR_materials_transmission 1, ior 1.5, white): reflection
// plus refraction in and out conserve the environment's radiance up to the energy that the depth
// limit cuts off inside the sphere.
TEST(Gltf, FurnaceOfTransmissionFromAGltfFile) {
  auto s = hf::loadGltfScene(data("furnace_glass.gltf"));
  s->settings.traceDepth = 12;
  for (const auto& integ : kIntegrators) {
    hf::Image img = renderScene(*s, integ, 32, 32, 64, {{"max_depth", "12"}});
    ASSERT_TRUE(finiteImage(img));
    const double sphere = sphereMean(img);
    EXPECT_GT(sphere, 0.9) << integ;
    EXPECT_LT(sphere, 1.03) << integ;
  }
}

// Direct glTF render == render of `convert`'s Hydra XML, bit for bit, in two integrators.
TEST(Gltf, ConvertedHydraSceneRendersBitIdentical) {
  const fs::path dir = fs::temp_directory_path() / ("hf_test_gltf_convert_" + std::to_string(getpid()));
  for (const auto& f : kFiles) {
    fs::remove_all(dir);
    hf::SceneDescription d = hf::describeGltf(data(f));
    const std::string xml = hf::writeHydraScene(d, dir.string());
    auto direct = hf::buildScene(std::move(d), ".");
    auto hydra = hf::loadHydraScene(xml);
    ASSERT_EQ(direct->materials.size(), hydra->materials.size()) << f;
    ASSERT_EQ(direct->lights.size(), hydra->lights.size()) << f;
    ASSERT_EQ(direct->instances.size(), hydra->instances.size()) << f;
    EXPECT_EQ(direct->settings.width, hydra->settings.width);
    EXPECT_EQ(direct->settings.height, hydra->settings.height);
    for (const std::string integ : {"spectral", "fourier"}) {
      hf::Image a = renderScene(*direct, integ, 20, 15, 3), b = renderScene(*hydra, integ, 20, 15, 3);
      ASSERT_EQ(a.data.size(), b.data.size());
      size_t diff = 0;
      for (size_t i = 0; i < a.data.size(); ++i) diff += a.data[i] != b.data[i];
      EXPECT_EQ(diff, 0u) << f << " " << integ << ": " << diff << " of " << a.data.size() << " values differ";
    }
  }
  fs::remove_all(dir);
}

// Every property is accounted for: a misspelt one is a warning naming where it is and the nearest
// glTF 2.0 name (an error under --strict); the project's glTF files have none.
TEST(Gltf, UnknownPropertiesWarnWithTheNearestName) {
  for (const auto& f : kFiles) {
    const hf::SceneDescription d = hf::describeGltf(data(f));
    for (const auto& w : d.warnings) EXPECT_EQ(w.message.find("unknown property"), std::string::npos) << f << ": " << w.message;
  }
  std::ifstream in(data("textured_box.gltf"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const fs::path dir = fs::temp_directory_path() / ("hf_test_gltf_typo_" + std::to_string(getpid()));
  fs::create_directories(dir);
  for (const auto& e : fs::directory_iterator(fs::path(data("textured_box.gltf")).parent_path()))
    if (e.is_regular_file() && e.path().extension() != ".gltf") fs::copy_file(e.path(), dir / e.path().filename(), fs::copy_options::overwrite_existing);
  auto withTypo = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    t.replace(at, from.size(), to);
    std::ofstream(dir / "typo.gltf") << t;
    return (dir / "typo.gltf").string();
  };
  // One warning holding both parts.
  auto warns = [](const hf::SceneDescription& d, const std::string& what, const std::string& hint) {
    for (const auto& w : d.warnings)
      if (w.message.find(what) != std::string::npos && w.message.find(hint) != std::string::npos) return true;
    return false;
  };
  EXPECT_TRUE(warns(hf::describeGltf(withTypo("\"baseColorTexture\"", "\"baseColorTextur\"")),
                    "unknown property 'baseColorTextur' in materials[0].pbrMetallicRoughness",
                    "did you mean 'baseColorTexture'?"));
  hf::GltfOptions strict;
  strict.strict = true;
  EXPECT_THROW(hf::describeGltf((dir / "typo.gltf").string(), strict), hf::Error);
  EXPECT_TRUE(warns(hf::describeGltf(withTypo("\"asset\"", "\"scen\":0,\"asset\"")),
                    "unknown property 'scen' in the glTF root", "did you mean 'scene'?"));
  fs::remove_all(dir);
}

TEST(Gltf, MalformedFilesAreLocatedErrors) {
  auto has = [](const std::string& msg, std::initializer_list<const char*> parts) {
    for (const char* p : parts)
      if (msg.find(p) == std::string::npos) return ::testing::AssertionFailure() << "'" << p << "' not in: " << msg;
    return ::testing::AssertionSuccess();
  };
  EXPECT_TRUE(has(loadError("malformed/missing_buffer.gltf"), {"missing_buffer.gltf", "missing_buffer.bin"}));
  EXPECT_TRUE(has(loadError("malformed/accessor_out_of_range.gltf"), {"accessor 0", "POSITION", "byte offset", "bufferView 0"}));
  EXPECT_TRUE(has(loadError("malformed/bad_index.gltf"), {"accessor 1", "index 7", "element 1", "byte offset", "3 vertices"}));
  EXPECT_TRUE(has(loadError("malformed/nan_position.gltf"), {"accessor 0", "element 1", "byte offset 12", "not a finite position"}));
  EXPECT_TRUE(has(loadError("malformed/required_extension.gltf"), {"required extension", "KHR_draco_mesh_compression", "EXT_made_up"}));
  // A Draco-compressed file (accessors without a bufferView) fails tinygltf's own checks before the
  // extension list is read: the message still names the required extension, .gltf and .glb alike.
  for (const char* f : {"malformed/draco_required.gltf", "malformed/draco_required.glb"}) {
    const std::string e = loadError(f);
    EXPECT_TRUE(has(e, {"required extension", "KHR_draco_mesh_compression", "supported:"})) << f << ": " << e;
    EXPECT_EQ(e.find("invalid bufferView"), std::string::npos) << f << ": " << e;
  }
  EXPECT_TRUE(has(loadError("malformed/missing_node.gltf"), {"node 5 does not exist"}));
  EXPECT_TRUE(has(loadError("malformed/node_cycle.gltf"), {"node 0", "cycle"}));
  EXPECT_TRUE(has(loadError("malformed/bad_buffer_index.gltf"), {"bufferView 0", "buffer 3", "does not exist"}));
  EXPECT_TRUE(has(loadError("malformed/not_json.gltf"), {"not_json.gltf", "cannot load glTF"}));
  EXPECT_TRUE(has(loadError("malformed/image_view_out_of_range.gltf"), {"image 0", "bufferView 2", "exceeds buffer 0"}));
  EXPECT_TRUE(has(loadError("malformed/does_not_exist.gltf"), {"does_not_exist.gltf"}));
  // optional extensions: a warning (an error with strict)
  auto d = hf::describeGltf(data("malformed/optional_extension.gltf"));
  ASSERT_FALSE(d.warnings.empty());
  EXPECT_NE(d.warnings[0].message.find("EXT_optional_thing"), std::string::npos);
  EXPECT_NE(d.warnings[0].str().find("optional_extension.gltf: warning: "), std::string::npos) << d.warnings[0].str();
  hf::GltfOptions strict;
  strict.strict = true;
  EXPECT_THROW(hf::describeGltf(data("malformed/optional_extension.gltf"), strict), hf::Error);
}
