// Shared set-up of the Fourier integrators: parameters, the automatic choice of M, projection of
// emitters, the coefficient forms of the materials, colour conversion of the coefficient
// framebuffer, and the coefficient / spectral EXR outputs.
#pragma once
#include <string>
#include <vector>

#include "hydra_core/image.h"
#include "hydra_core/params.h"
#include "hydra_core/scene.h"
#include "hydra_fourier/fourier.h"
#include "integrators/fourier_rep.h"

namespace hf {

// CIE 1931 2° matcher on the 1 nm grid (the library's ColorMatcher over hydra_core's tables).
const fourier::ColorMatcher& cieMatcher();
fourier::ColorMethod parseColorMethod(const std::string& s);

struct FourierSetup {
  explicit FourierSetup(const ParamSet& p);
  int requested = 0;  // 0 = automatic
  float targetDE = 1.0f;
  int maxCoefficients = 32;
  fourier::ColorMethod method = fourier::ColorMethod::Zeroth;
  bool coefficientBuffer = true;
  bool writeCoefficients = false;
  bool foldProducts = true;  // fold_products (fourier_products.h); false = every product as written
  bool autoChosen = false;
  double chosenWorstDE = 0;
  std::string chosenReason;
  SourceLoc loc;
  std::unique_ptr<fourier::CosineLut> lut;

  // Chooses n, prepares the materials' coefficient forms and the emitters into rep.
  void prepareScene(const Scene& scene, FourierRep& rep);
  // Smallest n (2..maxN) for which every light spectrum and every light × reflectance product
  // (truncated product of the projections, as the first bounce computes it) is within targetDE of
  // its exact colour (CIELAB relative to the light's own white).
  int chooseSize(const Scene& scene, double* worstDE, std::string* reason) const;
  // The colour matrices and the emitters' folded colour (after the emitters are projected).
  void prepareProductFolding(const Scene& scene, FourierRep& rep) const;
  Image framebufferToRGB(const fourier::CoeffFramebuffer& fb, fourier::ColorMethod m, float exposure) const;
};

// Writes <stem>.coeffs.exr (channels c0..cM, convention in the header) and <stem>.spectral.exr
// (bands S0.<λ>nm every 5 nm, series reconstruction); returns the paths.
std::vector<std::string> writeCoefficientOutputs(const fourier::CoeffFramebuffer& fb, const std::string& outPath,
                                                 float exposure);
// Reads a coefficient EXR written above back into a framebuffer (weights 1).
fourier::CoeffFramebuffer readCoefficientImage(const std::string& path);

}  // namespace hf
