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
  bool autoChosen = false;
  double chosenWorstDE = 0;
  std::string chosenReason;
  SourceLoc loc;
  SourceLoc colorLoc;
  std::unique_ptr<fourier::CosineLut> lut;

  // Chooses n, prepares the materials' coefficient forms and the emitters into rep.
  void prepareScene(const Scene& scene, FourierRep& rep);
  // Smallest n (2..maxN) for which every light spectrum and every light × reflectance product
  // (truncated product of the projections, as the first bounce computes it) is within targetDE of
  // its exact colour (CIELAB relative to the light's own white). Textured parameters contribute
  // every distinct texel spectrum (integrators/fourier_choose_m.cpp).
  int chooseSize(const Scene& scene, double* worstDE, std::string* reason) const;
  mutable size_t spectraChecked = 0, lightSpectraChecked = 0;  // of the last chooseSize
  // "auto M        ..." for the render summary (empty unless chosen automatically).
  std::string autoSummaryLine() const;
  // mese (optional): per-pixel outcomes of the MESE conversion (m == Mese).
  Image framebufferToRGB(const fourier::CoeffFramebuffer& fb, fourier::ColorMethod m, float exposure,
                         fourier::MeseCounts* mese = nullptr) const;
  // The warning for a biased parameter combination (per-sample MESE), empty if none.
  std::vector<std::string> warnings() const;
};

// "mese         N pixels: a exact, b shrunk ..., c linear fallback" (what = "pixels" or "samples").
std::string meseSummaryLine(const fourier::MeseCounts& c, const char* what);

// Writes <stem>.coeffs.exr (channels c0..cM, convention in the header) and <stem>.spectral.exr
// (bands S0.<λ>nm every 5 nm, series reconstruction); returns the paths.
std::vector<std::string> writeCoefficientOutputs(const fourier::CoeffFramebuffer& fb, const std::string& outPath,
                                                 float exposure);
// Reads a coefficient EXR written above back into a framebuffer (weights 1).
fourier::CoeffFramebuffer readCoefficientImage(const std::string& path);

}  // namespace hf
