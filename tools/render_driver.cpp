// The render driver (render_driver.h; docs/cli.md "Progressive rendering, interrupts, time limits, checkpoints" and
// "Split renders and merging").
#include "render_driver.h"

#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>
#include <vector>

#include "hydra_core/base/error.h"
#include "hydra_core/film/film.h"
#include "hydra_core/base/interrupt.h"
#include "scene_io/image/output_files.h"
#include "hydra_core/shading/spectral_texture.h"
#include "hydra_fourier/simd.h"
#include "materials/coefficient_material.h"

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
// Progress bar (stderr, only when it is a terminal)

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
  void loop() {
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
  uint64_t total_;
  bool enabled_;
  std::atomic<uint64_t> done_{0};
  std::atomic<uint32_t> spp_{0};
  std::thread thread_;
  std::mutex m_;
  std::condition_variable cv_;
  bool stop_ = false;
};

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

// ------------------------------------------------------------------------------------------------
// Memory

// A "Key:   123 kB" line of a /proc file, in bytes (0 if absent).
uint64_t procKiB(const std::string& file, const std::string& key) {
  std::ifstream f(file);
  std::string line;
  while (std::getline(f, line))
    if (line.rfind(key + ":", 0) == 0) return std::strtoull(line.c_str() + key.size() + 1, nullptr, 10) * 1024;
  return 0;
}

bool readNumber(const std::string& file, uint64_t& v) {
  std::ifstream f(file);
  std::string s;
  if (!(f >> s) || s == "max") return false;
  char* end = nullptr;
  v = std::strtoull(s.c_str(), &end, 10);
  return end && *end == '\0';
}

std::string cgroupV2Dir() {
  std::ifstream f("/proc/self/cgroup");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("0::", 0) == 0) return "/sys/fs/cgroup" + line.substr(3);
  return {};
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
  a.emplace_back(kAttrFilm, integ.filmDescription());
  a.emplace_back(kAttrScene, job.scenePath);
  a.emplace_back(kAttrSceneHash, job.sceneHash);
  a.emplace_back(kAttrSpp, std::to_string(pr.reached - job.samples.begin));
  a.emplace_back(kAttrSppRange, formatSampleRange({job.samples.begin, pr.reached}));
  a.emplace_back(kAttrSppRequested, formatSampleRange(job.samples));
  a.emplace_back(kAttrSeed, std::to_string(opt.seed));
  a.emplace_back(kAttrExposure, hexFloat(integ.filmScale()));
  a.emplace_back(kAttrPartial, pr.partial);
  return a;
}

std::string lowerExt(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  for (char& c : e) c = char(std::tolower((unsigned char)c));
  return e;
}

// The image and the integrator's extra outputs; returns the extra paths.
std::vector<std::string> writeOutputs(Integrator& integ, const RenderOptions& opt, const RenderJob& job,
                                      const Progress& pr) {
  integ.finishFilm();
  Image img = integ.image();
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
  const bool exr = lowerExt(job.out) == ".exr";
  img = shapeChannels(img, job.channels, !exr);
  const Attributes attrs = outputAttributes(integ, opt, job, pr);
  img.attributes.insert(img.attributes.end(), attrs.begin(), attrs.end());
  if (exr && job.sampleRange && integ.film()) appendSumLayer(img, *integ.film(), integ.filmChannels());
  ExtraOutputOptions eo;
  eo.attributes = attrs;
  eo.sumLayer = job.sampleRange;
  // The image and every extra output are committed together, or none is (final, partial and
  // checkpoint images alike; scene_io/image/output_files.h).
  OutputFiles files;
  files.addImage(job.out, img, job.gamma);
  for (const auto& [path, extra] : integ.extraOutputs(job.out, eo)) files.addImage(path, extra);
  std::vector<std::string> written = files.commit();
  return std::vector<std::string>(written.begin() + 1, written.end());
}

void checkMemory(const Scene& scene, const Integrator& integ, const RenderOptions& opt, const RenderJob& job) {
  MemoryEstimate est;
  integ.estimateMemory(scene, opt, est);
  const uint64_t P = uint64_t(opt.width) * opt.height;
  const bool exr = lowerExt(job.out) == ".exr";
  // The output image: the integrator's RGB image, its shaped copy and the writer's own copy (EXR:
  // float; 8-bit: bytes), plus the exact-sum layer of a split-render part.
  uint64_t outBytes = P * 4 * (3 + 4) + (exr ? P * 4 * 4 : P * 3);
  if (exr && job.sampleRange && integ.film()) outBytes += P * 4 * uint64_t(integ.filmChannels().size() * kFixedChunks + 1) * 2;
  est.push_back({"output image " + std::to_string(opt.width) + "x" + std::to_string(opt.height) +
                     (exr ? " (float" + std::string(job.sampleRange ? ", with exact sums" : "") + ")" : " (8 bit)"),
                 outBytes});
  uint64_t total = 0;
  for (const auto& e : est) total += e.bytes;
  std::string source;
  uint64_t limit = job.maxMemory;
  if (limit) source = "--max-memory";
  else limit = availableMemory(&source);
  if (limit == 0 || total <= limit) return;
  std::sort(est.begin(), est.end(), [](const MemoryItem& a, const MemoryItem& b) { return a.bytes > b.bytes; });
  std::ostringstream m;
  m << "the render needs an estimated " << formatBytes(total) << " beyond the loaded scene, more than the "
    << formatBytes(limit) << " available (" << source << "); refused before allocating. Mostly "
    << est[0].what << ": " << formatBytes(est[0].bytes) << " (" << int(std::lround(100.0 * est[0].bytes / total))
    << " %).";
  for (const auto& e : est)
    if (e.bytes) m << "\n  " << formatBytes(e.bytes) << "  " << e.what;
  // What loading allocated already (inside the process, so outside `limit`): for the picture.
  uint64_t meshes = 0, textures = 0;
  for (const Mesh& me : scene.meshes)
    meshes += me.positions.size() * 12 + me.normals.size() * 12 + me.tangents.size() * 12 + me.texcoords.size() * 8 +
              me.indices.size() * 4 + me.materialIds.size() * 4;
  std::set<const void*> seen;
  for (const auto& t : scene.textures)
    if (t && seen.insert(t.get()).second) textures += t->memoryBytes();
  for (const auto& mat : scene.materials)
    if (auto* cm = dynamic_cast<const CoefficientMaterial*>(mat.get()))
      for (const SpectralParam& sp : cm->spectralParams())
        if (sp.hasTexture() && sp.texture().spectral && seen.insert(sp.texture().spectral.get()).second)
          textures += sp.texture().spectral->memoryBytes();
  m << "\n  (already loaded, not counted: meshes " << formatBytes(meshes) << ", textures " << formatBytes(textures)
    << ")";
  m << "\nA smaller image (-width/-height), fewer coefficients (-D coefficients=N) or --max-memory SIZE "
       "(to allow more) changes this.";
  failLines(m.str());
}

}  // namespace

// ------------------------------------------------------------------------------------------------

std::string formatBytes(uint64_t b) {
  char s[32];
  if (b >= (1ull << 30)) std::snprintf(s, sizeof s, "%.2f GiB", double(b) / double(1ull << 30));
  else if (b >= (1ull << 20)) std::snprintf(s, sizeof s, "%.1f MiB", double(b) / double(1ull << 20));
  else if (b >= 1024) std::snprintf(s, sizeof s, "%.1f KiB", double(b) / 1024.0);
  else std::snprintf(s, sizeof s, "%llu B", (unsigned long long)b);
  return s;
}

bool parseBytes(const std::string& s, uint64_t& bytes) {
  if (s.empty()) return false;
  char* end = nullptr;
  double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || !(v > 0) || !std::isfinite(v)) return false;
  std::string unit(end);
  for (char& c : unit) c = char(std::tolower((unsigned char)c));
  if (!unit.empty() && unit.back() == 'b') unit.pop_back();
  if (unit.size() == 2 && unit[1] == 'i') unit.pop_back();
  double mul = 1;
  if (unit.empty()) mul = 1;
  else if (unit == "k") mul = 1024.0;
  else if (unit == "m") mul = 1024.0 * 1024;
  else if (unit == "g") mul = 1024.0 * 1024 * 1024;
  else if (unit == "t") mul = 1024.0 * 1024 * 1024 * 1024;
  else return false;
  const double b = v * mul;
  if (b >= 1.8e19) return false;
  bytes = uint64_t(b);
  return bytes > 0;
}

uint64_t availableMemory(std::string* source) {
  uint64_t best = ~0ull;
  auto consider = [&](uint64_t v, const std::string& what) {
    if (v < best) {
      best = v;
      if (source) *source = what;
    }
  };
  if (uint64_t a = procKiB("/proc/meminfo", "MemAvailable")) consider(a, "MemAvailable in /proc/meminfo");
  // cgroup v2, then v1.
  const std::string cg = cgroupV2Dir();
  uint64_t lim = 0, used = 0;
  if (!cg.empty() && readNumber(cg + "/memory.max", lim)) {
    readNumber(cg + "/memory.current", used);
    consider(lim > used ? lim - used : 0, "the cgroup's memory.max");
  } else if (readNumber("/sys/fs/cgroup/memory/memory.limit_in_bytes", lim) && lim < (1ull << 60)) {
    readNumber("/sys/fs/cgroup/memory/memory.usage_in_bytes", used);
    consider(lim > used ? lim - used : 0, "the cgroup's memory.limit_in_bytes");
  }
  rlimit rl{};
  if (getrlimit(RLIMIT_AS, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY) {
    const uint64_t vm = procKiB("/proc/self/status", "VmSize");
    consider(rl.rlim_cur > vm ? rl.rlim_cur - vm : 0, "RLIMIT_AS (ulimit -v)");
  }
  if (getrlimit(RLIMIT_DATA, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY) {
    const uint64_t data = procKiB("/proc/self/status", "VmData");
    consider(rl.rlim_cur > data ? rl.rlim_cur - data : 0, "RLIMIT_DATA (ulimit -d)");
  }
  return best == ~0ull ? 0 : best;
}

int runRender(const Scene& scene, Integrator& integ, RenderOptions opt, const RenderJob& job) {
  interrupt::installHandlers(job.program);
  const uint32_t begin = job.samples.begin, end = job.samples.end;
  opt.spp = int(end - begin);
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
  const bool progressive = integ.progressive();
  if (!progressive && begin != 0)
    fail("integrator '" + integ.typeName() + "' renders in one go (not progressively): --spp-range is not supported");
  if (progressive) integ.startFilm(opt);

  const uint64_t P = uint64_t(opt.width) * opt.height;
  const bool showProgress = !job.quiet && isatty(STDERR_FILENO);
  ProgressBar bar(P * (end - begin), showProgress);
  if (showProgress) opt.progress = [&bar](uint64_t n) { bar.add(n); };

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
      writeOutputs(integ, opt, job, pr);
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
  auto tf = clock::now();
  if (progressive) integ.finishFilm();  // e.g. the deferred colour conversion: part of the render time
  const double finishSeconds = secondsSince(tf);
  std::vector<std::string> extra = writeOutputs(integ, opt, job, pr);

  if (s < end)  // the partial state is part of the result: said even with --quiet
    std::fprintf(stderr, "%s: %s: wrote the partial image (%u of %u samples per pixel) to %s\n", job.program,
                 timeStop ? "time limit reached" : (sig == SIGTERM ? "SIGTERM" : "interrupted"), reached, requested,
                 job.out.c_str());
  if (!job.quiet) {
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
                  s < end ? (", stopped early: " + pr.partial).c_str() : "", passes);
    else
      std::printf("samples      %u spp in %u passes\n", reached, passes);
    std::printf("time         %.2f s render, %.2f s prepare, %.2f s load\n", passSeconds + finishSeconds,
                total.prepareSeconds, job.loadSeconds);
    const double secs = std::max(passSeconds, 1e-9);
    std::printf("samples/s    %ssamples/s (%llu samples)\n", humanCount(double(total.samples) / secs).c_str(),
                (unsigned long long)total.samples);
    std::printf("rays/s       %srays/s (%llu rays)\n", humanCount(double(total.rays) / secs).c_str(),
                (unsigned long long)total.rays);
    std::printf("peak memory  %.1f MiB\n", peakMemoryMiB());
    std::printf("kernels      %s\n", fourier::kernelSummary().c_str());
    std::printf("output       %s\n", absolute(job.out).c_str());
    for (const auto& e : extra) std::printf("extra output %s\n", absolute(e).c_str());
    if (checkpoints) std::printf("checkpoints  %d\n", checkpoints);
    std::fflush(stdout);
  }
  if (s < end && !timeStop) return interrupt::kExitInterrupted;
  return 0;
}

}  // namespace hf::cli
