#include "simd.h"

#include <cstdlib>
#include <mutex>

namespace hf::fourier {

const char* simdLevelName(SimdLevel level) {
  switch (level) {
    case SimdLevel::Sse2: return "sse2";
    case SimdLevel::Avx2: return "avx2";
    case SimdLevel::Avx512: return "avx512";
  }
  return "?";
}

namespace {
#if defined(HF_FOURIER_WIDE_KERNELS)
struct CpuFlags {
  bool avx = false, avx2 = false, fma = false, f = false, vl = false, bw = false, dq = false;
  CpuFlags() {
    // libgcc's cpu model also checks that the OS saves the YMM / ZMM and mask state (XGETBV).
    __builtin_cpu_init();
    avx = __builtin_cpu_supports("avx");
    avx2 = __builtin_cpu_supports("avx2");
    fma = __builtin_cpu_supports("fma");
    f = __builtin_cpu_supports("avx512f");
    vl = __builtin_cpu_supports("avx512vl");
    bw = __builtin_cpu_supports("avx512bw");
    dq = __builtin_cpu_supports("avx512dq");
  }
};
const CpuFlags& cpuFlags() {
  static const CpuFlags f;
  return f;
}
#endif
}  // namespace

bool cpuSupports(SimdLevel level) {
  switch (level) {
    case SimdLevel::Sse2: return true;
#if defined(HF_FOURIER_WIDE_KERNELS)
    case SimdLevel::Avx2: return cpuFlags().avx2 && cpuFlags().fma;
    case SimdLevel::Avx512: {
      const CpuFlags& c = cpuFlags();
      return c.avx2 && c.fma && c.f && c.vl && c.bw && c.dq;
    }
#else
    default: return false;
#endif
  }
  return false;
}

SimdLevel bestSupportedLevel() {
  for (int l = kSimdLevelCount - 1; l > 0; --l)
    if (cpuSupports(SimdLevel(l))) return SimdLevel(l);
  return SimdLevel::Sse2;
}

const KernelTable* kernelsFor(SimdLevel level) {
  static KernelTable tables[kSimdLevelCount];
  static std::once_flag once[kSimdLevelCount];
  const int l = int(level);
  if (l < 0 || l >= kSimdLevelCount || !cpuSupports(level)) return nullptr;
  std::call_once(once[l], [&] {
    switch (level) {
      case SimdLevel::Sse2: fillKernelsSse2(tables[l]); break;
#if defined(HF_FOURIER_WIDE_KERNELS)
      case SimdLevel::Avx2: fillKernelsAvx2(tables[l]); break;
      case SimdLevel::Avx512:
        fillKernelsAvx512(tables[l]);
        // addScaled runs on vectors of 4..64 floats, a few times per bounce: the AVX2 loop (whole
        // 8-lane stores, one blend) beat the masked 512-bit loads and stores at every size up to 32
        // and tied at 64 (docs/benchmarks.md, "Coefficient kernels per SIMD level"), so the AVX-512 table has none of
        // its own (an AVX-512 CPU of this level runs AVX2+FMA).
        tables[l].addScaled = kernelsFor(SimdLevel::Avx2)->addScaled;
        break;
#else
      default: break;
#endif
    }
  });
  return &tables[l];
}

SimdSelection chooseSimdLevel(const char* e, SimdLevel best) {
  SimdSelection r;
  r.best = best;
  r.level = best;
  if (!e || !*e) return r;
  r.env = e;
  const std::string v = e;
  int want = -1;
  if (v == "sse2" || v == "baseline") want = 0;
  else if (v == "avx2") want = 1;
  else if (v == "avx512") want = 2;
  else if (v != "auto")
    r.note = "HF_SIMD='" + v + "' not understood (valid: sse2, baseline, avx2, avx512, auto); using the best level";
  if (want >= 0) {
    if (want <= int(best)) r.level = SimdLevel(want);
    else r.note = "HF_SIMD=" + v + " asks for a level this CPU cannot run; using " + simdLevelName(best);
  }
  return r;
}

const SimdSelection& simdSelection() {
  static const SimdSelection s = chooseSimdLevel(std::getenv("HF_SIMD"), bestSupportedLevel());
  return s;
}

const KernelTable& selectedKernels() { return *kernelsFor(simdSelection().level); }

std::string kernelSummary() {
  const SimdSelection& s = simdSelection();
  std::string r = simdLevelName(s.level);
  if (!s.env.empty()) r += std::string(" (HF_SIMD=") + s.env + "; best " + simdLevelName(s.best) + ")";
  else r += std::string(" (best of this CPU)");
  return r;
}

std::string cpuFeatureReport() {
  std::string r;
#if defined(HF_FOURIER_WIDE_KERNELS)
  const CpuFlags& c = cpuFlags();
  auto yn = [](bool b) { return b ? "yes" : "no"; };
  r += std::string("cpu features  sse2 yes, avx ") + yn(c.avx) + ", avx2 " + yn(c.avx2) + ", fma " + yn(c.fma) +
       ", avx512f " + yn(c.f) + ", avx512vl " + yn(c.vl) + ", avx512bw " + yn(c.bw) + ", avx512dq " + yn(c.dq) + "\n";
#else
  r += "cpu features  (not an x86-64 build: portable kernels only)\n";
#endif
  r += "levels        ";
  for (int l = 0; l < kSimdLevelCount; ++l) {
    if (l) r += ", ";
    r += std::string(simdLevelName(SimdLevel(l))) + (cpuSupports(SimdLevel(l)) ? " yes" : " no");
  }
  r += "\n";
  const SimdSelection& s = simdSelection();
  r += std::string("HF_SIMD       ") + (s.env.empty() ? "(unset: the best level)" : s.env) + "\n";
  r += std::string("in use        ") + simdLevelName(s.level) + " (kernels " + kernels().name + ")\n";
  if (!s.note.empty()) r += "note          " + s.note + "\n";
  r += "kernels       truncated product (M+1 = 1..64) and its prepared-operand form, addScaled (avx512: the "
       "avx2 one), zeroth-coefficient / linear-method colour (3 dot products), coefficient-texture bilinear "
       "blend, 1 nm grid projection, Russian-roulette series maximum (avx2 / avx512; sse2 in line); scaling "
       "is in line (sse2) at every level\n";
  return r;
}

}  // namespace hf::fourier
