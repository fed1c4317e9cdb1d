// Integrator plugin interface. An integrator owns its framebuffer; the CLI asks it for the final
// linear-sRGB image and for any extra outputs it can write (e.g. a coefficient EXR).
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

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
  // Writes integrator-specific extra outputs next to outPath (e.g. "<stem>.coeffs.exr"); returns
  // the paths written.
  virtual std::vector<std::string> writeExtraOutputs(const std::string& outPath) const { return {}; }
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

// Sub-commands of the hydra-fourier executable ("validate", "compare", "spectrum", ...).
struct Command {
  virtual ~Command() = default;
  virtual int run(int argc, char** argv) = 0;  // argv[0] is the command name
};
using CommandRegistry = Registry<Command>;
#define HF_REGISTER_COMMAND(CLASS, NAME, DESC) HF_REGISTER(::hf::CommandRegistry, CLASS, NAME, DESC)

}  // namespace hf
