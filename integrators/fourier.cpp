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

namespace hf {
namespace {

class FourierIntegrator : public PathIntegratorBase {
 public:
  explicit FourierIntegrator(const ParamSet& p) : PathIntegratorBase(p), setup_(p) {}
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
      coeffFilm_.resize(opt.width, opt.height, rep_.n);
      rep_.coeffFilm = &coeffFilm_;
      rep_.rgbFilm = nullptr;
    } else {
      rgbFilm_.resize(opt.width, opt.height);
      rep_.rgbFilm = &rgbFilm_;
      rep_.coeffFilm = nullptr;
    }
    dirty_ = true;
    const bool mese = setup_.method == fourier::ColorMethod::Mese;
    meseTally_.shrunk = 0;
    meseTally_.fallback = 0;
    meseTally_.empty = 0;
    meseTally_.maxShrink = 0;
    meseSamples_ = 0;
    rep_.color.meseTally = mese && !setup_.coefficientBuffer ? &meseTally_ : nullptr;
    meseCounts_ = {};
  }
  RenderStats addSamples(const Scene& scene, const RenderOptions& opt, uint32_t s0, uint32_t s1) override {
    PathTracer<FourierRep> pt(scene, *accel_, *lights_, rep_, config_);
    RenderStats st = pt.render(*camera_, opt, s0, s1);
    meseSamples_ += st.samples;
    st.prepareSeconds = prepareSeconds_;
    dirty_ = true;
    return st;
  }
  void finishFilm() override { update(); }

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
    if (setup_.coefficientBuffer) {
      update();
      return meseCounts_;
    }
    fourier::MeseCounts c;
    c.shrunk = meseTally_.shrunk;
    c.fallback = meseTally_.fallback;
    c.empty = meseTally_.empty;
    c.maxShrink = meseTally_.maxShrink;
    c.exact = meseSamples_ - c.shrunk - c.fallback - c.empty;
    return c;
  }

  Image image() const override {
    if (!setup_.coefficientBuffer) return rgbFilm_.image(exposure_);
    update();
    return final_;
  }
  // The rgb framebuffer merges exactly in RGB; the coefficient framebuffer merges through its
  // coefficient EXR (its RGB image is a colour conversion).
  const SampleFilm* film() const override { return setup_.coefficientBuffer ? nullptr : &rgbFilm_; }
  std::vector<std::string> filmChannels() const override {
    return setup_.coefficientBuffer ? std::vector<std::string>{} : std::vector<std::string>{"R", "G", "B"};
  }
  float filmScale() const override { return exposure_; }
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
    if (n <= 0) {
      double worst = 0;
      std::string why;
      n = setup_.chooseSize(scene, &worst, &why);
    }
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
    // Coefficient textures: n floats per texel of every textured parameter.
    uint64_t tex = 0;
    for (const auto& m : scene.materials)
      if (auto* cm = dynamic_cast<const CoefficientMaterial*>(m.get()))
        for (const SpectralParam& sp : cm->spectralParams())
          if (sp.hasTexture() && sp.texture().texture)
            tex += uint64_t(sp.texture().texture->width()) * sp.texture().texture->height() * 4 * n;
    if (tex) out.push_back({"coefficient textures (" + std::to_string(n) + " floats per texel)", tex});
  }

  std::vector<std::pair<std::string, Image>> extraOutputs(const std::string& outPath,
                                                         const ExtraOutputOptions& o) const override {
    if (!setup_.writeCoefficients) return {};
    if (!setup_.coefficientBuffer) fail(setup_.loc, "write_coefficients needs framebuffer=coefficients");
    update();
    auto attrs = o.attributes;
    bool film = false;
    for (auto& kv : attrs)
      if (kv.first == "hydra_fourier:film") kv.second = coefficientFilmDescription(), film = true;
    if (!film) attrs.emplace_back("hydra_fourier:film", coefficientFilmDescription());
    return coefficientOutputs(normalized_, outPath, attrs, o.sumLayer ? &coeffFilm_ : nullptr);
  }

 private:
  // The deferred colour conversion of the coefficient film (when samples were added since).
  void update() const {
    if (!setup_.coefficientBuffer || !dirty_) return;
    // The colour is converted from the normalised coefficients exactly as the coefficient EXR holds
    // them, so that `convert` of that file reproduces this image bit for bit.
    normalized_ = normalizedFramebuffer(coeffFilm_, exposure_);
    meseCounts_ = {};
    final_ = setup_.framebufferToRGB(normalized_, setup_.method, 1.0f,
                                     setup_.method == fourier::ColorMethod::Mese ? &meseCounts_ : nullptr);
    dirty_ = false;
  }

  FourierSetup setup_;
  FourierRep rep_;
  SampleFilm coeffFilm_;                           // exact sums of the coefficients
  mutable fourier::CoeffFramebuffer normalized_;  // mean coefficients x exposure, weight 1 (the coefficient EXR)
  RGBFilm rgbFilm_;
  mutable Image final_;
  mutable bool dirty_ = true;
  MeseSampleTally meseTally_;                // per-sample MESE (framebuffer=rgb), since startFilm
  uint64_t meseSamples_ = 0;                 // samples added since startFilm
  mutable fourier::MeseCounts meseCounts_;  // per-pixel MESE of the last conversion (coefficient framebuffer)
};

}  // namespace
HF_REGISTER_INTEGRATOR(FourierIntegrator, "fourier",
                       "whole spectrum as M+1 Fourier coefficients per path (coefficient or rgb framebuffer)");
}  // namespace hf
