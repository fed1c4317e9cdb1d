// Integrator plugin interface. An integrator owns its framebuffer; the CLI asks it for the final
// linear-sRGB image and for any extra outputs it can write (e.g. a coefficient EXR).
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "image.h"
#include "params.h"
#include "registry.h"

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
  virtual RenderStats render(const Scene& scene, const RenderOptions& opt) = 0;
  // Final image: linear sRGB (D65), 3 channels, camera exposure applied.
  virtual Image image() const = 0;
  // Integrator-specific extra outputs next to outPath (e.g. "<stem>.coeffs.exr"): the path and the
  // image of each. The CLI writes them together with the main image, all or none
  // (hydra_core/output_files.h).
  virtual std::vector<std::pair<std::string, Image>> extraOutputs(const std::string& outPath) const { return {}; }
  // One line for the log ("spectral: 4 wavelengths, hero rotation, mispt").
  virtual std::string describe() const { return typeName(); }
};

// Integrators are constructed from their parameters (the scene's <integrator> children plus
// -D overrides); the constructor reads them with typed getters and the registry caller checks
// for unused ones.
using IntegratorRegistry = Registry<Integrator, const ParamSet&>;
#define HF_REGISTER_INTEGRATOR(CLASS, NAME, DESC) HF_REGISTER(::hf::IntegratorRegistry, CLASS, NAME, DESC)

// Sub-commands of the hydra-fourier executable ("validate", "compare", "spectrum", ...).
struct Command {
  virtual ~Command() = default;
  virtual int run(int argc, char** argv) = 0;  // argv[0] is the command name
};
using CommandRegistry = Registry<Command>;
#define HF_REGISTER_COMMAND(CLASS, NAME, DESC) HF_REGISTER(::hf::CommandRegistry, CLASS, NAME, DESC)

}  // namespace hf
