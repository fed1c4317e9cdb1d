// Run-time dispatch of the hot-path kernels (truncated product, addScaled, zeroth-coefficient
// colour, texture blend, grid projection) by instruction-set level.
//
// The binary is built for baseline x86-64 (SSE2). The AVX2+FMA and AVX-512 kernels live in their
// own translation units compiled with their own -m flags, and are only ever called on a CPU (and
// OS) that runs them. The level is chosen ONCE, at the first use: the best level this CPU
// supports, capped by the environment variable
//     HF_SIMD = sse2 | avx2 | avx512 | auto        (also "baseline" = sse2)
// (tests and comparisons force the baseline or any lower level with it; a level the CPU lacks
// falls back to the best it has, with a note). `hydra-fourier --cpu-features` prints the choice.
#pragma once
#include <string>

#include "kernel_table.h"

namespace hf::fourier {

const char* simdLevelName(SimdLevel level);  // "sse2", "avx2", "avx512"
// True when this CPU and OS can run the level (SSE2: always, on x86-64).
bool cpuSupports(SimdLevel level);
SimdLevel bestSupportedLevel();
// The kernel table of a level, or nullptr when this CPU cannot run it. Tables are built once.
const KernelTable* kernelsFor(SimdLevel level);

struct SimdSelection {
  SimdLevel level = SimdLevel::Sse2;  // the level in use
  SimdLevel best = SimdLevel::Sse2;   // the best this CPU supports
  std::string env;                    // the value of HF_SIMD ("" when unset)
  std::string note;                   // why the level differs from the request ("" when it does not)
};
// The rule: env = the value of HF_SIMD (nullptr: unset), best = what the CPU supports.
SimdSelection chooseSimdLevel(const char* env, SimdLevel best);
// The selection made at first use (reads HF_SIMD then).
const SimdSelection& simdSelection();
const KernelTable& selectedKernels();

// The active kernel table (chosen once; a function-local static, so it is safe to use from static
// initialisers of other translation units).
inline const KernelTable& kernels() {
  static const KernelTable& k = selectedKernels();
  return k;
}

// Several lines for `--cpu-features`: the CPU's relevant features, the levels it can run, the
// level in use and why, and the kernels that run.
std::string cpuFeatureReport();
// One line for render summaries, e.g. "avx512 (best avx512)" or "sse2 (HF_SIMD=sse2; best avx512)".
std::string kernelSummary();

}  // namespace hf::fourier
