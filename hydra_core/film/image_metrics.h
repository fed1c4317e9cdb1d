// Image comparison metrics used by `hydra-fourier compare` (definitions in docs/math.md (10.1)-(10.3)):
//   per pixel: the first 3 channels, linear sRGB, each clamped to [0,1] (NaN -> 0), -> XYZ ->
//   CIELAB (D65 white (0.95047, 1, 1.08883)); ΔE = CIE76 distance.
//   mean / max ΔE over the pixels; MSE over the pixels and the 3 channels of the clamped values;
//   RMSE = √MSE; PSNR = 10 log10(1 / MSE) dB (MAX = 1; +inf when MSE = 0).
#pragma once
#include <cstddef>

#include "hydra_core/film/image.h"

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

// Block comparison (for renders against reference images of another renderer, where per-pixel
// noise and sub-pixel placement should not count): both images, each pixel's first 3 channels
// clamped to [0,1] (NaN -> 0), averaged over block x block pixel tiles (partial tiles at the right
// and bottom edges included, weighted by their pixel count), ΔE76 per tile (as above), mean over
// the tiles weighted by pixels; plus the per-channel ratio of the image means a / b (clamped
// values; 0/0 = 1, x/0 = inf).
struct BlockCompareResult {
  int block = 0, tilesX = 0, tilesY = 0;
  double meanBlockDeltaE = 0, maxBlockDeltaE = 0;
  double meanA[3] = {0, 0, 0}, meanB[3] = {0, 0, 0}, ratio[3] = {1, 1, 1};
};
BlockCompareResult blockCompare(const Image& a, const Image& b, int block);

// White-furnace uniformity: the background B = the mean luminance Y (linear sRGB, clamped to
// [0,1]) of the four block x block corner tiles; the result is the signed relative deviation
// mean(tile) / B − 1 of the tile (block x block, full tiles only) that deviates most. A scene whose
// object conserves energy against a uniform background gives ≈ 0 (up to noise).
struct FurnaceResult {
  double background = 0;
  double worst = 0;  // signed
  int worstX = 0, worstY = 0;  // the tile's top-left pixel
};
FurnaceResult furnaceDeviation(const Image& img, int block);

// Box-filters img by an integer factor in both directions (width and height must be multiples
// of it); every channel averaged.
Image boxDownsample(const Image& img, int factor);

// Re-decodes an image that readImage decoded as sRGB with a pure power curve instead:
// v -> srgbEncode(v)^gamma on the first 3 channels (for 8-bit images written with gamma 2.2).
void redecodeGamma(Image& img, float gamma);

// [a | gap | b] side by side (first 3 channels; heights may differ, the shorter is padded black).
Image sideBySide(const Image& a, const Image& b, int gap = 4);

// ΔE map -> colour ramp (black 0, blue, cyan, green, yellow, red at >= maxDeltaE), 3 channels,
// linear values chosen so that the sRGB-encoded PNG shows the ramp colours exactly.
Image deltaEHeatmap(const Image& deltaE, float maxDeltaE);

}  // namespace hf
