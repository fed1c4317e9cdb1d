// "rgb": three linear-sRGB channels, what HydraCore3 renders without --spectral. Spectral inputs
// are converted to RGB once. Parameters: mode, max_depth, max_diffuse_depth.
#include "hydra_core/sampling/sampled_spectrum.h"
#include "hydra_core/render/wavelength_integrator.h"

namespace hf {
namespace {

class RGBIntegrator : public WavelengthIntegrator<RGBRep> {
 public:
  using WavelengthIntegrator<RGBRep>::WavelengthIntegrator;
  std::string typeName() const override { return "rgb"; }
  std::string describe() const override { return std::string("rgb: linear sRGB, ") + pathModeName(config_.mode); }
};

}  // namespace
HF_REGISTER_INTEGRATOR(RGBIntegrator, "rgb", "linear-sRGB path tracer (HydraCore3 without --spectral)");
}  // namespace hf
