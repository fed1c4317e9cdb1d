// The render driver (render_driver.h; docs/cli.md "Progressive rendering, interrupts, time limits, checkpoints" and
// "Split renders and merging"): the pass loop and the outputs. The memory check is in
// resource_estimate.cpp, the progress bar and the summary in render_report.cpp.
#include "tools/render_driver.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <vector>

#include "hydra_core/base/error.h"
#include "hydra_core/film/film.h"
#include "hydra_core/base/interrupt.h"
#include "hydra_core/base/phase_times.h"
#include "scene_io/image/output_files.h"
#include "tools/render_report.h"
#include "tools/resource_estimate.h"

namespace fs = std::filesystem;

namespace hf::cli {
namespace {

using clock = std::chrono::steady_clock;

double secondsSince(clock::time_point t) { return std::chrono::duration<double>(clock::now() - t).count(); }

// ------------------------------------------------------------------------------------------------
// Test hooks (docs/contributing.md, "Conventions", tests): they make the pass loop's decisions independent of
// the machine's speed, so that tests of time limits, checkpoints and interrupts hold on any machine.
//   HF_TEST_SECONDS_PER_PASS=X   the pass loop's clock (time limit, checkpoint interval, pass sizes)
//                                counts X seconds per finished pass instead of reading the wall clock
//   HF_TEST_RAISE=K:SIG[,K:SIG]  raise SIG (INT or TERM) in the process just before pass K (1-based)
//                                starts, each entry once, in order
// Unset (the normal case), the loop reads the steady clock and nothing is raised.
class PassClock {
 public:
  explicit PassClock(clock::time_point start) : start_(start) {
    if (const char* e = std::getenv("HF_TEST_SECONDS_PER_PASS")) {
      char* endp = nullptr;
      const double x = std::strtod(e, &endp);
      if (endp != e && *endp == 0 && x > 0 && std::isfinite(x)) perPass_ = x;
    }
  }
  // Seconds since the job's start (the time limit's origin).
  double sinceStart() const { return perPass_ > 0 ? perPass_ * passes_ : secondsSince(start_); }
  double now() const { return perPass_ > 0 ? perPass_ * passes_ : secondsSince(origin_); }
  void passDone() { ++passes_; }

 private:
  clock::time_point start_, origin_ = clock::now();
  double perPass_ = 0;
  uint32_t passes_ = 0;
};

struct RaiseAt {
  uint32_t pass;
  int sig;
};
std::vector<RaiseAt> testRaises() {
  std::vector<RaiseAt> out;
  const char* e = std::getenv("HF_TEST_RAISE");
  if (!e) return out;
  std::stringstream in(e);
  for (std::string item; std::getline(in, item, ',');) {
    const size_t colon = item.find(':');
    if (colon == std::string::npos) continue;
    const std::string name = item.substr(colon + 1);
    const int sig = name == "INT" ? SIGINT : name == "TERM" ? SIGTERM : 0;
    const long k = std::atol(item.substr(0, colon).c_str());
    if (sig && k > 0) out.push_back({uint32_t(k), sig});
  }
  return out;
}

// ------------------------------------------------------------------------------------------------
// Outputs

struct Progress {
  uint32_t reached = 0;  // samples begin..reached-1 are in the film
  std::string partial = "no";
};

Attributes outputAttributes(const Integrator& integ, const RenderOptions& opt, const RenderJob& job, const Progress& pr) {
  Attributes a;
  a.emplace_back(kAttrIntegrator, integ.describe());
  a.emplace_back(kAttrFilm, integ.film().description());
  a.emplace_back(kAttrScene, job.scenePath);
  a.emplace_back(kAttrSceneHash, job.sceneHash);
  a.emplace_back(kAttrSpp, std::to_string(pr.reached - job.samples.begin));
  a.emplace_back(kAttrSppRange, formatSampleRange({job.samples.begin, pr.reached}));
  a.emplace_back(kAttrSppRequested, formatSampleRange(job.samples));
  a.emplace_back(kAttrSeed, std::to_string(opt.seed));
  a.emplace_back(kAttrExposure, hexFloat(integ.film().scale()));
  a.emplace_back(kAttrPartial, pr.partial);
  return a;
}

// The film's image and extra outputs; returns the extra paths.
std::vector<std::string> writeOutputs(const Integrator& integ, const RenderOptions& opt, const RenderJob& job,
                                      const Progress& pr) {
  const Film& film = integ.film();
  film.finish();
  Image img = film.image();
  if (img.width != opt.width || img.height != opt.height || img.channels < 3)
    fail("integrator '" + integ.typeName() + "' returned a " + std::to_string(img.width) + "x" +
         std::to_string(img.height) + "x" + std::to_string(img.channels) + " image for a " + std::to_string(opt.width) +
         "x" + std::to_string(opt.height) + " render");
  // Never a NaN/Inf into a file: integrators must not produce them; if one does, report and zero it.
  size_t bad = 0;
  for (float& v : img.data)
    if (!std::isfinite(v)) v = 0, ++bad;
  if (bad)
    std::cerr << job.program << ": warning: integrator '" << integ.typeName() << "' produced " << bad
              << " non-finite pixel values (written as 0)\n";
  const bool exr = isExrPath(job.out);
  img = shapeChannels(img, job.channels, !exr);
  const Attributes attrs = outputAttributes(integ, opt, job, pr);
  img.attributes.insert(img.attributes.end(), attrs.begin(), attrs.end());
  if (exr && job.sampleRange && film.samples()) appendSumLayer(img, *film.samples(), film.channels());
  ExtraOutputOptions eo;
  eo.attributes = attrs;
  eo.sumLayer = job.sampleRange;
  // The image and every extra output are committed together, or none is (final, partial and
  // checkpoint images alike; scene_io/image/output_files.h).
  OutputFiles files;
  files.addImage(job.out, img, job.gamma);
  for (const auto& [path, extra] : film.extraOutputs(job.out, eo)) files.addImage(path, extra);
  std::vector<std::string> written = files.commit();
  return std::vector<std::string>(written.begin() + 1, written.end());
}

}  // namespace

// ------------------------------------------------------------------------------------------------

int runRender(const Scene& scene, Integrator& integ, RenderOptions opt, const RenderJob& job) {
  interrupt::installHandlers(job.program);
  const uint32_t begin = job.samples.begin, end = job.samples.end;
  opt.spp = int(end - begin);
  // The phases of the summary's `time` line (hydra_core/base/phase_times.h): the memory estimate
  // and the integrator's preparation are "prepare" (less its own "acceleration" and "M choice"),
  // the passes and the film's finishing "render", the outputs "write".
  std::optional<PhaseScope> phase(std::in_place, "prepare");
  checkMemory(scene, integ, opt, job);

  auto interruptedBeforeRendering = [&]() {
    const int sig = interrupt::stopSignal();
    std::fprintf(stderr, "%s: %s before the first pass finished: nothing rendered, nothing written\n", job.program,
                 sig == SIGTERM ? "SIGTERM" : "interrupted");
    return 128 + sig;
  };
  if (interrupt::stopRequested()) return interruptedBeforeRendering();
  integ.prepare(scene, opt);
  if (interrupt::stopRequested()) return interruptedBeforeRendering();
  phase.emplace("render");
  const bool progressive = integ.progressive();
  if (!progressive && begin != 0)
    fail("integrator '" + integ.typeName() + "' renders in one go (not progressively): --spp-range is not supported");
  if (progressive) integ.startFilm(opt);

  const uint64_t P = uint64_t(opt.width) * opt.height;
  const bool showProgress = !job.quiet && isatty(STDERR_FILENO);
  ProgressBar bar(P * (end - begin), showProgress);
  if (showProgress) opt.progress = [&bar](uint64_t n) { bar.add(n); };
  // Progress lines of the phases clear the bar's line first while it is drawn.
  struct BarSink {
    std::function<void(const std::string&)> sink;
    bool active = false;
    void restore() {
      if (active) PhaseTimes::setProgressSink(sink);
      active = false;
    }
    ~BarSink() { restore(); }
  } barSink;
  barSink.sink = PhaseTimes::progressSink();
  if (showProgress && barSink.sink) {
    PhaseTimes::setProgressSink([&bar, s = barSink.sink](const std::string& line) {
      bar.clearLine();
      s(line);
    });
    barSink.active = true;
  }

  // Passes of increasing spp over the whole image: 1 sample first (it measures the speed), then
  // each pass at most twice the previous one and about kPassSeconds long, so that a stop request
  // waits for at most about one pass. A time limit shortens the last passes to fit.
  constexpr double kPassSeconds = 1.0;
  RenderStats total;
  double passSeconds = 0;
  uint32_t s = begin, lastN = 0, passes = 0;
  bool timeStop = false;
  PassClock pclock(job.start);
  double lastCheckpoint = pclock.now();
  int checkpoints = 0;
  const std::vector<RaiseAt> raises = testRaises();
  if (!progressive) {
    // An integrator without progressive rendering: one go, not interruptible between passes.
    RenderStats st = integ.render(scene, opt);
    total = st;
    passSeconds = st.seconds;
    s = end;
    passes = 1;
  }
  while (s < end) {
    for (const RaiseAt& r : raises)
      if (r.pass == passes + 1) raise(r.sig);
    if (interrupt::stopRequested()) break;
    uint32_t n = 1;
    const double rate = passSeconds > 0 ? double(total.samples) / passSeconds : 0;  // pixel-samples/s
    if (lastN > 0 && rate > 0) {
      const double want = std::floor(rate * kPassSeconds / double(P));
      n = uint32_t(std::clamp(want, 1.0, 2.0 * lastN));
    } else if (lastN > 0) {
      n = 2 * lastN;
    }
    if (job.timeLimit > 0 && lastN > 0) {
      const double left = job.timeLimit - pclock.sinceStart();
      const double fit = rate > 0 ? std::floor(left * rate / double(P)) : 0;
      if (fit < 1) {
        timeStop = true;
        break;
      }
      n = uint32_t(std::min<double>(n, fit));
    }
    n = std::min(n, end - s);
    bar.setPass(s - begin);
    const double t0 = pclock.now();
    RenderStats st = integ.addSamples(scene, opt, s, s + n);
    pclock.passDone();
    passSeconds += pclock.now() - t0;
    total.samples += st.samples;
    total.rays += st.rays;
    total.prepareSeconds = st.prepareSeconds;
    s += n;
    lastN = n;
    ++passes;
    if (job.checkpoint > 0 && s < end && pclock.now() - lastCheckpoint >= job.checkpoint &&
        !interrupt::stopRequested()) {
      Progress pr;
      pr.reached = s;
      pr.partial = "checkpoint: " + std::to_string(s - begin) + " of " + std::to_string(end - begin) +
                   " samples per pixel";
      auto tc = clock::now();
      {
        PhaseScope w("write");
        writeOutputs(integ, opt, job, pr);
      }
      ++checkpoints;
      lastCheckpoint = pclock.now();
      if (!job.quiet) {
        bar.clearLine();
        std::fprintf(stderr, "%s: checkpoint: %u spp -> %s (%.2f s)\n", job.program, s - begin, job.out.c_str(),
                     secondsSince(tc));
      }
    }
  }
  bar.finish();
  barSink.restore();
  const int sig = interrupt::stopSignal();
  const uint32_t reached = s - begin, requested = end - begin;
  Progress pr;
  pr.reached = s;
  if (s < end) {
    char b[160];
    if (timeStop)
      std::snprintf(b, sizeof b, "time limit %.6g s: %u of %u samples per pixel", job.timeLimit, reached, requested);
    else
      std::snprintf(b, sizeof b, "interrupted (%s): %u of %u samples per pixel", sig == SIGTERM ? "SIGTERM" : "SIGINT",
                    reached, requested);
    pr.partial = b;
  }
  if (progressive) integ.film().finish();  // e.g. the deferred colour conversion: part of the render time
  phase.emplace("write");
  std::vector<std::string> extra = writeOutputs(integ, opt, job, pr);
  phase.reset();

  if (s < end)  // the partial state is part of the result: said even with --quiet
    std::fprintf(stderr, "%s: %s: wrote the partial image (%u of %u samples per pixel) to %s\n", job.program,
                 timeStop ? "time limit reached" : (sig == SIGTERM ? "SIGTERM" : "interrupted"), reached, requested,
                 job.out.c_str());
  if (!job.quiet) {
    PassReport r;
    r.begin = begin;
    r.end = end;
    r.reached = s;
    r.passes = passes;
    r.checkpoints = checkpoints;
    r.total = total;
    r.passSeconds = passSeconds;
    r.partial = pr.partial;
    r.extraOutputs = extra;
    printSummary(job, opt, integ, r);
  }
  if (s < end && !timeStop) return interrupt::kExitInterrupted;
  return 0;
}

}  // namespace hf::cli
