// "fourier": the whole visible spectrum travels along each path as M+1 truncated Fourier (cosine)
// coefficients (convention P). Emitters and reflectances are projected once; each bounce's spectral
// product is the truncated product; colour comes from the coefficients at the end (coefficient
// framebuffer) or per sample (rgb framebuffer).
//
// Parameters (XML <integrator type="fourier"> children or -D):
//   coefficients = M+1 (1..64; default 0 = chosen from the scene's spectra, see chooseSize())
//   target_de    = CIE76 ΔE target for the automatic choice (default 1)
//   max_coefficients = upper bound of the automatic choice (default 32)
//   color        = series | lut | zeroth | mese      (default zeroth; with mese the automatic choice
//                  requires MESE's colour within target_de too, and a fixed M where it is not
//                  gets a "mese check" warning in the summary: docs/fourier.md, "MESE on smooth
//                  spectra")
//   framebuffer  = coefficients | rgb                (default coefficients)
//   write_coefficients = true|false: also write <out>.coeffs.exr and <out>.spectral.exr (default false)
//   fold_products = true|false: fewer truncated products per path by exact rearrangement (deferred
//                   emitters, one throughput product per diffuse hit; fourier_products.h). false
//                   computes every product as written: the reference of the tests (default true)
//   mode, max_depth, max_diffuse_depth as for every path integrator.
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "hydra_core/render/scene.h"
#include "hydra_core/render/wavelength_integrator.h"
#include "integrators/fourier_common.h"
#include "integrators/fourier_rep.h"
#include "materials/rgb_coeff_lattice.h"

namespace hf {
namespace {

// The coefficient framebuffer (framebuffer=coefficients): exact sums of the M+1 coefficients per
// pixel; the image is their colour conversion, deferred until asked for. It merges through its
// coefficient EXR (the RGB image is a colour conversion, not a mergeable film).
class CoefficientFilm : public Film {
 public:
  explicit CoefficientFilm(const FourierSetup& setup) : setup_(setup) {}
  // Clears the sums for a width x height render of n coefficients; `description` is the main
  // image's (Film::description), `coefficientDescription` the coefficient EXR's.
  void start(int width, int height, int n, float exposure, std::string description,
             std::string coefficientDescription) {
    sums_.resize(width, height, n);
    exposure_ = exposure;
    description_ = std::move(description);
    coefficientDescription_ = std::move(coefficientDescription);
    dirty_ = true;
    meseCounts_ = {};
  }
  SampleFilm& sums() { return sums_; }  // where the path tracer adds the samples
  void samplesAdded() { dirty_ = true; }

  Image image() const override {
    update();
    return final_;
  }
  void finish() const override { update(); }
  float scale() const override { return exposure_; }
  std::string description() const override { return description_; }
  std::vector<std::pair<std::string, Image>> extraOutputs(const std::string& outPath,
                                                         const ExtraOutputOptions& o) const override {
    if (!setup_.writeCoefficients) return {};
    update();
    auto attrs = o.attributes;
    bool film = false;
    for (auto& kv : attrs)
      if (kv.first == "hydra_fourier:film") kv.second = coefficientDescription_, film = true;
    if (!film) attrs.emplace_back("hydra_fourier:film", coefficientDescription_);
    return coefficientOutputs(normalized_, outPath, attrs, o.sumLayer ? &sums_ : nullptr);
  }
  // How the MESE conversion of the pixels went (of the colour conversion image() makes).
  const fourier::MeseCounts& meseCounts() const {
    update();
    return meseCounts_;
  }

 private:
  // The deferred colour conversion (when samples were added since).
  void update() const {
    if (!dirty_) return;
    // The colour is converted from the normalised coefficients exactly as the coefficient EXR holds
    // them, so that `convert` of that file reproduces this image bit for bit.
    normalized_ = normalizedFramebuffer(sums_, exposure_);
    meseCounts_ = {};
    final_ = setup_.framebufferToRGB(normalized_, setup_.method, 1.0f,
                                     setup_.method == fourier::ColorMethod::Mese ? &meseCounts_ : nullptr);
    dirty_ = false;
  }

  const FourierSetup& setup_;
  SampleFilm sums_;                                // exact sums of the coefficients
  float exposure_ = 1;
  std::string description_, coefficientDescription_;
  mutable fourier::CoeffFramebuffer normalized_;  // mean coefficients x exposure, weight 1 (the coefficient EXR)
  mutable Image final_;
  mutable bool dirty_ = true;
  mutable fourier::MeseCounts meseCounts_;  // per-pixel MESE of the last conversion
};

class FourierIntegrator : public PathIntegratorBase {
 public:
  explicit FourierIntegrator(const ParamSet& p) : PathIntegratorBase(p), setup_(p), coeffFilm_(setup_) {}
  std::string typeName() const override { return "fourier"; }
  std::string describe() const override {
    return "fourier: M+1 = " + std::to_string(rep_.n) + " coefficients" + (setup_.autoChosen ? " (auto)" : "") +
           ", colour " + fourier::methodName(setup_.method) + ", " +
           (setup_.coefficientBuffer ? "coefficient framebuffer" : "rgb framebuffer") + ", " +
           pathModeName(config_.mode) + ", kernels " + fourier::simdLevelName(fourier::kernels().level) +
           (setup_.foldProducts ? "" : ", products unfolded");
  }

  void prepare(const Scene& scene, const RenderOptions& opt) override {
    PathIntegratorBase::prepare(scene, opt);
    auto t0 = std::chrono::steady_clock::now();
    setup_.prepareScene(scene, rep_);
    rep_.width = opt.width;
    prepareSeconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  bool progressive() const override { return true; }
  void startFilm(const RenderOptions& opt) override {
    if (setup_.coefficientBuffer) {
      coeffFilm_.start(opt.width, opt.height, rep_.n, exposure_, filmDescription(), coefficientFilmDescription());
      rep_.coeffFilm = &coeffFilm_.sums();
      rep_.rgbFilm = nullptr;
    } else {
      rgbFilm_.start(opt.width, opt.height, exposure_, filmDescription());
      rep_.rgbFilm = &rgbFilm_.sums();
      rep_.coeffFilm = nullptr;
    }
    const bool mese = setup_.method == fourier::ColorMethod::Mese;
    meseTally_.shrunk = 0;
    meseTally_.fallback = 0;
    meseTally_.empty = 0;
    meseTally_.maxShrink = 0;
    meseSamples_ = 0;
    rep_.color.meseTally = mese && !setup_.coefficientBuffer ? &meseTally_ : nullptr;
  }
  RenderStats addSamples(const Scene& scene, const RenderOptions& opt, uint32_t s0, uint32_t s1) override {
    PathTracer<FourierRep> pt(scene, *accel_, *lights_, rep_, config_);
    RenderStats st = pt.render(*camera_, opt, s0, s1);
    meseSamples_ += st.samples;
    st.prepareSeconds = prepareSeconds_;
    if (setup_.coefficientBuffer) coeffFilm_.samplesAdded();
    return st;
  }

  std::vector<std::string> warnings() const override { return setup_.warnings(); }
  std::vector<std::string> summary() const override {
    std::vector<std::string> r;
    if (setup_.autoChosen) r.push_back(setup_.autoSummaryLine());
    if (setup_.method == fourier::ColorMethod::Mese) {
      r.push_back(meseSummaryLine(meseCounts(), setup_.coefficientBuffer ? "pixels" : "samples"));
      if (std::string w = setup_.meseCheckLine(rep_.n); !w.empty()) r.push_back(w);
    }
    return r;
  }
  // How the MESE conversion of the film so far went: per pixel (coefficient framebuffer, of the
  // colour conversion image() makes) or per sample (framebuffer=rgb, every addSamples pass summed).
  fourier::MeseCounts meseCounts() const {
    if (setup_.coefficientBuffer) return coeffFilm_.meseCounts();
    fourier::MeseCounts c;
    c.shrunk = meseTally_.shrunk;
    c.fallback = meseTally_.fallback;
    c.empty = meseTally_.empty;
    c.maxShrink = meseTally_.maxShrink;
    c.exact = meseSamples_ - c.shrunk - c.fallback - c.empty;
    return c;
  }

  // The rgb framebuffer merges exactly in RGB; the coefficient framebuffer merges through its
  // coefficient EXR.
  const Film& film() const override {
    if (setup_.coefficientBuffer) return coeffFilm_;
    return rgbFilm_;
  }
  // The coefficient film's content does not depend on the colour method (converted afterwards).
  std::string coefficientFilmDescription() const {
    return "fourier: M+1 = " + std::to_string(rep_.n) + " coefficients, coefficient framebuffer, " +
           pathModeName(config_.mode) + ", max depth " + std::to_string(config_.maxDepth) + ", max diffuse depth " +
           std::to_string(config_.maxDiffuse);
  }

  void estimateMemory(const Scene& scene, const RenderOptions& opt, MemoryEstimate& out) const override {
    PathIntegratorBase::estimateMemory(scene, opt, out);
    const uint64_t P = uint64_t(opt.width) * opt.height;
    const std::string size = std::to_string(opt.width) + "x" + std::to_string(opt.height);
    int n = setup_.requested;
    if (n <= 0) n = setup_.chooseSizeForEstimate(scene);  // kept for prepare
    if (setup_.coefficientBuffer) {
      out.push_back({"framebuffer " + size + " x " + std::to_string(n) + " coefficients (exact 128-bit sums + counts)",
                     SampleFilm::bytesFor(opt.width, opt.height, n)});
      out.push_back({"colour conversion " + size + " (mean coefficients, XYZ, RGB)", P * 4 * uint64_t(n + 1 + 3 + 3)});
      if (setup_.writeCoefficients) {
        // Both images are built before either is written (the outputs are replaced together or not
        // at all): the coefficient image with its exact-sum layer (n x kFixedChunks + 1 channels)
        // and the 95-band spectral image, plus the writer's copy of the larger one.
        const uint64_t coeffCh = uint64_t(n) * (1 + kFixedChunks) + 1, spectralCh = 95;
        out.push_back({"coefficient and spectral EXR images " + size + " (" + std::to_string(coeffCh) + " + " +
                           std::to_string(spectralCh) + " channels, held together until both are written)",
                       P * 4 * (coeffCh + spectralCh + std::max(coeffCh, spectralCh))});
      }
    } else {
      out.push_back({"framebuffer " + size + " RGB (exact 128-bit sums + counts)", SampleFilm::bytesFor(opt.width, opt.height, 3)});
    }
    // Textured parameters compute their coefficients at lookup (materials/spectral_coeffs.h): the
    // shared RGB lattices (one per texel usage and n) and the spectral textures' band matrices.
    bool rgbTextures = false;
    uint64_t bandMatrices = 0;
    for (const auto& m : scene.materials)
      if (auto* cm = dynamic_cast<const CoefficientMaterial*>(m.get()))
        for (const SpectralParam& sp : cm->spectralParams())
          if (sp.hasTexture()) {
            if (sp.texture().spectral) bandMatrices += uint64_t(sp.texture().spectral->bands()) * fourier::paddedSize(n) * 4;
            else rgbTextures = true;
          }
    if (rgbTextures)
      out.push_back({"RGB coefficient lattice (" + std::to_string(n) + " coefficients, shared by every texture)",
                     uint64_t(RgbCoeffLattice::nodeCountFor(RGBUsage::Albedo)) * fourier::paddedSize(n) * 4});
    if (bandMatrices) out.push_back({"spectral texture band matrices", bandMatrices});
  }

 private:
  FourierSetup setup_;
  FourierRep rep_;
  CoefficientFilm coeffFilm_;  // framebuffer=coefficients
  LinearRGBFilm rgbFilm_;      // framebuffer=rgb
  MeseSampleTally meseTally_;  // per-sample MESE (framebuffer=rgb), since startFilm
  uint64_t meseSamples_ = 0;   // samples added since startFilm
};

}  // namespace
HF_REGISTER_INTEGRATOR(FourierIntegrator, "fourier",
                       "whole spectrum as M+1 Fourier coefficients per path (coefficient or rgb framebuffer)");
}  // namespace hf
