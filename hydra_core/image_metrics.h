// Image comparison metrics used by `hydra-fourier compare` (definitions in docs/COLOR.md):
//   per pixel: the first 3 channels, linear sRGB, each clamped to [0,1] (NaN -> 0), -> XYZ ->
//   CIELAB (D65 white (0.95047, 1, 1.08883)); ΔE = CIE76 distance.
//   mean / max ΔE over the pixels; MSE over the pixels and the 3 channels of the clamped values;
//   RMSE = √MSE; PSNR = 10 log10(1 / MSE) dB (MAX = 1; +inf when MSE = 0).
#pragma once
#include <cstddef>

#include "image.h"

namespace hf {

// Pixel rectangle [x0, x1) x [y0, y1); disabled = the whole image.
struct CropRect {
  bool enabled = false;
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

struct CompareResult {
  int width = 0, height = 0;  // of the compared region
  size_t pixels = 0;
  double meanDeltaE = 0, maxDeltaE = 0;
  int maxX = 0, maxY = 0;  // where the max ΔE is (image coordinates)
  double mse = 0, rmse = 0, psnr = 0;
  Image deltaE;  // 1 channel, the compared region
};

// Fails (hf::Error) on a size mismatch, fewer than 3 channels, or a crop outside the image.
CompareResult compareImages(const Image& a, const Image& b, const CropRect& crop);

// ΔE map -> colour ramp (black 0, blue, cyan, green, yellow, red at >= maxDeltaE), 3 channels,
// linear values chosen so that the sRGB-encoded PNG shows the ramp colours exactly.
Image deltaEHeatmap(const Image& deltaE, float maxDeltaE);

}  // namespace hf
