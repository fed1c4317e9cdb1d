// Accumulation buffer for linear-sRGB samples (double sums, one entry per pixel; each pixel is
// owned by one thread during rendering, so no atomics are needed).
#pragma once
#include <vector>

#include "image.h"

namespace hf {

class RGBFilm {
 public:
  void resize(int w, int h) {
    w_ = w;
    h_ = h;
    sum_.assign(size_t(w) * h * 3, 0.0);
    count_.assign(size_t(w) * h, 0);
  }
  void add(size_t pixel, float r, float g, float b) {
    double* s = &sum_[pixel * 3];
    s[0] += r;
    s[1] += g;
    s[2] += b;
    ++count_[pixel];
  }
  void addRejected(size_t pixel) { ++count_[pixel]; }  // a dropped (non-finite) sample counts as black
  // Mean per pixel times `scale` (camera exposure).
  Image image(float scale = 1) const {
    Image img(w_, h_, 3);
    img.channelNames = {"R", "G", "B"};
    for (size_t p = 0; p < count_.size(); ++p) {
      double inv = count_[p] ? scale / double(count_[p]) : 0.0;
      for (int c = 0; c < 3; ++c) img.data[p * 3 + c] = float(sum_[p * 3 + c] * inv);
    }
    return img;
  }
  int width() const { return w_; }
  int height() const { return h_; }

 private:
  int w_ = 0, h_ = 0;
  std::vector<double> sum_;
  std::vector<uint32_t> count_;
};

}  // namespace hf
