// Integrator plugin interface. An integrator renders into a film that it owns and hands out with
// film() (hydra_core/film/film_interface.h: the final linear-sRGB image, the exact film for
// merging, the extra outputs such as a coefficient EXR).
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "hydra_core/film/film_interface.h"
#include "hydra_core/base/params.h"
#include "hydra_core/base/registry.h"

namespace hf {

class Scene;

struct RenderOptions {
  int spp = 16;
  int width = 0, height = 0;  // resolved (scene settings unless overridden)
  uint64_t seed = 0;
  int threads = 0;            // 0 = all cores
  // Called from worker threads with the number of finished pixel-samples (thread-safe).
  std::function<void(uint64_t)> progress;
};

// Memory a render will need, estimated before anything large is allocated (the command line refuses
// a render that exceeds the available memory, docs/cli.md). One line per item, bytes.
struct MemoryItem {
  std::string what;
  uint64_t bytes = 0;
};
using MemoryEstimate = std::vector<MemoryItem>;

struct RenderStats {
  uint64_t samples = 0;     // camera samples
  uint64_t rays = 0;        // all rays traced (primary, bounce, shadow)
  double seconds = 0;       // render time (excluding load and prepare)
  double prepareSeconds = 0;
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual std::string typeName() const = 0;
  // Build what this integrator needs for this scene (tables, projections); called once.
  virtual void prepare(const Scene& scene, const RenderOptions& opt) {}
  // Renders opt.spp samples per pixel in one go into film(). The default (for progressive
  // integrators) is startFilm() + addSamples(0, opt.spp) + film().finish().
  virtual RenderStats render(const Scene& scene, const RenderOptions& opt);

  // Progressive rendering (what the command line uses: passes of increasing spp over the whole
  // image, interruptible between passes). startFilm() allocates and clears the film (after
  // prepare()); addSamples(s0, s1) adds samples s0..s1-1 of every pixel. The sampler is
  // counter-based and films sum exactly (film.h), so the film does not depend on how a range is cut
  // into calls nor on the thread count.
  virtual bool progressive() const { return false; }
  virtual void startFilm(const RenderOptions& opt) {}
  virtual RenderStats addSamples(const Scene& scene, const RenderOptions& opt, uint32_t s0, uint32_t s1) {
    return {};
  }
  // What has been rendered (film_interface.h). Whether it is mergeable (samples(), channels()) is
  // known from construction; its content from startFilm() on.
  virtual const Film& film() const = 0;

  // Memory the render will need beyond the loaded scene (BVH, framebuffers, coefficient tables),
  // called before prepare().
  virtual void estimateMemory(const Scene& scene, const RenderOptions& opt, MemoryEstimate& out) const {}
  // One line for the log ("spectral: 4 wavelengths, hero rotation, mispt").
  virtual std::string describe() const { return typeName(); }
  // Warnings about the chosen parameters, known once constructed (e.g. a biased combination);
  // the CLI prints them even with --quiet ("hydra-fourier: warning: ...").
  virtual std::vector<std::string> warnings() const { return {}; }
  // Extra lines for the render summary after render(), each "label        text" (e.g. how the
  // MESE colour conversion went per pixel).
  virtual std::vector<std::string> summary() const { return {}; }
};

// Integrators are constructed from their parameters (the scene's <integrator> children plus
// -D overrides); the constructor reads them with typed getters and the registry caller checks
// for unused ones.
using IntegratorRegistry = Registry<Integrator, const ParamSet&>;
#define HF_REGISTER_INTEGRATOR(CLASS, NAME, DESC) HF_REGISTER(::hf::IntegratorRegistry, CLASS, NAME, DESC)

}  // namespace hf
