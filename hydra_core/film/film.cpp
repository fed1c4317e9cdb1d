// The sum layer: a film's exact sums in EXR float channels (film.h, exact_sum.h).
#include "hydra_core/film/film.h"

#include <map>

#include "hydra_core/base/error.h"

namespace hf {

void appendSumLayer(Image& img, const SampleFilm& film, const std::vector<std::string>& names) {
  if (img.width != film.width() || img.height != film.height() || int(names.size()) != film.channels())
    fail("appendSumLayer: the film does not match the image");
  const int C = film.channels(), extra = C * kFixedChunks + 1, old = img.channels, now = old + extra;
  if (int(img.channelNames.size()) != old) img.channelNames.resize(old);
  for (int c = 0; c < C; ++c)
    for (int k = 0; k < kFixedChunks; ++k)
      img.channelNames.push_back(std::string(kSumLayerPrefix) + names[c] + "." + std::to_string(k));
  img.channelNames.push_back(std::string(kSumLayerPrefix) + "count");
  std::vector<float> data(size_t(img.width) * img.height * now);
  for (size_t p = 0; p < film.pixelCount(); ++p) {
    float* d = &data[p * now];
    std::copy(&img.data[p * old], &img.data[p * old] + old, d);
    const FixedSum* s = film.sums(p);
    for (int c = 0; c < C; ++c) fixedToChunks(s[c], d + old + c * kFixedChunks);
    d[old + C * kFixedChunks] = float(film.count(p));  // counts <= 2^24 are exact in a float
  }
  img.data = std::move(data);
  img.channels = now;
}

bool readSumLayer(const Image& img, const std::vector<std::string>& names, const std::string& path, SampleFilm& film) {
  std::map<std::string, int> at;
  for (int c = 0; c < img.channels && c < int(img.channelNames.size()); ++c) at[img.channelNames[c]] = c;
  const std::string countName = std::string(kSumLayerPrefix) + "count";
  auto it = at.find(countName);
  if (it == at.end()) {
    for (const auto& kv : at)
      if (isSumLayerChannel(kv.first))
        fail(path + ": channel '" + kv.first + "' of the exact-sum layer is there but '" + countName + "' is missing");
    return false;
  }
  const int C = int(names.size());
  std::vector<int> idx(size_t(C) * kFixedChunks);
  for (int c = 0; c < C; ++c)
    for (int k = 0; k < kFixedChunks; ++k) {
      const std::string n = std::string(kSumLayerPrefix) + names[c] + "." + std::to_string(k);
      auto f = at.find(n);
      if (f == at.end()) fail(path + ": channel '" + n + "' of the exact-sum layer is missing");
      idx[size_t(c) * kFixedChunks + k] = f->second;
    }
  size_t expected = size_t(C) * kFixedChunks + 1, have = 0;
  for (const auto& kv : at) have += isSumLayerChannel(kv.first);
  if (have != expected) {
    for (const auto& kv : at) {
      if (!isSumLayerChannel(kv.first) || kv.first == countName) continue;
      bool known = false;
      for (int i : idx) known |= img.channelNames[i] == kv.first;
      if (!known) fail(path + ": unexpected channel '" + kv.first + "' in the exact-sum layer");
    }
  }
  film.resize(img.width, img.height, C);
  const int cc = it->second;
  float chunk[kFixedChunks];
  for (size_t p = 0; p < film.pixelCount(); ++p) {
    const float* d = &img.data[p * img.channels];
    const float n = d[cc];
    if (!(n >= 0.0f && n <= 16777216.0f) || n != std::floor(n))
      fail(path + ": channel '" + countName + "' is not a sample count at pixel (" + std::to_string(p % img.width) +
           ", " + std::to_string(p / img.width) + ")");
    film.count(p) = uint32_t(n);
    FixedSum* s = film.sums(p);
    for (int c = 0; c < C; ++c) {
      for (int k = 0; k < kFixedChunks; ++k) chunk[k] = d[idx[size_t(c) * kFixedChunks + k]];
      if (!chunksToFixed(chunk, s[c]))
        fail(path + ": channel '" + std::string(kSumLayerPrefix) + names[c] + ".*' is damaged at pixel (" +
             std::to_string(p % img.width) + ", " + std::to_string(p / img.width) + ")");
    }
  }
  return true;
}

}  // namespace hf
