// Image comparison metrics; see image_metrics.h and docs/COLOR.md.
#include "image_metrics.h"

#include <cmath>
#include <limits>

#include "color.h"
#include "error.h"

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

}  // namespace hf
