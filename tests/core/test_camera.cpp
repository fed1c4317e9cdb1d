// Camera ray generation (hydra_core/geometry/camera.h): pinhole, thin-lens depth of field (analytic focus and
// blur), HydraCore2's tilt correction (vertical lines stay vertical), and the loader's camera
// elements (two_matrices, tilt shift warning, unknown elements).
#include <gtest/gtest.h>

#include <cmath>

#include "hydra_core/geometry/camera.h"
#include "scene_io/hydra/hydra_loader.h"
#include "scene_io/hydra/vsgf.h"
#include "test_loader_util.h"

namespace hf {
namespace {

Camera lookingDownZ() {
  Camera c;
  c.position = {0, 0, 0};
  c.lookAt = {0, 0, -4};
  c.up = {0, 1, 0};
  c.fovY = 60;
  c.focalDistance = 4;
  return c;
}

// Point where ray r crosses the plane z = zPlane.
Vec3 atZ(const Ray& r, float zPlane) { return r.o + r.d * ((zPlane - r.o.z) / r.d.z); }

TEST(Camera, PinholeCentreAndCorners) {
  Camera c = lookingDownZ();
  PerspectiveCamera cam(c, 40, 20);
  Ray r = cam.generate(20, 10, {0.3f, 0.7f});
  EXPECT_NEAR(r.d.z, -1.0f, 1e-6f);
  // top-left corner: (-tan(30°)·2, +tan(30°), -1) normalised (aspect 2, raster y down)
  Ray tl = cam.generate(0, 0, {0, 0});
  const float t = std::tan(30.0f * kPi / 180.0f);
  Vec3 want = normalize(Vec3(-2 * t, t, -1));
  EXPECT_NEAR(length(tl.d - want), 0.0f, 1e-6f);
}

TEST(Camera, ThinLensFocusesOnTheFocalPlaneAndBlursElsewhere) {
  Camera c = lookingDownZ();
  c.lensRadius = 0.1f;
  PerspectiveCamera cam(c, 32, 32);
  const float px = 9.5f, py = 21.25f;
  Camera pin = c;
  pin.lensRadius = 0;
  const Ray chief = PerspectiveCamera(pin, 32, 32).generate(px, py, {0, 0});
  const Vec3 focus = atZ(chief, -4);
  float maxSpread = 0;
  for (int i = 0; i < 64; ++i) {
    Vec2 u{(i % 8 + 0.5f) / 8, (i / 8 + 0.5f) / 8};
    Ray r = cam.generate(px, py, u);
    // origin on the lens disk (z = 0 plane, radius 0.1)
    EXPECT_NEAR(r.o.z, 0.0f, 1e-6f);
    EXPECT_LE(std::hypot(r.o.x, r.o.y), 0.1f + 1e-6f);
    // every lens position passes through the same point of the focal plane
    EXPECT_NEAR(length(atZ(r, -4) - focus), 0.0f, 1e-5f);
    // at depth 8 the rays spread over a disk of radius lensRadius · |1 − 8/4| around the chief ray
    Vec3 q = atZ(r, -8), q0 = atZ(chief, -8);
    float d = std::hypot(q.x - q0.x, q.y - q0.y);
    EXPECT_LE(d, 0.1f * 1.0f + 1e-5f);
    maxSpread = std::max(maxSpread, d);
  }
  EXPECT_GT(maxSpread, 0.08f);  // the outer lens samples reach near the blur radius
}

TEST(Camera, TiltCorrectionKeepsVerticalLinesVertical) {
  // A camera pitched up by θ: without correction the rays of one image column do not lie in a
  // vertical plane (verticals converge); with tiltRotY = θ (HydraCore2's convention, radians) they do.
  const float theta = 0.15f;
  Camera c;
  c.position = {0, 0, 0};
  c.lookAt = {0, std::sin(theta), -std::cos(theta)};
  c.up = {0, std::cos(theta), std::sin(theta)};
  c.fovY = 50;
  auto verticality = [&](const Camera& cc) {
    PerspectiveCamera cam(cc, 64, 48);
    Vec3 a = cam.generate(5.5f, 3.0f, {0, 0}).d, b = cam.generate(5.5f, 44.0f, {0, 0}).d;
    // the plane through the camera containing both rays contains world up iff n·up = 0
    return std::abs(dot(normalize(cross(a, b)), Vec3(0, 1, 0)));
  };
  EXPECT_GT(verticality(c), 0.02f);
  Camera t = c;
  t.tiltRotY = theta;
  EXPECT_LT(verticality(t), 1e-5f);
  // The centre ray is unchanged by the tilt.
  Ray r0 = PerspectiveCamera(c, 64, 48).generate(32, 24, {0, 0}), r1 = PerspectiveCamera(t, 64, 48).generate(32, 24, {0, 0});
  EXPECT_NEAR(length(r0.d - r1.d), 0.0f, 1e-6f);
  // tiltRotX rotates about the up axis: for a camera yawed by θ, world lines along x (which a
  // yawed pinhole sees converging) map to image rows: a row's rays lie in a plane containing x.
  Camera y;
  y.position = {0, 0, 0};
  y.lookAt = {std::sin(theta), 0, -std::cos(theta)};
  y.up = {0, 1, 0};
  y.fovY = 50;
  auto horizontality = [&](const Camera& cc) {
    PerspectiveCamera cam(cc, 64, 48);
    Vec3 a = cam.generate(2.0f, 6.5f, {0, 0}).d, b = cam.generate(60.0f, 6.5f, {0, 0}).d;
    return std::abs(dot(normalize(cross(a, b)), Vec3(1, 0, 0)));
  };
  EXPECT_GT(horizontality(y), 0.02f);
  y.tiltRotX = -theta;
  EXPECT_LT(horizontality(y), 1e-5f);
}

TEST(Camera, LoaderReadsDofTiltTwoMatricesAndWarns) {
  test::Vfs vfs;
  vfs.files["vfs/quad.vsgf"] = writeVsgf(test::quadMesh());
  auto scene = [](const std::string& cam) {
    return std::string(R"(<materials_lib><material id="0" name="m" type="diffuse"><reflectance val="0.5"/></material></materials_lib>
<geometry_lib><mesh id="0" name="q" type="vsgf" loc="quad.vsgf"/></geometry_lib>
<cam_lib>)") + cam + R"(</cam_lib>
<scenes><scene id="0"><instance id="0" mesh_id="0" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"/></scene></scenes>)";
  };
  auto s = vfs.load(scene(R"(<camera id="0" type="uvn"><fov>40</fov><position>0 1 5</position><look_at>0 1 1</look_at><up>0 1 0</up>
    <enable_dof>1</enable_dof><dof_lens_radius>0.04</dof_lens_radius><tiltRotX>0</tiltRotX><tiltRotY>0.148</tiltRotY>
    <tiltShiftX>0</tiltShiftX><tiltShiftY>0</tiltShiftY></camera>)"));
  EXPECT_TRUE(s->warnings.empty());
  EXPECT_FLOAT_EQ(s->camera.lensRadius, 0.04f);
  EXPECT_FLOAT_EQ(s->camera.focalDistance, 4.0f);
  EXPECT_FLOAT_EQ(s->camera.tiltRotY, 0.148f);
  // enable_dof 0: no lens whatever the radius
  s = vfs.load(scene(R"(<camera id="0"><position>0 1 5</position><look_at>0 1 1</look_at><enable_dof>0</enable_dof>
    <dof_lens_radius>0.04</dof_lens_radius></camera>)"));
  EXPECT_EQ(s->camera.lensRadius, 0.0f);
  // two_matrices: the world-view of a camera at (0, 1, 5) looking down −z, fov from mProj[1][1]
  const float f = 1.0f / std::tan(20.0f * kPi / 180.0f);
  s = vfs.load(scene("<camera id=\"0\" type=\"two_matrices\"><mWorldView>1 0 0 0  0 1 0 -1  0 0 1 -5  0 0 0 1</mWorldView>"
                     "<mProj>1 0 0 0  0 " + std::to_string(f) + " 0 0  0 0 -1 -0.02  0 0 -1 0</mProj></camera>"));
  EXPECT_NEAR(s->camera.position.y, 1.0f, 1e-6f);
  EXPECT_NEAR(s->camera.position.z, 5.0f, 1e-6f);
  EXPECT_NEAR(s->camera.lookAt.z, 4.0f, 1e-6f);
  EXPECT_NEAR(s->camera.fovY, 40.0f, 1e-3f);
  // A sensor shift and an unknown element: warnings naming their lines.
  std::string xml = scene(R"(<camera id="0"><position>0 1 5</position><look_at>0 1 1</look_at>
    <tiltShiftY>0.2</tiltShiftY>
    <lens_flare>1</lens_flare></camera>)");
  s = vfs.load(xml);
  ASSERT_EQ(s->warnings.size(), 2u);
  EXPECT_NE(s->warnings[0].message.find("tiltShiftY"), std::string::npos);
  EXPECT_EQ(s->warnings[0].loc.line, 4);
  EXPECT_NE(s->warnings[1].message.find("lens_flare"), std::string::npos);
  LoadOptions strict = vfs.options();
  strict.strict = true;
  EXPECT_THROW(loadHydraScene("vfs/scene.xml", strict), Error);
  // Broken values stay errors.
  EXPECT_NE(vfs.error(scene(R"(<camera id="0"><position>0 1</position></camera>)")).find("must be 3 numbers"), std::string::npos);
  EXPECT_NE(vfs.error(scene(R"(<camera id="0" type="fisheye"/>)")).find("uvn or two_matrices"), std::string::npos);
}

}  // namespace
}  // namespace hf
