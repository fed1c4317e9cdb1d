// The minimal Hydra scene of the loader tests (test_loader.cpp, test_loader_errors.cpp), whose
// pieces a test replaces, on a virtual file system holding its quad mesh; it uses the test-only
// material "loader_test_mat" that test_loader.cpp registers.
#pragma once
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "hydra_core/shading/material.h"
#include "scene_io/hydra/vsgf.h"
#include "test_loader_util.h"

namespace hf {

// A test-only material (registered by test_loader.cpp): reads a spectral "reflectance", optional "alpha" and an optional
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
inline int lineOf(const std::string& text, const std::string& needle) {
  size_t p = text.find(needle);
  EXPECT_NE(p, std::string::npos) << needle;
  return 1 + int(std::count(text.begin(), text.begin() + p, '\n'));
}

}  // namespace hf
