// Texture files: .image4ub / .image4f (Hydra's raw texel formats) and every format OpenImageIO reads
// (PNG, JPEG, EXR, ...), from disk or from bytes in memory. See texture_files.h.
#include "scene_io/image/texture_files.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "scene_io/image/image_files.h"
#include "scene_io/image/image_io.h"

namespace hf {

namespace {

// 8-bit code -> linear value with the given gamma (1 = linear as stored).
struct GammaLut {
  float v[256];
  explicit GammaLut(float gamma) {
    for (int i = 0; i < 256; ++i) v[i] = decodeGamma(float(i) / 255.0f, gamma);
  }
};

void checkGamma(float gamma, const std::string& path, const SourceLoc& loc) {
  if (gamma == kGammaSRGB) return;
  if (!(gamma > 0.0f) || !std::isfinite(gamma)) fail(loc, path + ": texture gamma must be > 0, got " + std::to_string(gamma));
}

void checkImage4ubSize(const std::string& path, int64_t w, int64_t h, int64_t size, const SourceLoc& loc) {
  if (w <= 0 || h <= 0 || w > 65536 || h > 65536)
    fail(loc, path + ": .image4ub has an invalid size " + std::to_string(w) + "x" + std::to_string(h));
  const int64_t expect = 8 + w * h * 4;
  if (size != expect)
    fail(loc, path + ": .image4ub of " + std::to_string(w) + "x" + std::to_string(h) + " needs " + std::to_string(expect) +
                  " bytes, the file has " + std::to_string(size));
}

}  // namespace

// .image4ub: int32 width, int32 height (little endian), then width*height RGBA8 texels, row 0 first.
std::shared_ptr<Texture> loadImage4ub(const std::string& path, float gamma, const SourceLoc& loc) {
  checkGamma(gamma, path, loc);
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) fail(loc, path + ": is a folder, not a texture file");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(loc, path + ": cannot open texture");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0);
  if (size < 8) fail(loc, path + ": .image4ub file is too short for its 8-byte header (" + std::to_string(size) + " bytes)");
  int32_t wh[2];
  in.read(reinterpret_cast<char*>(wh), 8);
  const int64_t w = wh[0], h = wh[1];
  checkImage4ubSize(path, w, h, int64_t(size), loc);  // before reading (or allocating) the texels
  std::string bytes(size_t(size), '\0');
  in.seekg(0);
  if (!in.read(bytes.data(), std::streamsize(bytes.size()))) fail(loc, path + ": read error");
  return parseImage4ub(bytes, gamma, path, loc);
}

std::shared_ptr<Texture> parseImage4ub(const std::string& bytes, float gamma, const std::string& path, const SourceLoc& loc) {
  checkGamma(gamma, path, loc);
  if (bytes.size() < 8)
    fail(loc, path + ": .image4ub file is too short for its 8-byte header (" + std::to_string(bytes.size()) + " bytes)");
  int32_t wh[2];
  std::memcpy(wh, bytes.data(), 8);
  const int64_t w = wh[0], h = wh[1];
  checkImage4ubSize(path, w, h, int64_t(bytes.size()), loc);
  return decodeRgba8(reinterpret_cast<const unsigned char*>(bytes.data()) + 8, int(w), int(h), gamma, path);
}

std::shared_ptr<Texture> decodeRgba8(const unsigned char* px, int w, int h, float gamma, const std::string& name) {
  GammaLut lut(gamma);
  std::vector<Vec4> texels(size_t(w) * size_t(h));
  for (size_t i = 0; i < texels.size(); ++i)
    texels[i] = {lut.v[px[4 * i]], lut.v[px[4 * i + 1]], lut.v[px[4 * i + 2]], float(px[4 * i + 3]) / 255.0f};
  return std::make_shared<Texture>(w, h, std::move(texels), name);
}

// .image4f (HydraAPI's HDR textures): int32 width, int32 height, then width*height RGBA float32
// texels, row 0 first; linear (no gamma). Non-finite texels read as 0.
std::shared_ptr<Texture> parseImage4f(const std::string& bytes, const std::string& path, const SourceLoc& loc) {
  if (bytes.size() < 8) fail(loc, path + ": .image4f file is too short for its 8-byte header (" + std::to_string(bytes.size()) + " bytes)");
  int32_t wh[2];
  std::memcpy(wh, bytes.data(), 8);
  const int64_t w = wh[0], h = wh[1];
  if (w <= 0 || h <= 0 || w > 65536 || h > 65536)
    fail(loc, path + ": .image4f has an invalid size " + std::to_string(w) + "x" + std::to_string(h));
  const uint64_t expect = 8 + uint64_t(w) * uint64_t(h) * 16;
  if (bytes.size() != expect)
    fail(loc, path + ": .image4f of " + std::to_string(w) + "x" + std::to_string(h) + " needs " + std::to_string(expect) +
                  " bytes, the file has " + std::to_string(bytes.size()));
  std::vector<Vec4> texels(size_t(w * h));
  const char* p = bytes.data() + 8;
  for (size_t i = 0; i < texels.size(); ++i) {
    float f[4];
    std::memcpy(f, p + 16 * i, 16);
    for (float& v : f)
      if (!std::isfinite(v)) v = 0.0f;
    texels[i] = {f[0], f[1], f[2], f[3]};
  }
  return std::make_shared<Texture>(int(w), int(h), std::move(texels), path);
}

// PNG/JPEG/EXR/... through OpenImageIO. Integer formats (8/16 bit) are decoded with 'gamma';
// float/half data is linear and kept as is. 1 channel = grey, 2 = grey + alpha, 3 = RGB, 4+ = RGBA.
namespace {
std::shared_ptr<Texture> readOIIO(std::unique_ptr<OIIO::ImageInput> in, const std::string& path, float gamma,
                                  const SourceLoc& loc);
}

std::shared_ptr<Texture> loadImageOIIO(const std::string& path, float gamma, const SourceLoc& loc) {
  checkGamma(gamma, path, loc);
  checkImageFile(path, loc);
  QuietStderr quiet;
  auto in = OIIO::ImageInput::open(path);
  if (!in) fail(loc, path + ": cannot open image (" + oneLine(OIIO::geterror()) + ")");
  return readOIIO(std::move(in), path, gamma, loc);
}

std::shared_ptr<Texture> loadImageMemory(const std::string& bytes, const std::string& name, float gamma,
                                         const SourceLoc& loc) {
  checkGamma(gamma, name, loc);
  QuietStderr quiet;
  OIIO::Filesystem::IOMemReader mem(bytes.data(), bytes.size());
  auto in = OIIO::ImageInput::open(name, nullptr, &mem);
  if (!in) fail(loc, name + ": cannot decode image (" + oneLine(OIIO::geterror()) + ")");
  return readOIIO(std::move(in), name, gamma, loc);
}

namespace {
std::shared_ptr<Texture> readOIIO(std::unique_ptr<OIIO::ImageInput> in, const std::string& path, float gamma,
                                  const SourceLoc& loc) {
  const OIIO::ImageSpec& spec = in->spec();
  const int w = spec.width, h = spec.height, nc = spec.nchannels;
  const bool isFloat = spec.format.is_floating_point();
  std::vector<float> px = readPixels(*in, path, loc);
  in->close();
  // Integer data has at most 2^16 distinct values: each value's decoded result is remembered by its
  // code (a direct-mapped memo checked against the exact input, so the result is decodeGamma's
  // bit for bit) instead of a pow per channel of every texel.
  const int codes = spec.format.basetype == OIIO::TypeDesc::UINT8 || spec.format.basetype == OIIO::TypeDesc::INT8 ? 256 : 65536;
  std::vector<float> memoIn(isFloat || gamma == 1.0f ? 0 : size_t(codes), std::numeric_limits<float>::quiet_NaN()),
      memoOut(memoIn.size());
  auto dec = [&](float v) {
    if (!std::isfinite(v)) return 0.0f;
    if (isFloat || gamma == 1.0f) return v;
    const size_t slot = size_t(clampv(v, 0.0f, 1.0f) * float(codes - 1) + 0.5f);
    if (memoIn[slot] == v) return memoOut[slot];
    const float d = decodeGamma(v, gamma);
    memoIn[slot] = v, memoOut[slot] = d;
    return d;
  };
  std::vector<Vec4> texels;
  texels.reserve(size_t(w) * h);  // (filled in order: no zeroing first)
  for (size_t i = 0; i < size_t(w) * h; ++i) {
    const float* p = &px[i * nc];
    Vec4 t;
    if (nc <= 2) {
      t.x = t.y = t.z = dec(p[0]);
      t.w = nc == 2 ? p[1] : 1.0f;
    } else {
      t.x = dec(p[0]);
      t.y = dec(p[1]);
      t.z = dec(p[2]);
      t.w = nc >= 4 ? p[3] : 1.0f;
    }
    if (!std::isfinite(t.w)) t.w = 1.0f;
    texels.push_back(t);
  }
  return std::make_shared<Texture>(w, h, std::move(texels), path);
}
}  // namespace

}  // namespace hf
