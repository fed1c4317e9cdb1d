// What a render reports while and after it runs (docs/cli.md#output-and-summary): the progress bar
// on stderr and the summary on stdout.
#pragma once
#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "hydra_core/render/integrator.h"
#include "tools/render_driver.h"

namespace hf::cli {

// The progress bar (stderr, drawn only when enabled: stderr is a terminal and not --quiet).
class ProgressBar {
 public:
  ProgressBar(uint64_t total, bool enabled) : total_(std::max<uint64_t>(total, 1)), enabled_(enabled) {
    if (enabled_) thread_ = std::thread([this] { loop(); });
  }
  ~ProgressBar() { finish(); }
  void add(uint64_t n) { done_.fetch_add(n, std::memory_order_relaxed); }
  void setPass(uint32_t spp) { spp_.store(spp, std::memory_order_relaxed); }
  // Clears the bar's line (before printing a message); it is redrawn at the next tick.
  void clearLine() {
    if (!enabled_) return;
    std::lock_guard<std::mutex> l(m_);
    std::fprintf(stderr, "\r%*s\r", 78, "");
  }
  void finish() {
    if (!thread_.joinable()) return;
    {
      std::lock_guard<std::mutex> l(m_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
    std::fprintf(stderr, "\r%*s\r", 78, "");
    std::fflush(stderr);
  }

 private:
  void loop();
  uint64_t total_;
  bool enabled_;
  std::atomic<uint64_t> done_{0};
  std::atomic<uint32_t> spp_{0};
  std::thread thread_;
  std::mutex m_;
  std::condition_variable cv_;
  bool stop_ = false;
};

// How the pass loop went, for the summary.
struct PassReport {
  uint32_t begin = 0, end = 0;  // the samples asked for, begin..end-1
  uint32_t reached = 0;         // the samples rendered, begin..reached-1
  uint32_t passes = 0;
  int checkpoints = 0;
  RenderStats total;            // summed over the passes
  double passSeconds = 0;       // the passes' own seconds (the rates' denominator)
  std::string partial;          // why and where it stopped ("" when it did not stop early)
  std::vector<std::string> extraOutputs;
};

// The summary's `time` line after "time": "12.31 s wall: 0.92 load, 1.20 textures, ..., 0.15 other"
// (docs/cli.md#output-and-summary): the wall time and the seconds of every phase, `other` being the
// wall time no phase covered.
std::string timeLine(double wall, const std::vector<std::pair<std::string, double>>& phases);

// The summary (stdout): scene, integrator, samples, time, rates, memory, kernels, outputs.
void printSummary(const RenderJob& job, const RenderOptions& opt, const Integrator& integ, const PassReport& r);

}  // namespace hf::cli
