// Image comparison metrics; see image_metrics.h and docs/math.md §10.
#include "hydra_core/film/image_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hydra_core/spectra/color.h"
#include "hydra_core/base/error.h"

namespace hf {

namespace {
inline float clamp01(float v) { return std::isnan(v) ? 0.0f : clampv(v, 0.0f, 1.0f); }
}  // namespace

CompareResult compareImages(const Image& a, const Image& b, const CropRect& crop) {
  if (a.width != b.width || a.height != b.height)
    fail("image sizes differ: " + std::to_string(a.width) + "x" + std::to_string(a.height) + " and " +
         std::to_string(b.width) + "x" + std::to_string(b.height));
  if (a.channels < 3 || b.channels < 3)
    fail("images need at least 3 channels (RGB), got " + std::to_string(a.channels) + " and " + std::to_string(b.channels));
  int x0 = 0, y0 = 0, x1 = a.width, y1 = a.height;
  if (crop.enabled) {
    if (crop.x0 < 0 || crop.y0 < 0 || crop.x1 > a.width || crop.y1 > a.height || crop.x0 >= crop.x1 || crop.y0 >= crop.y1)
      fail("crop " + std::to_string(crop.x0) + " " + std::to_string(crop.y0) + " " + std::to_string(crop.x1) + " " +
           std::to_string(crop.y1) + " is not inside the " + std::to_string(a.width) + "x" + std::to_string(a.height) +
           " image (need 0 <= x0 < x1 <= width, 0 <= y0 < y1 <= height)");
    x0 = crop.x0;
    y0 = crop.y0;
    x1 = crop.x1;
    y1 = crop.y1;
  }
  CompareResult r;
  r.width = x1 - x0;
  r.height = y1 - y0;
  r.pixels = size_t(r.width) * r.height;
  r.deltaE = Image(r.width, r.height, 1);
  double sumE = 0, sumSq = 0;
  r.maxX = x0;
  r.maxY = y0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const float* pa = a.at(x, y);
      const float* pb = b.at(x, y);
      Vec3 ca(clamp01(pa[0]), clamp01(pa[1]), clamp01(pa[2]));
      Vec3 cb(clamp01(pb[0]), clamp01(pb[1]), clamp01(pb[2]));
      for (int c = 0; c < 3; ++c) {
        double d = double(ca[c]) - cb[c];
        sumSq += d * d;
      }
      double e = deltaE76(xyzToLab(linearSRGBToXYZ(ca)), xyzToLab(linearSRGBToXYZ(cb)));
      r.deltaE.at(x - x0, y - y0)[0] = float(e);
      sumE += e;
      if (e > r.maxDeltaE) {
        r.maxDeltaE = e;
        r.maxX = x;
        r.maxY = y;
      }
    }
  r.meanDeltaE = sumE / double(r.pixels);
  r.mse = sumSq / (3.0 * double(r.pixels));
  r.rmse = std::sqrt(r.mse);
  r.psnr = r.mse > 0 ? 10.0 * std::log10(1.0 / r.mse) : std::numeric_limits<double>::infinity();
  return r;
}

Image deltaEHeatmap(const Image& dE, float maxDeltaE) {
  // Ramp stops (sRGB-encoded display colours).
  static const float stops[6][3] = {{0, 0, 0}, {0, 0, 1}, {0, 1, 1}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}};
  Image out(dE.width, dE.height, 3);
  const float m = maxDeltaE > 0 ? maxDeltaE : 1.0f;
  for (int y = 0; y < dE.height; ++y)
    for (int x = 0; x < dE.width; ++x) {
      float v = dE.at(x, y)[0];
      float t = std::isfinite(v) ? clampv(v / m, 0.0f, 1.0f) * 5.0f : 5.0f;
      int i = std::min(int(t), 4);
      float f = t - float(i);
      for (int c = 0; c < 3; ++c)
        out.at(x, y)[c] = srgbDecode(stops[i][c] + f * (stops[i + 1][c] - stops[i][c]));
    }
  return out;
}

BlockCompareResult blockCompare(const Image& a, const Image& b, int block) {
  if (a.width != b.width || a.height != b.height)
    fail("image sizes differ: " + std::to_string(a.width) + "x" + std::to_string(a.height) + " and " +
         std::to_string(b.width) + "x" + std::to_string(b.height));
  if (a.channels < 3 || b.channels < 3)
    fail("images need at least 3 channels (RGB), got " + std::to_string(a.channels) + " and " + std::to_string(b.channels));
  if (block < 1) fail("block size must be >= 1, got " + std::to_string(block));
  BlockCompareResult r;
  r.block = block;
  r.tilesX = (a.width + block - 1) / block;
  r.tilesY = (a.height + block - 1) / block;
  double sumE = 0, sumA[3] = {0, 0, 0}, sumB[3] = {0, 0, 0};
  for (int ty = 0; ty < r.tilesY; ++ty)
    for (int tx = 0; tx < r.tilesX; ++tx) {
      double ta[3] = {0, 0, 0}, tb[3] = {0, 0, 0};
      int n = 0;
      for (int y = ty * block; y < std::min(a.height, (ty + 1) * block); ++y)
        for (int x = tx * block; x < std::min(a.width, (tx + 1) * block); ++x, ++n)
          for (int c = 0; c < 3; ++c) {
            ta[c] += clamp01(a.at(x, y)[c]);
            tb[c] += clamp01(b.at(x, y)[c]);
          }
      Vec3 ca, cb;
      for (int c = 0; c < 3; ++c) {
        ca[c] = float(ta[c] / n);
        cb[c] = float(tb[c] / n);
        sumA[c] += ta[c];
        sumB[c] += tb[c];
      }
      const double e = deltaE76(xyzToLab(linearSRGBToXYZ(ca)), xyzToLab(linearSRGBToXYZ(cb)));
      sumE += e * n;
      r.maxBlockDeltaE = std::max(r.maxBlockDeltaE, e);
    }
  const double px = double(a.width) * a.height;
  r.meanBlockDeltaE = sumE / px;
  for (int c = 0; c < 3; ++c) {
    r.meanA[c] = sumA[c] / px;
    r.meanB[c] = sumB[c] / px;
    r.ratio[c] = r.meanB[c] > 0 ? r.meanA[c] / r.meanB[c]
                                : (r.meanA[c] > 0 ? std::numeric_limits<double>::infinity() : 1.0);
  }
  return r;
}

FurnaceResult furnaceDeviation(const Image& img, int block) {
  if (img.channels < 3) fail("furnace: the image needs 3 channels");
  if (block < 1 || img.width < 2 * block || img.height < 2 * block)
    fail("furnace: block " + std::to_string(block) + " does not fit twice into the " + std::to_string(img.width) + "x" +
         std::to_string(img.height) + " image");
  auto tileY = [&](int x0, int y0) {
    double s = 0;
    for (int y = y0; y < y0 + block; ++y)
      for (int x = x0; x < x0 + block; ++x) {
        const float* p = img.at(x, y);
        s += linearSRGBToXYZ(Vec3(clamp01(p[0]), clamp01(p[1]), clamp01(p[2]))).y;
      }
    return s / double(block * block);
  };
  FurnaceResult r;
  r.background = 0.25 * (tileY(0, 0) + tileY(img.width - block, 0) + tileY(0, img.height - block) +
                         tileY(img.width - block, img.height - block));
  if (!(r.background > 0)) fail("furnace: the background (corner tiles) is black");
  for (int y = 0; y + block <= img.height; y += block)
    for (int x = 0; x + block <= img.width; x += block) {
      const double d = tileY(x, y) / r.background - 1.0;
      if (std::abs(d) > std::abs(r.worst)) r.worst = d, r.worstX = x, r.worstY = y;
    }
  return r;
}

Image boxDownsample(const Image& img, int f) {
  if (f < 1 || img.width % f || img.height % f)
    fail("cannot box-downsample a " + std::to_string(img.width) + "x" + std::to_string(img.height) + " image by " +
         std::to_string(f) + " (not a divisor of both sizes)");
  if (f == 1) return img;
  Image out(img.width / f, img.height / f, img.channels);
  out.channelNames = img.channelNames;
  const float k = 1.0f / float(f * f);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x)
      for (int c = 0; c < img.channels; ++c) {
        double s = 0;
        for (int j = 0; j < f; ++j)
          for (int i = 0; i < f; ++i) s += img.at(x * f + i, y * f + j)[c];
        out.at(x, y)[c] = float(s) * k;
      }
  return out;
}

void redecodeGamma(Image& img, float gamma) {
  if (!(gamma > 0)) fail("gamma must be positive");
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      for (int c = 0; c < std::min(3, img.channels); ++c) {
        float& v = img.at(x, y)[c];
        v = std::pow(std::max(0.0f, srgbEncode(v)), gamma);
      }
}

Image sideBySide(const Image& a, const Image& b, int gap) {
  if (a.channels < 3 || b.channels < 3) fail("side by side: images need 3 channels");
  Image out(a.width + gap + b.width, std::max(a.height, b.height), 3);
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      for (int c = 0; c < 3; ++c) out.at(x, y)[c] = a.at(x, y)[c];
  for (int y = 0; y < b.height; ++y)
    for (int x = 0; x < b.width; ++x)
      for (int c = 0; c < 3; ++c) out.at(a.width + gap + x, y)[c] = b.at(x, y)[c];
  return out;
}

}  // namespace hf
