#include "hydra_core/render/integrator.h"

#include <chrono>

#include "hydra_core/base/error.h"

namespace hf {

RenderStats Integrator::render(const Scene& scene, const RenderOptions& opt) {
  if (!progressive()) fail("integrator '" + typeName() + "' implements neither render() nor progressive rendering");
  startFilm(opt);
  RenderStats st = addSamples(scene, opt, 0, uint32_t(opt.spp));
  auto t0 = std::chrono::steady_clock::now();
  film().finish();  // e.g. the deferred colour conversion: part of the render time
  st.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return st;
}

}  // namespace hf
