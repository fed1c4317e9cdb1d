// Shared set-up of the Fourier integrators: parameters, the automatic choice of M, projection of
// emitters, the coefficient forms of the materials, colour conversion of the coefficient
// framebuffer, and the coefficient / spectral EXR outputs.
#pragma once
#include <string>
#include <vector>

#include "hydra_core/film/film.h"
#include "hydra_core/film/image.h"
#include "hydra_core/base/params.h"
#include "hydra_core/render/scene.h"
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
  SourceLoc colorLoc;
  std::unique_ptr<fourier::CosineLut> lut;

  // Chooses n, prepares the materials' coefficient forms and the emitters into rep.
  void prepareScene(const Scene& scene, FourierRep& rep);
  // Smallest n (2..maxN) for which every emitter and every illuminant × reflectance product
  // (truncated product of the projections, as the first bounce computes it) is within targetDE of
  // its exact colour (CIELAB relative to the illuminant's white); a textured parameter's texels,
  // weighted by the share of the texture they cover, may miss it on at most 1 % of its texels
  // (integrators/fourier_choose_m.cpp, docs/integrators.md#automatic-m).
  // With color=mese, MESE's colour of the same coefficients must be within targetDE too (MESE is
  // biased on smooth spectra at some M where the zeroth colour is not: docs/fourier.md).
  int chooseSize(const Scene& scene, double* worstDE, std::string* reason) const;
  // chooseSize for the memory estimate made just before prepareScene: the choice is kept and the
  // next prepareScene of the same scene uses it instead of choosing again (once; any other scene,
  // or a scene whose materials, lights or textures changed in number, chooses afresh).
  int chooseSizeForEstimate(const Scene& scene) const;
  // The same check at a given n, for color=mese with a fixed M: MESE's worst ΔE76 (returned), the
  // zeroth colour's (*worstZeroth) and the worst candidate (*reason).
  double checkMeseAt(const Scene& scene, int n, double* worstZeroth, std::string* reason) const;
  // color=mese with a fixed M: the result of checkMeseAt (meseChecked false otherwise).
  bool meseChecked = false;
  double meseWorstDE = 0, meseZerothDE = 0;
  std::string meseReason;
  // "mese check   ..." for the render summary when MESE's colour misses target_de at a fixed M
  // (empty otherwise).
  std::string meseCheckLine(int n) const;
  // The colour matrices and the emitters' folded colour (after the emitters are projected).
  void prepareProductFolding(const Scene& scene, FourierRep& rep) const;
  mutable size_t spectraChecked = 0, lightSpectraChecked = 0;  // of the last chooseSize
  // Of the last chooseSize: textures looked at, their texel cells checked, textures with cells left
  // out (beyond the cap), the largest share of a texture's texels above target_de at the chosen n
  // (and that texture), the worst texel's ΔE76 and which it is, and whether even max_coefficients failed.
  mutable size_t texturesChecked = 0, texelCellsChecked = 0, texelCellsLeftOut = 0;
  mutable double chosenTexelShare = 0, chosenWorstTexel = 0;
  mutable std::string chosenTexelReason, chosenShareTexture;
  mutable bool chosenFails = false;
  struct EstimatedChoice {
    const Scene* scene = nullptr;
    std::string path;
    size_t materials = 0, lights = 0, textures = 0;
    int n = 0;
    double worst = 0;
    std::string reason;
    bool sameScene(const Scene& s) const {
      return scene == &s && path == s.path && materials == s.materials.size() && lights == s.lights.size() &&
             textures == s.textures.size();
    }
  };
  mutable EstimatedChoice estimated;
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

// The coefficient EXR (docs/coefficient-exr.md): one float channel per coefficient, named c00, c01,
// ..., c63 (two digits, so that the alphabetical order OpenEXR stores them in is the numeric order),
// and the header attributes below. Readers find every channel by its name, never by its position.
constexpr const char* kCoeffAttrCount = "hydraFourier:coefficients";
constexpr const char* kCoeffAttrConvention = "hydraFourier:convention";
constexpr const char* kCoeffAttrRange = "hydraFourier:lambdaRange";
constexpr const char* kCoeffConventionP =
    "P: f(lambda) = c0 + 2 sum_{k=1..M} c_k cos(k phi), phi = pi (lambda - 360)/470 - pi, lambda in nm";
std::string coefficientChannelName(int k);  // "c07"
// The index of a coefficient channel name: c<digits> (the written c07 and the older c7 alike);
// -1 for any other name.
int parseCoefficientChannel(const std::string& name);

// The weight-normalised coefficients of every pixel times `exposure`, rounded once to float, in a
// framebuffer of weight 1 per pixel: exactly what the coefficient EXR stores and what reading it
// back gives, so that colour converted from it is the same bit for bit.
fourier::CoeffFramebuffer normalizedFramebuffer(const SampleFilm& sums, float exposure);

// Writes <stem>.coeffs.exr (channels c00..cMM, convention in the header) and <stem>.spectral.exr
// (bands S0.<λ>nm every 5 nm, series reconstruction) from a normalised framebuffer (weights 1, see
// normalizedFramebuffer); `attributes` are added to both headers; with `sums`, the coefficient EXR
// also carries the film's exact sums (film.h, for an exact `merge`). Both or neither are written; returns the paths.
using Attributes = std::vector<std::pair<std::string, std::string>>;
std::vector<std::string> writeCoefficientOutputs(const fourier::CoeffFramebuffer& normalized, const std::string& outPath,
                                                 const Attributes& attributes = {}, const SampleFilm* sums = nullptr);
// The same two files as (path, image), not written: what the film hands to the command line,
// which commits them together with the main image (scene_io/image/output_files.h).
std::vector<std::pair<std::string, Image>> coefficientOutputs(const fourier::CoeffFramebuffer& normalized,
                                                             const std::string& outPath,
                                                             const Attributes& attributes = {},
                                                             const SampleFilm* sums = nullptr);
// The coefficient EXR's image (channels, header, optional sum layer).
Image coefficientExrImage(const fourier::CoeffFramebuffer& normalized, const Attributes& attributes,
                          const SampleFilm* sums);
// The coefficient EXR alone, at `path`.
void writeCoefficientExr(const std::string& path, const fourier::CoeffFramebuffer& normalized,
                         const Attributes& attributes, const SampleFilm* sums);
// The coefficient image of a coefficient EXR (weights 1) with its header. Channels are taken by
// name; the file is refused ("path: what is wrong", naming the channel) when a coefficient channel is
// missing, appears twice (c7 and c07) or is beyond the header's M+1, when another channel is present
// (but the exact-sum layer hf_sum.*, read into `sums`), when a value is not finite, or when the
// header's M+1, convention or wavelength range disagree with the channels or with P.
struct CoefficientImage {
  fourier::CoeffFramebuffer fb;
  Attributes attributes;
  bool hasSums = false;  // the exact-sum layer (hf_sum.*) was present and is in `sums`
  SampleFilm sums;
};
CoefficientImage readCoefficientExr(const std::string& path);
// The same for an image already read from `path` (named in the errors).
CoefficientImage coefficientImageOf(Image img, const std::string& path);
fourier::CoeffFramebuffer readCoefficientImage(const std::string& path);  // readCoefficientExr(path).fb

}  // namespace hf
