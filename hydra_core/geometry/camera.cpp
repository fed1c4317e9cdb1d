#include "hydra_core/geometry/camera.h"

#include "hydra_core/sampling/sampler.h"

namespace hf {

PerspectiveCamera::PerspectiveCamera(const Camera& c, int width, int height)
    : w_(width), h_(height) {
  pos_ = c.position;
  fwd_ = normalize(c.lookAt - c.position);
  right_ = normalize(cross(fwd_, c.up));
  up_ = cross(right_, fwd_);
  tanHalfY_ = std::tan(0.5f * c.fovY * kPi / 180.0f);
  aspect_ = float(width) / float(height);
  lensRadius_ = c.lensRadius;
  focalDist_ = c.focalDistance > 0 ? c.focalDistance : length(c.lookAt - c.position);
  tiltX_ = c.tiltRotX;
  tiltY_ = c.tiltRotY;
}

Ray PerspectiveCamera::generate(float px, float py, Vec2 uLens) const {
  float sx = (2.0f * px / float(w_) - 1.0f) * tanHalfY_ * aspect_;
  float sy = (1.0f - 2.0f * py / float(h_)) * tanHalfY_;
  float sz = 1.0f;  // distance along the view axis
  if (tiltX_ != 0.0f || tiltY_ != 0.0f) {
    // sensor point (sx, sy, 0) relative to (0, 0, -1): R_y(-tiltRotX), then R_x(-tiltRotY)
    float cy = std::cos(-tiltX_), syn = std::sin(-tiltX_);
    float x1 = cy * sx, y1 = sy, z1 = -syn * sx;
    float cx = std::cos(-tiltY_), sxn = std::sin(-tiltY_);
    float y2 = cx * y1 - sxn * z1, z2 = sxn * y1 + cx * z1;
    sx = x1;
    sy = y2;
    sz = 1.0f - z2;  // camera-space z of the point is z2 - 1; forward distance is its negation
  }
  Vec3 d = normalize(fwd_ * sz + right_ * sx + up_ * sy);
  Ray r;
  r.o = pos_;
  r.d = d;
  if (lensRadius_ > 0) {
    Vec2 l = sampleUniformDisk(uLens) * lensRadius_;
    float ft = focalDist_ / dot(d, fwd_);
    Vec3 focus = pos_ + d * ft;
    r.o = pos_ + right_ * l.x + up_ * l.y;
    r.d = normalize(focus - r.o);
  }
  return r;
}

}  // namespace hf
