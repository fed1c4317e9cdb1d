// docs/examples/example_integrator.cpp: an integrator plugin, "spec8" (8 wavelengths per path).
#include "hydra_core/render/wavelength_integrator.h"
#include "hydra_core/sampling/sampled_spectrum.h"

namespace hf {
namespace {

class Spec8Integrator : public WavelengthIntegrator<SampledRep<8>> {
 public:
  explicit Spec8Integrator(const ParamSet& p) : WavelengthIntegrator<SampledRep<8>>(p) {}
  std::string typeName() const override { return "spec8"; }
  std::string describe() const override { return std::string("spec8: 8 wavelengths, ") + pathModeName(config_.mode); }
};

}  // namespace
HF_REGISTER_INTEGRATOR(Spec8Integrator, "spec8", "8 wavelengths per path (example)");
}  // namespace hf
