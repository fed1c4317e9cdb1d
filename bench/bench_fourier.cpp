// hydra_fourier micro-benchmarks: truncated product, XYZ conversion (three methods + MESE),
// MESE / bounded MESE prepare and evaluate, for M+1 = 4, 8, 12, 16, 24, 32.
// Run on an otherwise idle machine: ./build/bench/bench_fourier (docs/benchmarks.md)
#include <benchmark/benchmark.h>

#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "hydra_fourier/fourier.h"

using namespace hf::fourier;

namespace {
const ColorMatcher& cie() {
  static const ColorMatcher cm = [] {
    std::ifstream in(std::string(HF_SOURCE_DIR) + "/data/spectra/cmf/cie1931_2deg_xyz_1nm.csv");
    std::string line;
    std::getline(in, line);
    std::vector<double> x, y, z;
    while (std::getline(in, line)) {
      std::stringstream ss(line);
      std::string c;
      std::getline(ss, c, ',');
      std::getline(ss, c, ',');
      x.push_back(std::stod(c));
      std::getline(ss, c, ',');
      y.push_back(std::stod(c));
      std::getline(ss, c, ',');
      z.push_back(std::stod(c));
    }
    if (x.size() != size_t(kGridCount)) throw std::runtime_error("CMF table not found");
    return ColorMatcher(x.data(), y.data(), z.data());
  }();
  return cm;
}

// A smooth positive reflectance-like spectrum.
CoeffsD spectrum(int n, double shift) {
  return projectFunction(
      [&](double l) { return 0.3 + 0.25 * std::sin((l - 360 + shift) / 60.0) + 0.2 * std::exp(-std::pow((l - 520) / 30, 2)); },
      n);
}
}  // namespace

static void BM_Product(benchmark::State& st) {
  const int n = int(st.range(0));
  Coeffs a = spectrum(n, 0).cast<float>(), b = spectrum(n, 40).cast<float>();
  for (auto _ : st) {
    benchmark::DoNotOptimize(a);
    benchmark::DoNotOptimize(b);
    Coeffs p = product(a, b);
    benchmark::DoNotOptimize(p);
  }
}
BENCHMARK(BM_Product)->Arg(4)->Arg(8)->Arg(12)->Arg(16)->Arg(24)->Arg(32)->Arg(64);

// A chain of products (light *= reflectance), the transport use; latency-bound.
static void BM_ProductChain(benchmark::State& st) {
  const int n = int(st.range(0));
  Coeffs r = spectrum(n, 0).cast<float>(), l = Coeffs::constant(n, 1.0f);
  for (auto _ : st) {
    l = product(l, r);
    l.c[0] += 0.5f;  // keep it from decaying to denormals
    benchmark::DoNotOptimize(l);
  }
}
BENCHMARK(BM_ProductChain)->Arg(4)->Arg(8)->Arg(12)->Arg(16)->Arg(24)->Arg(32);

static void BM_ProductDouble(benchmark::State& st) {
  const int n = int(st.range(0));
  CoeffsD a = spectrum(n, 0), b = spectrum(n, 40);
  for (auto _ : st) {
    benchmark::DoNotOptimize(a);
    CoeffsD p = product(a, b);
    benchmark::DoNotOptimize(p);
  }
}
BENCHMARK(BM_ProductDouble)->Arg(12)->Arg(32);

static void BM_XyzZeroth(benchmark::State& st) {
  const int n = int(st.range(0));
  const ColorMatcher& cm = cie();
  Coeffs a = spectrum(n, 0).cast<float>();
  for (auto _ : st) {
    benchmark::DoNotOptimize(a);
    XYZf v = cm.xyzZeroth(a);
    benchmark::DoNotOptimize(v);
  }
}
BENCHMARK(BM_XyzZeroth)->Arg(4)->Arg(8)->Arg(12)->Arg(16)->Arg(24)->Arg(32);

static void BM_XyzLut(benchmark::State& st) {
  const int n = int(st.range(0));
  const ColorMatcher& cm = cie();
  CosineLut lut(cm, n);
  Coeffs a = spectrum(n, 0).cast<float>();
  for (auto _ : st) {
    benchmark::DoNotOptimize(a);
    XYZf v = lut.xyz(a);
    benchmark::DoNotOptimize(v);
  }
}
BENCHMARK(BM_XyzLut)->Arg(4)->Arg(8)->Arg(12)->Arg(16)->Arg(24)->Arg(32);

static void BM_XyzSeries(benchmark::State& st) {
  const int n = int(st.range(0));
  const ColorMatcher& cm = cie();
  Coeffs a = spectrum(n, 0).cast<float>();
  for (auto _ : st) {
    benchmark::DoNotOptimize(a);
    XYZf v = cm.xyzSeries(a);
    benchmark::DoNotOptimize(v);
  }
}
BENCHMARK(BM_XyzSeries)->Arg(4)->Arg(8)->Arg(12)->Arg(16)->Arg(24)->Arg(32);

static void BM_XyzMese(benchmark::State& st) {
  const int n = int(st.range(0));
  const ColorMatcher& cm = cie();
  CoeffsD a = spectrum(n, 0);
  for (auto _ : st) {
    benchmark::DoNotOptimize(a);
    XYZ v = cm.xyzMese(a);
    benchmark::DoNotOptimize(v);
  }
}
BENCHMARK(BM_XyzMese)->Arg(4)->Arg(8)->Arg(12)->Arg(16)->Arg(24)->Arg(32);

static void BM_MesePrepare(benchmark::State& st) {
  const int n = int(st.range(0));
  CoeffsD a = spectrum(n, 0);
  Mese m;
  for (auto _ : st) {
    benchmark::DoNotOptimize(a);
    m.prepare(a);
    benchmark::DoNotOptimize(m);
  }
}
BENCHMARK(BM_MesePrepare)->Arg(4)->Arg(8)->Arg(12)->Arg(16)->Arg(24)->Arg(32);

static void BM_MeseEval(benchmark::State& st) {
  const int n = int(st.range(0));
  Mese m(spectrum(n, 0));
  double l = 500;
  for (auto _ : st) {
    benchmark::DoNotOptimize(l);
    double v = m.eval(l);
    benchmark::DoNotOptimize(v);
  }
}
BENCHMARK(BM_MeseEval)->Arg(4)->Arg(8)->Arg(12)->Arg(16)->Arg(24)->Arg(32);

static void BM_BoundedMesePrepare(benchmark::State& st) {
  const int n = int(st.range(0));
  CoeffsD a = spectrum(n, 0);
  BoundedMese m;
  for (auto _ : st) {
    benchmark::DoNotOptimize(a);
    m.prepare(a);
    benchmark::DoNotOptimize(m);
  }
}
BENCHMARK(BM_BoundedMesePrepare)->Arg(4)->Arg(8)->Arg(12)->Arg(16)->Arg(24)->Arg(32);

static void BM_BoundedMeseEval(benchmark::State& st) {
  const int n = int(st.range(0));
  BoundedMese m(spectrum(n, 0));
  double l = 500;
  for (auto _ : st) {
    benchmark::DoNotOptimize(l);
    double v = m.eval(l);
    benchmark::DoNotOptimize(v);
  }
}
BENCHMARK(BM_BoundedMeseEval)->Arg(4)->Arg(8)->Arg(12)->Arg(16)->Arg(24)->Arg(32);

static void BM_EvalSeriesFloat(benchmark::State& st) {
  const int n = int(st.range(0));
  Coeffs a = spectrum(n, 0).cast<float>();
  double l = 500;
  for (auto _ : st) {
    benchmark::DoNotOptimize(l);
    float v = evalSeries(a, l);
    benchmark::DoNotOptimize(v);
  }
}
BENCHMARK(BM_EvalSeriesFloat)->Arg(4)->Arg(12)->Arg(32);

static void BM_ProjectTabulated(benchmark::State& st) {
  const int n = int(st.range(0));
  std::vector<double> l, v;
  for (int i = 0; i <= 94; ++i) l.push_back(360 + 5 * i), v.push_back(0.5 + 0.4 * std::sin(i * 0.3));
  for (auto _ : st) {
    CoeffsD c = projectTabulated(l.data(), v.data(), int(l.size()), n);
    benchmark::DoNotOptimize(c);
  }
}
BENCHMARK(BM_ProjectTabulated)->Arg(12)->Arg(32);

// ------------------------------------------------------------------ kernels per dispatch level
// Arguments: {level (0 sse2, 1 avx2, 2 avx512), M+1}. A level this CPU cannot run is reported as
// an error row ("cpu lacks ..."), not timed. The public entry points run the level chosen at
// start-up (HF_SIMD caps it; bench output's context names it).
static const KernelTable* levelOrSkip(benchmark::State& st) {
  const KernelTable* t = kernelsFor(SimdLevel(st.range(0)));
  if (!t) st.SkipWithError((std::string("cpu lacks ") + simdLevelName(SimdLevel(st.range(0)))).c_str());
  else st.SetLabel(t->name);
  return t;
}
static void levelArgs(benchmark::internal::Benchmark* b) {
  for (int l = 0; l < kSimdLevelCount; ++l)
    for (int n : {4, 8, 12, 16, 21, 24, 32, 64}) b->Args({l, n});
}

static void BM_ProductLevel(benchmark::State& st) {
  const KernelTable* t = levelOrSkip(st);
  if (!t) return;
  const int n = int(st.range(1));
  Coeffs a = spectrum(n, 0).cast<float>(), b = spectrum(n, 40).cast<float>(), p(n);
  for (auto _ : st) {
    benchmark::DoNotOptimize(a);
    benchmark::DoNotOptimize(b);
    t->product[paddedSize(n) >> 2](a.c, b.c, p.c);
    benchmark::DoNotOptimize(p);
  }
}
BENCHMARK(BM_ProductLevel)->Apply(levelArgs);

// The product with a prepared right operand (product_operand.h: the columns of b built once).
static void BM_ProductOperandLevel(benchmark::State& st) {
  const KernelTable* t = levelOrSkip(st);
  if (!t) return;
  const int n = int(st.range(1));
  Coeffs a = spectrum(n, 0).cast<float>(), p(n);
  const ProductOperand op(spectrum(n, 40).cast<float>());
  for (auto _ : st) {
    benchmark::DoNotOptimize(a);
    t->productColumns[paddedSize(n) >> 2](a.c, op.columns(), op.stride(), n, p.c);
    benchmark::DoNotOptimize(p);
  }
}
BENCHMARK(BM_ProductOperandLevel)->Apply(levelArgs);

// Latency: each product depends on the previous one (throughput *= reflectance along a path).
static void BM_ProductChainLevel(benchmark::State& st) {
  const KernelTable* t = levelOrSkip(st);
  if (!t) return;
  const int n = int(st.range(1));
  Coeffs r = spectrum(n, 0).cast<float>(), l = Coeffs::constant(n, 1.0f), q(n);
  for (auto _ : st) {
    t->product[paddedSize(n) >> 2](l.c, r.c, q.c);
    for (int k = 0; k < n; ++k) l.c[k] = q.c[k];
    l.c[0] += 0.5f;
    benchmark::DoNotOptimize(l);
  }
}
BENCHMARK(BM_ProductChainLevel)->Apply(levelArgs);

static void BM_Dot3Level(benchmark::State& st) {
  const KernelTable* t = levelOrSkip(st);
  if (!t) return;
  const int n = int(st.range(1));
  const ColorMatcher& cm = cie();
  Coeffs a = spectrum(n, 0).cast<float>();
  for (auto _ : st) {
    benchmark::DoNotOptimize(a);
    float o[3];
    t->dot3(cm.weightRowF(0), cm.weightRowF(1), cm.weightRowF(2), a.c, n, o);
    benchmark::DoNotOptimize(o);
  }
}
BENCHMARK(BM_Dot3Level)->Apply(levelArgs);

static void BM_AddScaledLevel(benchmark::State& st) {
  const KernelTable* t = levelOrSkip(st);
  if (!t) return;
  const int n = int(st.range(1));
  Coeffs a = spectrum(n, 0).cast<float>(), acc(n);
  for (auto _ : st) {
    benchmark::DoNotOptimize(a);
    t->addScaled(acc.c, a.c, 0.25f, n);
    benchmark::DoNotOptimize(acc);
  }
}
BENCHMARK(BM_AddScaledLevel)->Apply(levelArgs);

static void BM_Blend4Level(benchmark::State& st) {
  const KernelTable* t = levelOrSkip(st);
  if (!t) return;
  const int n = int(st.range(1));
  std::vector<float> tex(size_t(4) * n);
  for (size_t i = 0; i < tex.size(); ++i) tex[i] = 0.5f + 0.001f * float(i);
  const float w[4] = {0.1f, 0.2f, 0.3f, 0.4f};
  Coeffs out(n);
  for (auto _ : st) {
    benchmark::DoNotOptimize(tex.data());
    t->blend4(tex.data(), tex.data() + n, tex.data() + 2 * n, tex.data() + 3 * n, w, n, out.c);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_Blend4Level)->Apply(levelArgs);

static void BM_ProjectGridLevel(benchmark::State& st) {
  const KernelTable* t = levelOrSkip(st);
  if (!t) return;
  const int n = int(st.range(1));
  std::vector<double> v(kGridCount);
  for (int i = 0; i < kGridCount; ++i) v[i] = 0.5 + 0.4 * std::sin(i * 0.03);
  alignas(64) double out[kMaxCoeffs + 8];
  for (auto _ : st) {
    benchmark::DoNotOptimize(v.data());
    t->projectRows(v.data(), kGridCount, gridCosTable(), n, out);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_ProjectGridLevel)->Apply(levelArgs);

// Per-sample colour by each linear method's 3×(M+1) matrix (what the rgb framebuffer runs), on
// the selected level. Arguments: {method (0 series, 1 lut, 2 zeroth), M+1}.
static void BM_LinearColor(benchmark::State& st) {
  const ColorMethod m = ColorMethod(st.range(0));
  const int n = int(st.range(1));
  const LinearColor lc = linearColor(cie(), m, n);
  st.SetLabel(methodName(m));
  Coeffs a = spectrum(n, 0).cast<float>();
  for (auto _ : st) {
    benchmark::DoNotOptimize(a);
    XYZf v = lc.apply(a);
    benchmark::DoNotOptimize(v);
  }
}
BENCHMARK(BM_LinearColor)->ArgsProduct({{0, 1, 2}, {12, 21, 32}});

int main(int argc, char** argv) {
  benchmark::AddCustomContext("hf_simd", simdLevelName(kernels().level));
  benchmark::AddCustomContext("hf_simd_best", simdLevelName(bestSupportedLevel()));
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
