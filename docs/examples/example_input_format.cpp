// docs/examples/example_input_format.cpp: an input format, a made-up text format (".tri") read
// into a SceneDescription (scene_io/scene_description.h) and built by buildScene, the builder of
// every format. One statement per line, '#' starts a comment:
//   camera X Y Z TX TY TZ FOV        position, target, vertical field of view in degrees
//   diffuse R G B                    a "diffuse" material; the triangles after it use it
//   triangle X0 Y0 Z0 X1 Y1 Z1 X2 Y2 Z2
//   point X Y Z R G B POWER          a point light: position, colour, multiplier
// A malformed line is an error that names it: "scene.tri:3: 'point' needs 7 numbers".
#include <filesystem>
#include <sstream>
#include <vector>

#include "hydra_core/base/error.h"
#include "scene_io/scene_description.h"

namespace hf::example {

std::unique_ptr<Scene> loadTriangleText(const std::string& text, const std::string& path) {
  SceneDescription d;
  d.path = path;
  Mesh mesh;
  mesh.name = "triangles";
  std::istringstream lines(text);
  int lineNo = 0;
  for (std::string line; std::getline(lines, line);) {
    const SourceLoc loc{path, ++lineNo};
    std::istringstream words(line.substr(0, line.find('#')));
    std::string word;
    if (!(words >> word)) continue;
    auto numbers = [&](int n) {
      std::vector<float> v(n);
      for (float& x : v)
        if (!(words >> x)) fail(loc, "'" + word + "' needs " + std::to_string(n) + " numbers");
      if (std::string extra; words >> extra) fail(loc, "unexpected '" + extra + "' after '" + word + "'");
      return v;
    };
    if (word == "camera") {
      const auto v = numbers(7);
      d.camera.position = {v[0], v[1], v[2]};
      d.camera.lookAt = {v[3], v[4], v[5]};
      d.camera.fovY = v[6];
    } else if (word == "diffuse") {
      const auto v = numbers(3);
      MaterialDef m;
      m.id = int(d.materials.size());
      m.name = "diffuse" + std::to_string(m.id);
      m.type = "diffuse";
      m.node.name = "material";
      m.node.add("reflectance").setVal(Vec3(v[0], v[1], v[2]));
      d.materials.push_back(std::move(m));
    } else if (word == "triangle") {
      const auto v = numbers(9);
      if (d.materials.empty()) fail(loc, "a triangle before any material");
      const auto first = uint32_t(mesh.positions.size());
      for (int k = 0; k < 3; ++k) mesh.positions.push_back({v[3 * k], v[3 * k + 1], v[3 * k + 2]});
      mesh.indices.insert(mesh.indices.end(), {first, first + 1, first + 2});
      mesh.materialIds.push_back(uint32_t(d.materials.size() - 1));
    } else if (word == "point") {
      const auto v = numbers(7);
      LightDef l;
      l.name = "point" + std::to_string(d.lights.size());
      l.type = "point";
      l.node.name = "light";
      l.node.set("shape", "point").set("distribution", "uniform");
      ParamNode& intensity = l.node.add("intensity");
      intensity.add("color").setVal(Vec3(v[3], v[4], v[5]));
      intensity.add("multiplier").setVal(v[6]);
      l.matrix.m[3] = v[0], l.matrix.m[7] = v[1], l.matrix.m[11] = v[2];  // a translation
      d.lights.push_back(std::move(l));
    } else {
      fail(loc, "unknown statement '" + word + "'; valid choices are: camera, diffuse, point, triangle");
    }
  }
  if (!mesh.positions.empty()) {
    d.meshes.push_back(std::move(mesh));
    Instance everything;
    everything.mesh = 0;
    d.instances.push_back(everything);
  }
  return buildScene(std::move(d), std::filesystem::path(path).parent_path().string());
}

}  // namespace hf::example
