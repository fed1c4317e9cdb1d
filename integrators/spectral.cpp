// "spectral": the stock 4-wavelength hero-rotation path tracer (HydraCore3 --spectral; pbrt-v4's
// NSpectrumSamples = 4). Baseline for every Fourier comparison.
// Parameters: mode (mispt|naivept|shadowpt), wavelengths (uniform|visible), max_depth,
// max_diffuse_depth.
#include "hydra_core/sampling/sampled_spectrum.h"
#include "hydra_core/render/wavelength_integrator.h"

namespace hf {
namespace {

class SpectralIntegrator : public WavelengthIntegrator<SampledRep<4>> {
 public:
  explicit SpectralIntegrator(const ParamSet& p) : WavelengthIntegrator<SampledRep<4>>(p) {
    rep_.sampling = p.getEnum("wavelengths", {"uniform", "visible"}, "uniform") == "visible"
                        ? WavelengthSampling::Visible
                        : WavelengthSampling::Uniform;
  }
  std::string typeName() const override { return "spectral"; }
  std::string describe() const override {
    return std::string("spectral: 4 wavelengths, hero rotation (") +
           (rep_.sampling == WavelengthSampling::Uniform ? "uniform" : "visible") + "), " + pathModeName(config_.mode);
  }
};

}  // namespace
HF_REGISTER_INTEGRATOR(SpectralIntegrator, "spectral", "4 wavelengths per path, hero rotation (Spec4 baseline)");
}  // namespace hf
