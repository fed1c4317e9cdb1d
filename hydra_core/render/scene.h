// The scene model: what a loader (Hydra XML, glTF) produces and what integrators render.
#pragma once
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "hydra_core/base/diagnostics.h"
#include "hydra_core/shading/light.h"
#include "hydra_core/shading/material.h"
#include "hydra_core/base/math.h"
#include "hydra_core/base/params.h"
#include "hydra_core/shading/spectral_texture.h"
#include "hydra_core/spectra/spectrum.h"
#include "hydra_core/shading/texture.h"

namespace hf {

struct Mesh {
  std::string name;
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;    // empty if the file has none (flat shading)
  std::vector<Vec3> tangents;   // may be empty
  std::vector<Vec2> texcoords;  // may be empty
  std::vector<uint32_t> indices;     // 3 per triangle
  std::vector<uint32_t> materialIds; // per triangle: materials_lib ids (before remap)
  size_t triangleCount() const { return indices.size() / 3; }
};

// Appends the mesh's triangles in world space (positions and normals through M; a mesh without
// normals gets each triangle's geometric normal), as lights with a visible mesh sample them.
void appendWorldTriangles(const Mesh& m, const Mat4& M, std::vector<Triangle>& out);

struct Instance {
  int mesh = -1;           // index into Scene::meshes
  Mat4 matrix;
  std::map<int, int> remap;  // material id -> material id
  int light = -1;          // index into Scene::lights if this instance is a light's visible mesh
  // Where this instance's triangles start in that light's triangles() list (non-zero only when
  // several instances show the same light): light triangle = lightTriangleOffset + mesh triangle.
  int lightTriangleOffset = 0;
};

struct Camera {
  float fovY = 45;  // degrees, vertical
  Vec3 position{0, 0, 10}, lookAt{0, 0, 0}, up{0, 1, 0};
  float nearClip = 0.01f, farClip = 100.0f;
  float exposure = 1;
  float lensRadius = 0, focalDistance = 0;  // depth of field (0 = pinhole)
  // HydraCore2's tilt correction (<tiltRotX>, <tiltRotY>, radians): the sensor plane is rotated
  // about the camera's up axis by −tiltRotX, then about its right axis by −tiltRotY (camera.cpp).
  float tiltRotX = 0, tiltRotY = 0;
};

struct RenderSettings {
  int width = 512, height = 512;
  int traceDepth = 6;      // max path vertices after the camera (HydraCore3: 0 means 6)
  int diffTraceDepth = 6;  // max diffuse bounces
  int spp = 16;            // maxRaysPerPixel
};

// Which integrator to run, from <render_settings><integrator type=...> and the command line.
struct IntegratorSpec {
  std::string type = "spectral";
  ParamSet params;
  SourceLoc loc;
};

class Scene {
 public:
  std::string path;  // the scene file
  std::string dir;   // resolution base for relative paths (file's folder or -scn_dir)

  std::vector<Mesh> meshes;
  std::vector<Instance> instances;
  std::vector<std::unique_ptr<Material>> materials;  // referenced by index
  std::map<int, int> materialIndexById;               // materials_lib id -> index
  std::vector<std::string> materialNames;
  std::vector<std::unique_ptr<Light>> lights;
  std::vector<std::shared_ptr<const TabulatedSpectrum>> spectra;
  std::vector<std::shared_ptr<const Texture>> textures;
  // The spectral textures (band stacks) the scene's materials and lights use; their linear-sRGB
  // images are in `textures`.
  std::vector<std::shared_ptr<const SpectralTexture>> spectralTextures;

  Camera camera;
  RenderSettings settings;
  IntegratorSpec integrator;
  // Located warnings of the loader (recognised features not implemented; see diagnostics.h).
  std::vector<Warning> warnings;

  // Index into materials for a triangle's material id after the instance remap (-1 if none).
  int resolveMaterial(const Instance& inst, uint32_t materialId) const;
  size_t triangleCount() const;  // over instances
};

}  // namespace hf
