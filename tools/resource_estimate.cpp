#include "tools/resource_estimate.h"

#include <sys/resource.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include "hydra_core/base/error.h"
#include "hydra_core/film/film.h"
#include "hydra_core/shading/spectral_texture.h"
#include "tools/render_output.h"

namespace hf::cli {
namespace {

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

// What loading allocated: the meshes' arrays, and every texture once (RGB textures and spectral
// band stacks).
void loadedBytes(const Scene& scene, uint64_t& meshes, uint64_t& textures) {
  for (const Mesh& me : scene.meshes)
    meshes += me.positions.size() * 12 + me.normals.size() * 12 + me.tangents.size() * 12 + me.texcoords.size() * 8 +
              me.indices.size() * 4 + me.materialIds.size() * 4;
  std::set<const void*> seen;
  for (const auto& t : scene.textures)
    if (t && seen.insert(t.get()).second) textures += t->memoryBytes();
  for (const auto& t : scene.spectralTextures)
    if (t && seen.insert(t.get()).second) textures += t->memoryBytes();
}

}  // namespace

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

void checkMemory(const Scene& scene, const Integrator& integ, const RenderOptions& opt, const RenderJob& job) {
  MemoryEstimate est;
  integ.estimateMemory(scene, opt, est);
  const uint64_t P = uint64_t(opt.width) * opt.height;
  const bool exr = isExrPath(job.out);
  // The output image: the integrator's RGB image, its shaped copy and the writer's own copy (EXR:
  // float; 8-bit: bytes), plus the exact-sum layer of a split-render part.
  uint64_t outBytes = P * 4 * (3 + 4) + (exr ? P * 4 * 4 : P * 3);
  if (exr && job.sampleRange && integ.film().samples())
    outBytes += P * 4 * uint64_t(integ.film().channels().size() * kFixedChunks + 1) * 2;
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
  loadedBytes(scene, meshes, textures);
  m << "\n  (already loaded, not counted: meshes " << formatBytes(meshes) << ", textures " << formatBytes(textures)
    << ")";
  m << "\nA smaller image (-width/-height), fewer coefficients (-D coefficients=N) or --max-memory SIZE "
       "(to allow more) changes this.";
  failLines(m.str());
}

}  // namespace hf::cli
