// The render driver of the command line (docs/cli.md): the memory check (resource_estimate.h), the
// progressive passes, time limit, checkpoints, interrupts, outputs with their metadata, and the
// progress bar and summary (render_report.h). main.cpp parses the command line, loads the scene and
// builds the integrator; everything after is here.
#pragma once
#include <chrono>
#include <cstdint>
#include <string>

#include "hydra_core/render/integrator.h"
#include "hydra_core/render/scene.h"
#include "render_output.h"

namespace hf::cli {

struct RenderJob {
  const char* program = "hydra-fourier";
  std::string scenePath, sceneHash;
  std::string out;  // the -out path (checked)
  int channels = 3;
  float gamma = 0;
  bool quiet = false;
  SampleRange samples;       // samples begin..end-1 of every pixel
  bool sampleRange = false;  // --spp-range given: a part of a split render (writes the exact-sum layer)
  double timeLimit = 0;      // seconds from `start`; 0 = none
  double checkpoint = 0;     // seconds between checkpoints; 0 = none
  uint64_t maxMemory = 0;    // bytes; 0 = the machine's available memory
  std::chrono::steady_clock::time_point start;  // when the command line started the render (the time limit's origin)
  double startupSeconds = 0;                     // the process's time before `start` (in the summary's wall time)
};

// Exit statuses besides 0 (done), 1 (error) and 2 (usage), see interrupt.h: kExitInterrupted when a
// signal stopped the render and the partial image was written; 128 + signal when it stopped before
// anything could be written (or at once, on a second signal).
int runRender(const Scene& scene, Integrator& integrator, RenderOptions opt, const RenderJob& job);

}  // namespace hf::cli
