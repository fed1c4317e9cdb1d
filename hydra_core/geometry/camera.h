// HydraAPI "uvn" perspective camera: vertical field of view, position, look-at, up; optional thin
// lens; HydraCore2's tilt correction. Raster (0,0) is the top-left corner (docs/math.md (17.1)).
//   pinhole: camera-space direction (sx, sy, −1), sx = (2 px/W − 1) tan(fov/2) W/H,
//            sy = (1 − 2 py/H) tan(fov/2) (x right, y up, −z forward);
//   tilt:    the point (sx, sy, 0) of the sensor plane z = −1 (relative to its centre) is rotated
//            by R_x(−tiltRotY) R_y(−tiltRotX), then the direction is that point − (0, 0, 1)
//            (HydraCore2 cfetch.h tiltCorrection; it swaps the XML's X and Y names as done here);
//   lens:    origin on a disk of lensRadius in the camera's right/up plane, through the point of
//            the (tilted) ray on the focal plane at focalDistance along the view axis.
#pragma once
#include "hydra_core/base/math.h"
#include "hydra_core/render/scene.h"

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
  float tiltX_, tiltY_;  // XML tiltRotX, tiltRotY
};

}  // namespace hf
