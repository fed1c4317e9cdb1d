#include "render_output.h"

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace hf::cli {

bool isExrPath(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  for (char& c : e) c = char(std::tolower((unsigned char)c));
  return e == ".exr";
}

const std::string* findAttribute(const Attributes& a, const std::string& name) {
  for (const auto& kv : a)
    if (kv.first == name) return &kv.second;
  return nullptr;
}

void setAttribute(Attributes& a, const std::string& name, const std::string& value) {
  for (auto& kv : a)
    if (kv.first == name) {
      kv.second = value;
      return;
    }
  a.emplace_back(name, value);
}

Image shapeChannels(const Image& rgb, int channels, bool ldr) {
  if (channels == 3) return rgb;
  Image out(rgb.width, rgb.height, channels == 1 && ldr ? 3 : channels);
  out.attributes = rgb.attributes;
  out.channelNames = channels == 1 ? (ldr ? std::vector<std::string>{"R", "G", "B"} : std::vector<std::string>{"Y"})
                                   : std::vector<std::string>{"R", "G", "B", "A"};
  for (size_t p = 0; p < size_t(rgb.width) * rgb.height; ++p) {
    const float* s = &rgb.data[p * rgb.channels];
    float* d = &out.data[p * out.channels];
    if (channels == 1) {
      float y = 0.2126729f * s[0] + 0.7151522f * s[1] + 0.0721750f * s[2];
      for (int c = 0; c < out.channels; ++c) d[c] = y;
    } else {
      d[0] = s[0], d[1] = s[1], d[2] = s[2], d[3] = 1.0f;
    }
  }
  return out;
}

int channelsOf(const Image& img) {
  bool r = false, g = false, b = false, a = false, y = false;
  for (const auto& n : img.channelNames) {
    r |= n == "R", g |= n == "G", b |= n == "B", a |= n == "A", y |= n == "Y";
  }
  if (r && g && b) return a ? 4 : 3;
  if (y) return 1;
  return 0;
}

std::string hexFloat(float v) {
  char b[64];
  std::snprintf(b, sizeof b, "%a", double(v));
  return b;
}

bool parseHexFloat(const std::string& s, float& v) {
  char* end = nullptr;
  double d = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0') return false;
  v = float(d);
  return true;
}

std::string hash64(const std::string& bytes) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char b[32];
  std::snprintf(b, sizeof b, "%016llx", (unsigned long long)h);
  return b;
}

bool parseSampleRange(const std::string& s, SampleRange& r) {
  const size_t colon = s.find(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 >= s.size()) return false;
  auto num = [](const std::string& t, uint64_t& v) {
    if (t.empty() || t.size() > 9) return false;
    for (char c : t)
      if (c < '0' || c > '9') return false;
    v = std::strtoull(t.c_str(), nullptr, 10);
    return true;
  };
  uint64_t a = 0, b = 0;
  if (!num(s.substr(0, colon), a) || !num(s.substr(colon + 1), b)) return false;
  if (!(a < b) || b > (1u << 24)) return false;
  r.begin = uint32_t(a);
  r.end = uint32_t(b);
  return true;
}

std::string formatSampleRange(const SampleRange& r) { return std::to_string(r.begin) + ":" + std::to_string(r.end); }

}  // namespace hf::cli
