#include "camera.h"

#include "sampler.h"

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
}

Ray PerspectiveCamera::generate(float px, float py, Vec2 uLens) const {
  float sx = (2.0f * px / float(w_) - 1.0f) * tanHalfY_ * aspect_;
  float sy = (1.0f - 2.0f * py / float(h_)) * tanHalfY_;
  Vec3 d = normalize(fwd_ + right_ * sx + up_ * sy);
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
