// HydraAPI "uvn" perspective camera: vertical field of view, position, look-at, up; optional thin
// lens. Raster (0,0) is the top-left corner.
#pragma once
#include "math.h"
#include "scene.h"

namespace hf {

struct Ray {
  Vec3 o, d;
  float tmin = 0, tmax = 1e30f;
};

class PerspectiveCamera {
 public:
  PerspectiveCamera(const Camera& c, int width, int height);
  // Ray through raster position (px, py) in pixels; uLens for depth of field.
  Ray generate(float px, float py, Vec2 uLens) const;

 private:
  Vec3 pos_, fwd_, right_, up_;
  float tanHalfY_, aspect_;
  int w_, h_;
  float lensRadius_, focalDist_;
};

}  // namespace hf
