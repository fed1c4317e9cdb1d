// "fourier": the whole visible spectrum travels along each path as M+1 truncated Fourier (cosine)
// coefficients (convention P). Emitters and reflectances are projected once; each bounce's spectral
// product is the truncated product; colour comes from the coefficients at the end (coefficient
// framebuffer) or per sample (rgb framebuffer).
//
// Parameters (XML <integrator type="fourier"> children or -D):
//   coefficients = M+1 (1..64; default 0 = chosen from the scene's spectra, see chooseSize())
//   target_de    = CIE76 ΔE target for the automatic choice (default 1)
//   max_coefficients = upper bound of the automatic choice (default 32)
//   color        = series | lut | zeroth | mese      (default zeroth)
//   framebuffer  = coefficients | rgb                (default coefficients)
//   write_coefficients = true|false: also write <out>.coeffs.exr and <out>.spectral.exr (default false)
//   fold_products = true|false: fewer truncated products per path by exact rearrangement (deferred
//                   emitters, one throughput product per diffuse hit; fourier_products.h). false
//                   computes every product as written: the reference of the tests (default true)
//   mode, max_depth, max_diffuse_depth as for every path integrator.
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "hydra_core/scene.h"
#include "hydra_core/wavelength_integrator.h"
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

  RenderStats render(const Scene& scene, const RenderOptions& opt) override {
    if (setup_.coefficientBuffer) {
      coeffFilm_ = fourier::CoeffFramebuffer(opt.width, opt.height, rep_.n);
      rep_.coeffFilm = &coeffFilm_;
      rep_.rgbFilm = nullptr;
    } else {
      rgbFilm_.resize(opt.width, opt.height);
      rep_.rgbFilm = &rgbFilm_;
      rep_.coeffFilm = nullptr;
    }
    PathTracer<FourierRep> pt(scene, *accel_, *lights_, rep_, config_);
    RenderStats st = pt.render(*camera_, opt);
    // Colour conversion of the coefficient framebuffer is part of the render time.
    auto t0 = std::chrono::steady_clock::now();
    if (setup_.coefficientBuffer) final_ = setup_.framebufferToRGB(coeffFilm_, setup_.method, exposure_);
    st.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    st.prepareSeconds = prepareSeconds_;
    return st;
  }

  Image image() const override { return setup_.coefficientBuffer ? final_ : rgbFilm_.image(exposure_); }

  std::vector<std::string> writeExtraOutputs(const std::string& outPath) const override {
    if (!setup_.writeCoefficients) return {};
    if (!setup_.coefficientBuffer)
      fail(setup_.loc, "write_coefficients needs framebuffer=coefficients");
    return writeCoefficientOutputs(coeffFilm_, outPath, exposure_);
  }

 private:
  FourierSetup setup_;
  FourierRep rep_;
  fourier::CoeffFramebuffer coeffFilm_;
  RGBFilm rgbFilm_;
  Image final_;
};

}  // namespace
HF_REGISTER_INTEGRATOR(FourierIntegrator, "fourier",
                       "whole spectrum as M+1 Fourier coefficients per path (coefficient or rgb framebuffer)");
}  // namespace hf
