// "spec32": 32 stratified wavelengths per path (HydraCore3 fourier branch's SpecN<32> comparison
// mode). The 32-wide arithmetic is plain fixed-size loops that the compiler vectorises.
// Parameters as "spectral".
#include "hydra_core/sampling/sampled_spectrum.h"
#include "hydra_core/render/wavelength_integrator.h"

namespace hf {
namespace {

class Spec32Integrator : public WavelengthIntegrator<SampledRep<32>> {
 public:
  explicit Spec32Integrator(const ParamSet& p) : WavelengthIntegrator<SampledRep<32>>(p) {
    rep_.sampling = p.getEnum("wavelengths", {"uniform", "visible"}, "uniform") == "visible"
                        ? WavelengthSampling::Visible
                        : WavelengthSampling::Uniform;
  }
  std::string typeName() const override { return "spec32"; }
  std::string describe() const override {
    return std::string("spec32: 32 stratified wavelengths (") +
           (rep_.sampling == WavelengthSampling::Uniform ? "uniform" : "visible") + "), " + pathModeName(config_.mode);
  }
};

}  // namespace
HF_REGISTER_INTEGRATOR(Spec32Integrator, "spec32", "32 stratified wavelengths per path (Spec32 baseline)");
}  // namespace hf
