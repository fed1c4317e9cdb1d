// Generated scenes of the legacy-material tests (test_legacy_scenes.cpp,
// test_legacy_scenes_maps.cpp): meshes, a Hydra scene writer with hydra_material elements, renders
// and image statistics.
#pragma once
#include <gtest/gtest.h>
#include <cmath>
#include <cstring>
#include <functional>
#include <iostream>
#include <map>
#include "scene_io/hydra/hydra_loader.h"
#include "hydra_core/film/image_metrics.h"
#include "hydra_core/render/integrator.h"
#include "hydra_core/shading/opacity.h"
#include "hydra_core/render/scene.h"
#include "hydra_core/shading/shading_normal.h"
#include "hydra_fourier/projection.h"
#include "materials/coefficient_material.h"
#include "tests/core/test_loader_util.h"
#include "tests/integrators/render_util.h"
#include "tests/materials/bsdf_test_util.h"

namespace hf {

// ---------------------------------------------------------------------------------------------
// Generated geometry.

inline Mesh sphereMesh(float r, int nTheta = 48, int nPhi = 96) {
  Mesh m;
  for (int i = 0; i <= nTheta; ++i)
    for (int j = 0; j <= nPhi; ++j) {
      const float th = kPi * float(i) / float(nTheta), ph = 2 * kPi * float(j) / float(nPhi);
      Vec3 n(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
      m.positions.push_back(n * r);
      m.normals.push_back(n);
      m.texcoords.push_back(Vec2(float(j) / nPhi, float(i) / nTheta));
    }
  auto id = [&](int i, int j) { return uint32_t(i * (nPhi + 1) + j); };
  for (int i = 0; i < nTheta; ++i)
    for (int j = 0; j < nPhi; ++j) {
      m.indices.insert(m.indices.end(), {id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.indices.insert(m.indices.end(), {id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  m.materialIds.assign(m.indices.size() / 3, 0);
  return m;
}

// An axis-aligned box [lo, hi] with outward normals (flat faces), material 0.
inline Mesh boxMesh(Vec3 lo, Vec3 hi) {
  Mesh m;
  auto face = [&](Vec3 n, Vec3 a, Vec3 b, Vec3 c, Vec3 d) {  // a b c d counter-clockwise seen from outside
    uint32_t k = uint32_t(m.positions.size());
    for (Vec3 p : {a, b, c, d}) {
      m.positions.push_back(p);
      m.normals.push_back(n);
    }
    m.texcoords.insert(m.texcoords.end(), {Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1)});
    m.indices.insert(m.indices.end(), {k, k + 1, k + 2, k, k + 2, k + 3});
  };
  const float x0 = lo.x, y0 = lo.y, z0 = lo.z, x1 = hi.x, y1 = hi.y, z1 = hi.z;
  face({0, 0, 1}, {x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1});
  face({0, 0, -1}, {x1, y0, z0}, {x0, y0, z0}, {x0, y1, z0}, {x1, y1, z0});
  face({1, 0, 0}, {x1, y0, z1}, {x1, y0, z0}, {x1, y1, z0}, {x1, y1, z1});
  face({-1, 0, 0}, {x0, y0, z0}, {x0, y0, z1}, {x0, y1, z1}, {x0, y1, z0});
  face({0, 1, 0}, {x0, y1, z1}, {x1, y1, z1}, {x1, y1, z0}, {x0, y1, z0});
  face({0, -1, 0}, {x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1});
  m.materialIds.assign(m.indices.size() / 3, 0);
  return m;
}

// A quad [x0,x1] x [y0,y1] in the plane z, facing +z, uv (0,0) at (x0,y0) .. (1,1) at (x1,y1).
inline Mesh quadXY(float x0, float y0, float x1, float y1, float z) {
  Mesh m;
  m.positions = {{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}};
  m.normals.assign(4, Vec3(0, 0, 1));
  m.texcoords = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m.indices = {0, 1, 2, 0, 2, 3};
  m.materialIds = {0, 0};
  return m;
}

// A .image4ub file: w x h RGBA8 texels, row 0 first.
inline std::string image4ub(int w, int h, const std::vector<uint8_t>& rgba) {
  std::string s(8 + rgba.size(), '\0');
  int32_t wh[2] = {w, h};
  std::memcpy(&s[0], wh, 8);
  std::memcpy(&s[8], rgba.data(), rgba.size());
  return s;
}
// 16 x 1: the left half grey a, the right half grey b (bilinear lookups inside u in [1/32, 15/32]
// and [17/32, 31/32] see one value).
inline std::string twoTexels(uint8_t a, uint8_t b) {
  std::vector<uint8_t> t;
  for (int x = 0; x < 16; ++x)
    for (int c = 0; c < 4; ++c) t.push_back(c == 3 ? 255 : (x < 8 ? a : b));
  return image4ub(16, 1, t);
}

// ---------------------------------------------------------------------------------------------
// A generated scene: objects (mesh + material XML each), optional sky, camera on +z.

struct Object {
  Mesh mesh;
  std::string material;  // <material id="K" ...> with K = the object's index
};

struct GenScene {
  std::vector<Object> objects;
  std::string textures;   // <texture> entries
  std::string extraLights;
  float sky = 1.0f;       // uniform sky radiance (0: none)
  float fov = 45.0f, camZ = 4.0f;
  int depth = 12;
  test::Vfs vfs;

  std::string xml() {
    std::string mats, geo, inst;
    for (size_t i = 0; i < objects.size(); ++i) {
      const std::string k = std::to_string(i);
      vfs.files["vfs/m" + k + ".vsgf"] = writeVsgf(objects[i].mesh);
      mats += objects[i].material + "\n";
      geo += "<mesh id=\"" + k + "\" name=\"m" + k + "\" type=\"vsgf\" loc=\"m" + k + ".vsgf\"/>\n";
      inst += "<instance id=\"" + k + "\" mesh_id=\"" + k + "\" rmap_id=\"" + k +
              "\" matrix=\"1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\"/>\n";
    }
    std::string remaps = "<remap_lists>";
    for (size_t i = 0; i < objects.size(); ++i)
      remaps += "<remap_list id=\"" + std::to_string(i) + "\" size=\"2\" val=\"0 " + std::to_string(i) + "\"/>";
    remaps += "</remap_lists>\n";
    std::string lights = "<lights_lib>\n";
    if (sky > 0)
      lights += "<light id=\"0\" name=\"sky\" type=\"sky\" shape=\"point\" distribution=\"uniform\" visible=\"1\">"
                "<intensity><color val=\"1 1 1\"><spectrum id=\"0\" type=\"ref\"/></color><multiplier val=\"" +
                std::to_string(sky) + "\"/></intensity></light>\n";
    lights += extraLights + "</lights_lib>\n";
    std::string s = "<?xml version=\"1.0\"?>\n<textures_lib>\n" + textures +
                    "</textures_lib>\n<spectra_lib><spectrum id=\"0\" name=\"flat\" value=\"360 1 830 1\"/></spectra_lib>\n"
                    "<materials_lib>\n" + mats + "</materials_lib>\n<geometry_lib>\n" + geo + "</geometry_lib>\n" + lights +
                    "<cam_lib><camera id=\"0\" name=\"c\" type=\"uvn\"><fov>" + std::to_string(fov) +
                    "</fov><nearClipPlane>0.01</nearClipPlane><farClipPlane>100</farClipPlane><position>0 0 " +
                    std::to_string(camZ) + "</position><look_at>0 0 0</look_at><up>0 1 0</up></camera></cam_lib>\n"
                    "<render_lib><render_settings type=\"HydraModern\" id=\"0\"><width>24</width><height>24</height>"
                    "<trace_depth>" + std::to_string(depth) + "</trace_depth><diff_trace_depth>" + std::to_string(depth) +
                    "</diff_trace_depth><maxRaysPerPixel>16</maxRaysPerPixel>" + extraSettings + "</render_settings></render_lib>\n"
                    "<scenes><scene id=\"0\" name=\"s\">" + remaps + inst;
    if (sky > 0) s += "<instance_light id=\"0\" light_id=\"0\" matrix=\"1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\"/>";
    s += extraInstances + "</scene></scenes>\n";
    return s;
  }
  std::string extraInstances;
  std::string extraSettings;  // more <render_settings> children

  std::unique_ptr<Scene> load(bool strict = false) {
    const std::string x = xml();
    vfs.files["vfs/scene.xml"] = x;
    LoadOptions o = vfs.options();
    o.strict = strict;
    return loadHydraScene("vfs/scene.xml", o);
  }
};

inline const char* kIntegrators[] = {"spectral", "spec32", "fourier"};

inline Image render(Scene& scene, const std::string& integrator, int spp, uint64_t seed = 7, int size = 24) {
  std::map<std::string, std::string> params;
  if (integrator == "fourier") params["coefficients"] = "12";
  Image img = test::renderLoaded(scene, integrator, params, size, size, spp, seed).image;
  for (float v : img.data) EXPECT_TRUE(std::isfinite(v));
  return img;
}

inline float lum(const Image& img, int x0, int y0, int x1, int y1) {
  double s = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const float* p = img.at(x, y);
      s += 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
    }
  return float(s / (double(x1 - x0) * (y1 - y0)));
}
// Centre 8x8 (inside the r = 1 sphere's silhouette, r ≈ 7.7 px) over the pixels outside r = 10 px.
inline float centreOverSky(const Image& img) {
  double k = 0;
  int kc = 0;
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 24; ++x) {
      if ((x - 11.5) * (x - 11.5) + (y - 11.5) * (y - 11.5) < 100.0) continue;
      const float* p = img.at(x, y);
      k += 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
      ++kc;
    }
  return float(lum(img, 8, 8, 16, 16) / (k / kc));
}

inline std::string mat(const std::string& body, const std::string& extraAttr = "") {
  return "<material id=\"@\" name=\"x\" type=\"hydra_material\"" + extraAttr + ">" + body + "</material>";
}
// Replaces the id placeholder by k.
inline std::string withId(std::string m, int k) {
  size_t p = m.find("id=\"@\"");
  if (p != std::string::npos) m.replace(p, 6, "id=\"" + std::to_string(k) + "\"");
  return m;
}

}  // namespace hf
