#include "tools/render_report.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "hydra_core/base/phase_times.h"
#include "hydra_fourier/simd.h"

namespace fs = std::filesystem;

namespace hf::cli {
namespace {

using clock = std::chrono::steady_clock;

double secondsSince(clock::time_point t) { return std::chrono::duration<double>(clock::now() - t).count(); }

std::string humanCount(double x) {
  char b[32];
  if (x >= 1e9) std::snprintf(b, sizeof b, "%.2f G", x / 1e9);
  else if (x >= 1e6) std::snprintf(b, sizeof b, "%.2f M", x / 1e6);
  else if (x >= 1e3) std::snprintf(b, sizeof b, "%.2f k", x / 1e3);
  else std::snprintf(b, sizeof b, "%.0f ", x);
  return b;
}

double peakMemoryMiB() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return double(ru.ru_maxrss) / 1024.0;  // Linux: kilobytes
}

}  // namespace

std::string timeLine(double wall, const std::vector<std::pair<std::string, double>>& recorded) {
  // The phases the command line and the integrators record, always listed and in this order, then
  // any other phase in the order it was first seen, then the time no phase covered.
  static const char* const kPhases[] = {"startup",  "load",    "textures", "acceleration",
                                        "M choice", "prepare", "render",   "write"};
  std::vector<std::pair<std::string, double>> phases;
  for (const char* p : kPhases) phases.emplace_back(p, 0.0);
  for (const auto& [name, s] : recorded) {
    auto it = std::find_if(phases.begin(), phases.end(), [&](const auto& q) { return q.first == name; });
    if (it == phases.end()) phases.emplace_back(name, s);
    else it->second += s;
  }
  double sum = 0;
  char b[64];
  std::snprintf(b, sizeof b, "%.2f s wall:", wall);
  std::string line = b;
  for (const auto& [name, s] : phases) {
    sum += s;
    std::snprintf(b, sizeof b, " %.2f ", s);
    line += b + name + ",";
  }
  const double other = wall - sum;  // >= 0: the phases are timed inside the wall time
  std::snprintf(b, sizeof b, " %.2f other", other < 0 && other > -0.005 ? 0.0 : other);
  return line + b;
}

void ProgressBar::loop() {
  auto t0 = clock::now();
  std::unique_lock<std::mutex> l(m_);
  while (!cv_.wait_for(l, std::chrono::milliseconds(200), [this] { return stop_; })) {
    double f = std::min(1.0, double(done_.load(std::memory_order_relaxed)) / double(total_));
    double el = secondsSince(t0);
    const int W = 32;
    int fill = int(f * W);
    std::string bar = std::string(fill, '#') + std::string(W - fill, '.');
    char eta[32] = "--";
    if (f > 0.005) std::snprintf(eta, sizeof eta, "%.0f s", el * (1.0 - f) / f);
    std::fprintf(stderr, "\r[%s] %5.1f%%  %u spp  %.0f s, ETA %s   ", bar.c_str(), 100.0 * f,
                 spp_.load(std::memory_order_relaxed), el, eta);
    std::fflush(stderr);
  }
}

void printSummary(const RenderJob& job, const RenderOptions& opt, const Integrator& integ, const PassReport& r) {
  const uint32_t begin = r.begin, s = r.reached, end = r.end, reached = s - begin, passes = r.passes;
  const RenderStats& total = r.total;
  const double passSeconds = r.passSeconds;
  auto absolute = [](const std::string& p) {
    std::error_code ec;
    fs::path q = fs::absolute(p, ec);
    return (ec ? fs::path(p) : q.lexically_normal()).string();
  };
  std::printf("scene        %s (%d x %d, %u spp)\n", job.scenePath.c_str(), opt.width, opt.height, reached);
  std::printf("integrator   %s\n", integ.describe().c_str());
  for (const std::string& l : integ.summary()) std::printf("%s\n", l.c_str());
  if (job.sampleRange || s < end)
    std::printf("samples      %u..%u of every pixel (%u spp%s), %u passes\n", begin, s - 1, reached,
                s < end ? (", stopped early: " + r.partial).c_str() : "", passes);
  else
    std::printf("samples      %u spp in %u passes\n", reached, passes);
  const double wall = job.startupSeconds + secondsSince(job.start);
  std::printf("time         %s\n", timeLine(wall, PhaseTimes::global().entries()).c_str());
  const double secs = std::max(passSeconds, 1e-9);
  std::printf("samples/s    %ssamples/s (%llu samples)\n", humanCount(double(total.samples) / secs).c_str(),
              (unsigned long long)total.samples);
  std::printf("rays/s       %srays/s (%llu rays)\n", humanCount(double(total.rays) / secs).c_str(),
              (unsigned long long)total.rays);
  std::printf("peak memory  %.1f MiB\n", peakMemoryMiB());
  std::printf("kernels      %s\n", fourier::kernelSummary().c_str());
  std::printf("output       %s\n", absolute(job.out).c_str());
  for (const auto& e : r.extraOutputs) std::printf("extra output %s\n", absolute(e).c_str());
  if (r.checkpoints) std::printf("checkpoints  %d\n", r.checkpoints);
  std::fflush(stdout);
}

}  // namespace hf::cli
