// Integrator plugin interface. An integrator owns its framebuffer; the CLI asks it for the final
// linear-sRGB image and for any extra outputs it can write (e.g. a coefficient EXR).
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "hydra_core/film/image.h"
#include "hydra_core/base/params.h"
#include "hydra_core/base/registry.h"

namespace hf {

class Scene;
class SampleFilm;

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

// What the command line passes to writeExtraOutputs: header attributes for every file written (the
// render's description, samples, partial state) and whether to add the exact-sum layer (film.h) to
// files that hold a film (for `hydra-fourier merge`).
struct ExtraOutputOptions {
  std::vector<std::pair<std::string, std::string>> attributes;
  bool sumLayer = false;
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
  // Renders opt.spp samples per pixel in one go. The default (for progressive integrators) is
  // startFilm() + addSamples(0, opt.spp) + finishFilm().
  virtual RenderStats render(const Scene& scene, const RenderOptions& opt);
  // Final image: linear sRGB (D65), 3 channels, camera exposure applied (of what has been added so
  // far, for a progressive integrator).
  virtual Image image() const = 0;
  // Integrator-specific extra outputs next to outPath (e.g. "<stem>.coeffs.exr"): the path and the
  // image of each (o.attributes in every header). The command line commits them together with the
  // main image, all or none (writeExtraOutputs, scene_io/image/output_files.h).
  virtual std::vector<std::pair<std::string, Image>> extraOutputs(const std::string& outPath,
                                                                 const ExtraOutputOptions& o) const {
    return {};
  }

  // Progressive rendering (what the command line uses: passes of increasing spp over the whole
  // image, interruptible between passes). startFilm() allocates and clears the framebuffer;
  // addSamples(s0, s1) adds samples s0..s1-1 of every pixel. The sampler is counter-based and films
  // sum exactly (film.h), so the film does not depend on how a range is cut into calls nor on the
  // thread count. finishFilm() prepares image() (e.g. the deferred colour conversion); it may be
  // called after any addSamples (checkpoints) and adding may go on afterwards.
  virtual bool progressive() const { return false; }
  virtual void startFilm(const RenderOptions& opt) {}
  virtual RenderStats addSamples(const Scene& scene, const RenderOptions& opt, uint32_t s0, uint32_t s1) {
    return {};
  }
  virtual void finishFilm() {}
  // The film behind image() and its channel names, when it can be merged exactly (RGB: "R","G","B"),
  // and the scale image() applies (camera exposure). nullptr: no mergeable film.
  virtual const SampleFilm* film() const { return nullptr; }
  virtual std::vector<std::string> filmChannels() const { return {}; }
  virtual float filmScale() const { return 1.0f; }
  // What determines the film's content besides the scene, the samples and the seed (renders merge
  // only when it is equal); default: describe().
  virtual std::string filmDescription() const { return describe(); }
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
