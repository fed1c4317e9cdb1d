// Textures: bilinear lookup (the shared bilinearTaps footprint, texel centres at (i + ½)/w) and the
// input_gamma decoding. The file loaders are scene_io/image/texture_files.cpp. See texture.h.
#include "hydra_core/shading/texture.h"
#include "hydra_core/film/image.h"


#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace hf {

bool parseAddressMode(const std::string& s, AddressMode& out) {
  if (s.empty() || s == "wrap") out = AddressMode::Wrap;
  else if (s == "clamp") out = AddressMode::Clamp;
  else if (s == "mirror") out = AddressMode::Mirror;
  else return false;
  return true;
}

bool TextureRef::setMatrix(const std::vector<float>& v) {
  if (v.size() == 16) {
    const float t6[6] = {v[0], v[1], v[3], v[4], v[5], v[7]};
    std::copy(t6, t6 + 6, matrix);
  } else if (v.size() == 6) {
    std::copy(v.begin(), v.end(), matrix);
  } else {
    return false;
  }
  return true;
}

Texture::Texture(int w, int h, std::vector<Vec4> texels, std::string name)
    : w_(w), h_(h), texels_(std::move(texels)), name_(std::move(name)) {
  if (w <= 0 || h <= 0) fail(name_ + ": texture size " + std::to_string(w) + "x" + std::to_string(h) + " is invalid");
  if (texels_.size() != size_t(w) * size_t(h))
    fail(name_ + ": texture has " + std::to_string(texels_.size()) + " texels, expected " + std::to_string(size_t(w) * h));
}

Vec4 Texture::sample(Vec2 uv, AddressMode mu, AddressMode mv, bool nearest) const {
  BilinearTaps t = bilinearTaps(uv, w_, h_, mu, mv, nearest);
  const Vec4 a = texel(t.x0, t.y0), b = texel(t.x1, t.y0), c = texel(t.x0, t.y1), d = texel(t.x1, t.y1);
  auto mix = [&](float pa, float pb, float pc, float pd) {
    float top = pa + t.fx * (pb - pa), bot = pc + t.fx * (pd - pc);
    return top + t.fy * (bot - top);
  };
  return {mix(a.x, b.x, c.x, d.x), mix(a.y, b.y, c.y, d.y), mix(a.z, b.z, c.z, d.z), mix(a.w, b.w, c.w, d.w)};
}


float decodeGamma(float v, float gamma) {
  if (gamma == 1.0f) return v;
  if (gamma == kGammaSRGB) {
    v = std::max(0.0f, v);
    return v <= 0.04045f ? v / 12.92f : float(std::pow((double(v) + 0.055) / 1.055, 2.4));
  }
  return std::pow(std::max(0.0f, v), gamma);
}

float parseInputGamma(const std::string& value, const SourceLoc& loc) {
  std::string s = value;
  s.erase(0, s.find_first_not_of(" \t\r\n"));
  s.erase(s.find_last_not_of(" \t\r\n") + 1);
  if (s == "srgb" || s == "sRGB") return kGammaSRGB;
  char* end = nullptr;
  const float g = std::strtof(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !(g > 0.0f) || !std::isfinite(g))
    fail(loc, "input_gamma must be a positive number or 'srgb', got '" + value + "'");
  return g;
}

}  // namespace hf
