// The exact film sums (hydra_core/base/exact_sum.h): ns per addFixed call of n channels on every
// level this CPU runs (scalar, avx2, avx512), and the per-pixel normalisation (fixedToDouble).
// Not a test: run on an idle machine, e.g.
//   build/bench/bench_exact_sum --benchmark_filter='AddFixed/.*/21'
#include <benchmark/benchmark.h>

#include <cstring>
#include <random>
#include <vector>

#include "hydra_core/base/exact_sum.h"

using namespace hf;

namespace {
// Radiance-like samples: positive and negative coefficients over a few binades.
std::vector<float> samples(size_t n) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-2.0f, 4.0f);
  std::vector<float> v(n);
  for (auto& x : v) x = u(rng);
  return v;
}

void addFixedAt(benchmark::State& st, const char* level) {
  const AddFixedFn fn = addFixedKernel(level);
  if (!fn) {
    st.SkipWithError("this CPU cannot run this level");
    return;
  }
  const int n = int(st.range(0));
  constexpr size_t kVectors = 256;  // different sample vectors, one pixel's sums
  const std::vector<float> v = samples(kVectors * 64);
  std::vector<FixedSum> sums(64, 0);
  size_t i = 0;
  for (auto _ : st) {
    fn(sums.data(), &v[(i++ % kVectors) * 64], n);
    benchmark::DoNotOptimize(sums.data());
    benchmark::ClobberMemory();
  }
  st.SetItemsProcessed(int64_t(st.iterations()) * n);
}

void toDouble(benchmark::State& st) {
  std::mt19937_64 rng(5);
  std::vector<FixedSum> s(1024);
  for (auto& x : s) x = (FixedSum(int64_t(rng() >> 20)) << 64) | FixedSum(uint64_t(rng()));
  size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(fixedToDouble(s[i++ & 1023]));
}
}  // namespace

BENCHMARK_CAPTURE(addFixedAt, scalar, "scalar")->Arg(3)->Arg(21)->Arg(32)->Arg(64);
BENCHMARK_CAPTURE(addFixedAt, avx2, "avx2")->Arg(3)->Arg(21)->Arg(32)->Arg(64);
BENCHMARK_CAPTURE(addFixedAt, avx512, "avx512")->Arg(3)->Arg(21)->Arg(32)->Arg(64);
BENCHMARK(toDouble);
BENCHMARK_MAIN();
