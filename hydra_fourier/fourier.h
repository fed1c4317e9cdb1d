// hydra_fourier: coefficient-space spectral library (convention P). Umbrella header.
// See docs/fourier.md. Standalone: includes nothing from hydra_core.
#pragma once
#include "coeffs.h"      // BasicCoeffs<T> (Coeffs, CoeffsD), conversions, +,*, product, Clenshaw, windows
#include "projection.h"  // projectTabulated (exact PL), projectGrid / projectFunction (1 nm trapezoid)
#include "color.h"       // ColorMatcher (W matrix, series), CosineLut, Lab / ΔE76
#include "mese.h"        // Mese, BoundedMese, Levinson with biasing
#include "framebuffer.h" // CoeffFramebuffer (planar)
#include "series_max.h"  // SeriesMaxProbe (max of a series over fixed wavelengths: Russian roulette)
#include "product_operand.h"  // ProductOperand (a fixed right operand of the product, prepared once)
