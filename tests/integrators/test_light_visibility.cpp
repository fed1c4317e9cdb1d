// visible="0" on a light: camera rays, and rays continuing a purely specular chain from the
// camera, do not see it (HydraCore2's "eye ray" rule); it still illuminates everything, with the
// same estimator (the image of what it lights is bit-identical to the visible case).
#include <gtest/gtest.h>

#include "tests/core/test_loader_util.h"
#include "tests/integrators/render_util.h"

using namespace hf;
using namespace hf::test;

namespace {

Image render(test::Vfs& vfs, const std::string& xml, const std::string& integ, int spp = 16) {
  auto scene = vfs.load(xml);
  return test::renderLoaded(*scene, integ, {}, 24, 24, spp, 4).image;
}

double maxY(const Image& img, int y0, int y1) {
  double m = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < img.width; ++x) {
      const float* c = img.at(x, y);
      m = std::max(m, double(luminance(Vec3(c[0], c[1], c[2]))));
    }
  return m;
}
bool rowsEqual(const Image& a, const Image& b, int y0, int y1) {
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < a.width; ++x)
      for (int c = 0; c < 3; ++c)
        if (a.at(x, y)[c] != b.at(x, y)[c]) return false;
  return true;
}

// A floor (diffuse, or a mirror; 200 x 200) at y = 0 and a 2 x 2 light at (0, 3, -4) turned by
// 45° to face the camera and the floor. The camera at (0, 1, 4) sees the light in the upper half
// of the image, its mirror image and the floor in the lower half.
const std::string kLightMatrix = "1 0 0 0 0 0.70710678 0.70710678 3 0 -0.70710678 0.70710678 -4 0 0 0 1";
std::string scene(const std::string& floorMaterial, const std::string& light, const std::string& extraInstances = "") {
  return R"(<materials_lib>)" + floorMaterial + R"(
  <material id="1" name="lamp" type="hydra_material"><emission><color val="1 1 1"/></emission></material></materials_lib>
<geometry_lib><mesh id="0" name="floor" type="vsgf" loc="floor.vsgf"/><mesh id="1" name="lampmesh" type="vsgf" loc="lamp.vsgf"/></geometry_lib>
<lights_lib>)" + light + R"(</lights_lib>
<cam_lib><camera id="0" name="c" type="uvn"><fov>60</fov><position>0 1 4</position><look_at>0 0.9 0</look_at><up>0 1 0</up></camera></cam_lib>
<render_lib><render_settings type="HydraModern" id="0"><width>24</width><height>24</height><trace_depth>4</trace_depth><diff_trace_depth>4</diff_trace_depth><maxRaysPerPixel>16</maxRaysPerPixel></render_settings></render_lib>
<scenes><scene id="0"><instance id="0" mesh_id="0" matrix="100 0 0 0 0 1 0 0 0 0 100 0 0 0 0 1"/>)" + extraInstances + R"(
<instance_light id="0" light_id="0" matrix=")" + kLightMatrix + R"("/></scene></scenes>)";
}
const std::string kDiffuseFloor =
    R"(<material id="0" name="floor" type="diffuse"><reflectance val="0.5"/></material>)";
const std::string kMirrorFloor =
    R"(<material id="0" name="floor" type="rough_conductor"><alpha val="0.0001"/><eta val="0.2"/><k val="4"/></material>)";
std::string rectLight(int visible) {
  return R"(<light id="0" name="L" type="area" shape="rect" distribution="diffuse" visible=")" + std::to_string(visible) +
         R"("><size half_length="1" half_width="1"/><intensity><color val="1 1 1"/><multiplier val="5"/></intensity></light>)";
}

struct Visibility : ::testing::Test {
  test::Vfs vfs;
  void SetUp() override {
    Mesh floor = test::quadMesh();
    for (auto& n : floor.normals) n = Vec3(0, 1, 0);
    vfs.files["vfs/floor.vsgf"] = writeVsgf(floor);
    vfs.files["vfs/lamp.vsgf"] = writeVsgf(test::quadMesh(1, 1));  // material "lamp", normals −Y
  }
};

}  // namespace

// Camera rays pass through the invisible rect (they escape to black behind it); the floor it
// lights is bit-identical.
TEST_F(Visibility, InvisibleRectLightIsNotSeenButLights) {
  for (const char* integ : {"rgb", "spectral", "fourier"}) {
    Image vis = render(vfs, scene(kDiffuseFloor, rectLight(1)), integ);
    Image inv = render(vfs, scene(kDiffuseFloor, rectLight(0)), integ);
    EXPECT_GT(maxY(vis, 0, 12), 4.5) << integ << ": the visible light is seen (radiance 5)";
    EXPECT_LT(maxY(inv, 0, 12), 1.0) << integ << ": the invisible light is not";
    EXPECT_GT(maxY(inv, 12, 24), 0.05) << integ << ": the floor is lit";
    EXPECT_TRUE(rowsEqual(vis, inv, 12, 24)) << integ << ": the floor's image does not depend on visible";
  }
}

// Through a perfect mirror (a purely specular chain from the camera) the invisible light is not
// seen either.
TEST_F(Visibility, InvisibleLightIsNotSeenInAMirror) {
  Image vis = render(vfs, scene(kMirrorFloor, rectLight(1)), "spectral");
  Image inv = render(vfs, scene(kMirrorFloor, rectLight(0)), "spectral");
  EXPECT_GT(maxY(vis, 12, 24), 2.0) << "the mirror image of the visible light";
  EXPECT_LT(maxY(inv, 12, 24), 0.05) << "no mirror image of the invisible light";
}

// A mesh instance tied to the light (its visible mesh) with visible="0".
TEST_F(Visibility, InvisibleLightMeshIsNotSeen) {
  const std::string mesh =
      R"(<instance id="1" mesh_id="1" light_id="0" linst_id="0" matrix=")" + kLightMatrix + R"("/>)";
  for (const char* integ : {"rgb", "spec32"}) {
    Image vis = render(vfs, scene(kDiffuseFloor, rectLight(1), mesh), integ);
    Image inv = render(vfs, scene(kDiffuseFloor, rectLight(0), mesh), integ);
    EXPECT_GT(maxY(vis, 0, 12), 4.5) << integ;
    EXPECT_LT(maxY(inv, 0, 12), 1.0) << integ;
    EXPECT_TRUE(rowsEqual(vis, inv, 12, 24)) << integ;
  }
}

// An invisible sky: black to the camera and in the mirror, the same light on a diffuse floor.
TEST_F(Visibility, InvisibleSky) {
  auto sky = [](int v) {
    return R"(<light id="0" name="sky" type="sky" shape="point" distribution="uniform" visible=")" + std::to_string(v) +
           R"("><intensity><color val="1 1 1"/><multiplier val="1"/></intensity></light>)";
  };
  for (const char* integ : {"rgb", "spectral"}) {
    Image vis = render(vfs, scene(kDiffuseFloor, sky(1)), integ);
    Image inv = render(vfs, scene(kDiffuseFloor, sky(0)), integ);
    EXPECT_GT(maxY(vis, 0, 6), 0.9) << integ << ": the sky above the horizon";
    EXPECT_EQ(maxY(inv, 0, 6), 0.0) << integ;
    EXPECT_TRUE(rowsEqual(vis, inv, 12, 24)) << integ;
    Image mvis = render(vfs, scene(kMirrorFloor, sky(1)), integ);
    Image minv = render(vfs, scene(kMirrorFloor, sky(0)), integ);
    EXPECT_GT(maxY(mvis, 12, 24), 0.5) << integ;
    EXPECT_EQ(maxY(minv, 12, 24), 0.0) << integ;
  }
}
