// Accumulation buffers. SampleFilm holds, per pixel, the EXACT sum of C float channels over its
// samples (128-bit fixed point, exact_sum.h) and its sample count: a pixel's sum is the same
// whatever order its samples arrive in (threads, tiles, progressive passes, sample ranges rendered
// on other machines and merged). Each pixel is owned by one thread during rendering, so no atomics
// are needed. RGBFilm is the 3-channel (linear sRGB) film of the wavelength integrators.
#pragma once
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "hydra_core/base/exact_sum.h"
#include "hydra_core/film/image.h"
#include "hydra_core/base/zeroed_array.h"

namespace hf {

class SampleFilm {
 public:
  SampleFilm() = default;
  SampleFilm(int w, int h, int channels) { resize(w, h, channels); }
  void resize(int w, int h, int channels) {
    w_ = w;
    h_ = h;
    c_ = channels;
    sum_.reset(size_t(w) * h * channels);  // zeros without a memset (zeroed_array.h)
    count_.reset(size_t(w) * h);
  }
  // Adds one sample (C finite floats) to a pixel.
  void add(size_t pixel, const float* v) {
    addFixed(&sum_[pixel * c_], v, c_);
    ++count_[pixel];
  }
  void addRejected(size_t pixel) { ++count_[pixel]; }  // a dropped (non-finite) sample counts as black
  // Adds another film of the same size (exact).
  bool merge(const SampleFilm& o) {
    if (o.w_ != w_ || o.h_ != h_ || o.c_ != c_) return false;
    for (size_t i = 0; i < sum_.size(); ++i) sum_[i] += o.sum_[i];
    for (size_t i = 0; i < count_.size(); ++i) count_[i] += o.count_[i];
    return true;
  }
  // Mean of channel c of a pixel (0 without samples).
  double mean(size_t pixel, int c) const {
    const uint32_t n = count_[pixel];
    return n ? fixedToDouble(sum_[pixel * c_ + c]) / double(n) : 0.0;
  }
  // Mean per pixel times `scale`, rounded once to float (interleaved, C channels).
  Image image(float scale = 1) const {
    Image img(w_, h_, c_);
    for (size_t p = 0; p < count_.size(); ++p)
      for (int c = 0; c < c_; ++c) img.data[p * c_ + c] = float(mean(p, c) * double(scale));
    return img;
  }
  int width() const { return w_; }
  int height() const { return h_; }
  int channels() const { return c_; }
  size_t pixelCount() const { return count_.size(); }
  FixedSum* sums(size_t pixel) { return &sum_[pixel * c_]; }
  const FixedSum* sums(size_t pixel) const { return &sum_[pixel * c_]; }
  uint32_t count(size_t pixel) const { return count_[pixel]; }
  uint32_t& count(size_t pixel) { return count_[pixel]; }
  // Smallest and largest sample count over the pixels.
  void countRange(uint32_t& lo, uint32_t& hi) const {
    lo = hi = count_.empty() ? 0 : count_[0];
    for (uint32_t n : count_) lo = std::min(lo, n), hi = std::max(hi, n);
  }
  static uint64_t bytesFor(int w, int h, int channels) {
    return uint64_t(w) * h * (uint64_t(channels) * sizeof(FixedSum) + sizeof(uint32_t));
  }

 private:
  int w_ = 0, h_ = 0, c_ = 0;
  ZeroedArray<FixedSum> sum_;
  ZeroedArray<uint32_t> count_;
};

class RGBFilm : public SampleFilm {
 public:
  void resize(int w, int h) { SampleFilm::resize(w, h, 3); }
  void add(size_t pixel, float r, float g, float b) {
    const float v[3] = {r, g, b};
    SampleFilm::add(pixel, v);
  }
  // Mean per pixel times `scale` (camera exposure).
  Image image(float scale = 1) const {
    Image img = SampleFilm::image(scale);
    img.channelNames = {"R", "G", "B"};
    return img;
  }
};

// The exact sums of a film as extra EXR channels "hf_sum.<name>.<0..5>" (24-bit chunks, see
// exact_sum.h) plus "hf_sum.count": appended to an image whose pixels are the film's pixels.
// `names` are the film's channel names ("R","G","B" or "c00".."cMM").
constexpr const char* kSumLayerPrefix = "hf_sum.";
void appendSumLayer(Image& img, const SampleFilm& film, const std::vector<std::string>& names);
// The film held by an image's sum layer; false when the image has no "hf_sum.count" channel. Fails
// (hf::Error naming `path` and the channel) when the layer is incomplete or damaged.
bool readSumLayer(const Image& img, const std::vector<std::string>& names, const std::string& path, SampleFilm& film);
// Whether an EXR channel belongs to the sum layer.
inline bool isSumLayerChannel(const std::string& name) { return name.rfind(kSumLayerPrefix, 0) == 0; }

}  // namespace hf
