// Float images in memory: what films resolve to and integrators return. Reading and writing image
// files is scene_io/image/image_files.h.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "hydra_core/base/error.h"
#include "hydra_core/base/math.h"

namespace hf {

struct Image {
  int width = 0, height = 0, channels = 0;
  std::vector<float> data;  // row-major, interleaved channels, row 0 at the top
  std::vector<std::string> channelNames;  // optional (EXR), e.g. {"R","G","B"} or {"c0",...}
  std::vector<std::pair<std::string, std::string>> attributes;  // optional EXR header strings
  Image() = default;
  Image(int w, int h, int c) : width(w), height(h), channels(c), data(size_t(w) * h * c, 0.0f) {}
  float* at(int x, int y) { return &data[(size_t(y) * width + x) * channels]; }
  const float* at(int x, int y) const { return &data[(size_t(y) * width + x) * channels]; }
};

}  // namespace hf
