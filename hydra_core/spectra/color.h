// Colour science used by every spectral representation: CIE 1931 2° CMFs (1 nm, 360-830, embedded),
// the D65 illuminant, XYZ <-> linear sRGB, CIELAB and CIE76 ΔE, and RGB -> spectrum upsampling
// (Jakob & Hanika 2019 sigmoid polynomials, docs/math.md §9).
#pragma once
#include <array>

#include "hydra_core/base/math.h"
#include "hydra_core/spectra/spectrum.h"

namespace hf {

// CIE 1931 2° at 1 nm: kCieCount samples from 360 to 830 nm inclusive.
constexpr int kCieCount = 471;
const float* cieX();  // kCieCount values
const float* cieY();
const float* cieZ();
const float* cieD65();  // CIE D65, 1 nm, 360..830 (relative, 100 at 560 nm)
// Linear interpolation in the 1 nm tables (0 outside 360..830).
Vec3 cieXYZ(float lambda);
float d65(float lambda);
// Y normalisation: ∫ ȳ dλ over 360..830 (1 nm sum) = 106.856895 (HydraCore3's constant; the trapezoid
// integral of the embedded table, docs/math.md (4.3), is 106.856915: 2e-7 relative). A white reflector under an
// equal-energy illuminant of radiance 1 gives Y = 1 with XYZ = ∫ L cmf dλ / kCieYIntegral.
constexpr float kCieYIntegral = 106.856895f;

Vec3 xyzToLinearSRGB(const Vec3& xyz);
Vec3 linearSRGBToXYZ(const Vec3& rgb);
// CIELAB (docs/math.md (10.1), ΔE76 (10.2)) with the D65 white (0.95047, 1, 1.08883) for XYZ scaled so that Y_white = 1.
Vec3 xyzToLab(const Vec3& xyz);
float deltaE76(const Vec3& lab1, const Vec3& lab2);
// IEC 61966-2-1 transfer function: docs/math.md (10.4).
float srgbEncode(float linear);  // IEC 61966-2-1 transfer function
float srgbDecode(float encoded);

// Sigmoid-polynomial spectrum f(λ) = S(c0 λ² + c1 λ + c2), S(x) = ½ + x / (2√(1+x²)), λ in nm
// (docs/math.md (9.1)).
struct SigmoidPoly {
  float c0 = 0, c1 = 0, c2 = 0;
  float eval(float lambda) const;
};

// What an RGB triple stands for when upsampled.
enum class RGBUsage {
  Albedo,      // reflectance in [0,1] (clamped)
  Unbounded,   // any non-negative quantity (eta, k, ...): scale * S(poly(rgb/scale))
  Illuminant,  // emission: Unbounded times D65 normalised so that RGB (1,1,1) is white with Y = 1
};

// A smooth spectrum that reproduces an sRGB colour (linear, D65 white).
struct RGBSpectrum {
  SigmoidPoly poly;
  float scale = 1;  // Unbounded / Illuminant
  RGBUsage usage = RGBUsage::Albedo;
  float eval(float lambda) const;  // includes scale and (Illuminant) the normalised D65
};

// The coefficient table (3 × 64³ × 3, built at build time by tools/rgb2spec_opt from the CIE data).
RGBSpectrum rgbToSpectrum(const Vec3& linearSRGB, RGBUsage usage);
SigmoidPoly rgbToSigmoid(const Vec3& rgbInUnitCube);
// Read-only view of the embedded table (e.g. to precompute another representation on the same
// grid, docs/math.md (9.2)): coeffs[((l*res + k)*res + j)*res + i]*3 + c holds c0/c1/c2 (λ in nm) for
// largest component l, z = scale[k] = rgb[l], x = i/(res-1) = rgb[(l+1)%3]/z, y = j/(res-1) =
// rgb[(l+2)%3]/z. rgbToSigmoid interpolates these trilinearly.
struct SigmoidTableView {
  int res = 0;
  const float* scale = nullptr;   // res z nodes
  const float* coeffs = nullptr;  // 3 * res^3 * 3 floats
};
SigmoidTableView sigmoidTable();

// Spectrum -> colour: XYZ = Σ_i f(λ_i) cmf(λ_i) · 1 nm / kCieYIntegral over the 1 nm grid
// (trapezoid weights at the ends). Used by the rgb representation to turn spectral inputs into RGB.
template <class F>
Vec3 spectrumToXYZ(const F& f);

}  // namespace hf

#include "hydra_core/spectra/color_impl.h"
