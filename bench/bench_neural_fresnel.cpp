// Microbenchmark of one Fresnel evaluation in the coefficient domain for the soap film of
// scenes/materials/neural_thin_film.xml (air | film η 1.33, thickness 100..600 nm | air):
//   BM_Table    the coefficient table look-up thin_film uses (AngleThicknessTable::eval, 180 angles ×
//               101 thicknesses, bilinear), one block (R)
//   BM_Network  the neural Fresnel forward pass (NeuralFresnelNetwork::eval through
//               neuralFresnelCoeffs, i.e. what thin_film calls): clamping, 3 -> H -> H -> M+1
//   BM_NetworkReference  the scalar double reference of the same weights (for scale)
//   BM_Airy     the exact evaluation: Airy at the 471 grid wavelengths + projection (what the table
//               and the network replace; the wavelength domain evaluates Airy only at 4-32 λ)
// Inputs: 4096 pre-drawn (cos θ, d) pairs, cycled. Networks: the shipped one, and every .hfnn given
// with --nets a.hfnn,b.hfnn (e.g. other widths).
//   ./build/bench/bench_neural_fresnel [--nets FILES] [--benchmark_repetitions=5]
// The forward pass and the table look-up run at the SIMD level in use (simd.h); HF_SIMD=sse2|avx2|avx512
// selects a lower one (scripts/measure_neural_fresnel.py runs every level the CPU has).
#include <benchmark/benchmark.h>

#include <cstring>
#include <fstream>
#include <random>
#include <sstream>

#include "hydra_fourier/projection.h"
#include "hydra_fourier/simd.h"
#include "materials/airy.h"
#include "materials/neural_fresnel.h"

using namespace hf;
namespace fo = hf::fourier;

namespace {

constexpr int kInputs = 4096;
constexpr double kEta = 1.33, kDMin = 100, kDMax = 600;

std::string slurp(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

struct Inputs {
  std::vector<float> cosT, d;
  Inputs() {
    std::mt19937 rng(42);
    std::uniform_real_distribution<float> u(0, 1);
    for (int i = 0; i < kInputs; ++i) cosT.push_back(0.02f + 0.98f * u(rng)), d.push_back(float(kDMin + (kDMax - kDMin) * u(rng)));
  }
};
const Inputs& inputs() {
  static Inputs in;
  return in;
}

AiryResult soapAiry(double lambda, double c, double d) {
  const Complex m[3] = {Complex(1.0), Complex(kEta), Complex(1.0)};
  const double t[3] = {0, d, 0};
  return airyStack(lambda, c, m, t, 3);
}

int coefficientsOf(const std::string& path) { return NeuralFresnelNetwork::fromBytes(slurp(path)).coefficients; }

const AngleThicknessTable& table(int n) {
  static std::map<int, AngleThicknessTable> tables;
  auto it = tables.find(n);
  if (it == tables.end()) {
    AngleThicknessTable t;
    const int K = int(std::ceil((kDMax - kDMin) / 5.0)) + 1;  // as thin_film: every <= 5 nm
    t.build([](double c, double l, double d) { return soapAiry(l, c, d).R; }, n, kDMin, kDMax, K);
    it = tables.emplace(n, std::move(t)).first;
  }
  return it->second;
}

void BM_Table(benchmark::State& st, int n) {
  const AngleThicknessTable& t = table(n);
  const Inputs& in = inputs();
  fo::Coeffs out(n);
  int i = 0;
  for (auto _ : st) {
    t.eval(in.cosT[i], in.d[i], out);
    benchmark::DoNotOptimize(out);
    i = (i + 1) & (kInputs - 1);
  }
  st.counters["bytes(4 blocks)"] = double(4 * t.memoryBytes());
}

void BM_Network(benchmark::State& st, std::shared_ptr<NeuralFresnelNetwork> net) {
  const Inputs& in = inputs();
  fo::Coeffs out(net->coefficients);
  int i = 0;
  for (auto _ : st) {
    const float x[3] = {in.cosT[i], in.d[i], float(kEta)};
    neuralFresnelCoeffs(*net, 0, x, net->coefficients, out);
    benchmark::DoNotOptimize(out);
    i = (i + 1) & (kInputs - 1);
  }
  st.counters["bytes"] = double(net->memoryBytes());
  st.counters["params"] = double(net->parameterCount());
}

void BM_NetworkReference(benchmark::State& st, std::shared_ptr<NeuralFresnelNetwork> net) {
  const Inputs& in = inputs();
  std::vector<double> out(size_t(net->blocks) * net->coefficients);
  int i = 0;
  for (auto _ : st) {
    const double x[3] = {in.cosT[i], in.d[i], kEta};
    net->evalReference(x, out.data());
    benchmark::DoNotOptimize(out.data());
    i = (i + 1) & (kInputs - 1);
  }
}

void BM_Airy(benchmark::State& st, int n) {
  const Inputs& in = inputs();
  std::vector<double> R(fo::kGridCount);
  int i = 0;
  for (auto _ : st) {
    for (int l = 0; l < fo::kGridCount; ++l) R[l] = soapAiry(fo::kLambdaMin + l, in.cosT[i], in.d[i]).R;
    fo::CoeffsD c = fo::projectGrid(R.data(), n);
    benchmark::DoNotOptimize(c);
    i = (i + 1) & (kInputs - 1);
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> nets = {std::string(HF_SOURCE_DIR) + "/scenes/materials/neural/soap_film.hfnn"};
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--nets") == 0 && i + 1 < argc) {
      std::stringstream ss(argv[++i]);
      for (std::string f; std::getline(ss, f, ',');) nets.push_back(f);
      continue;
    }
    rest.push_back(argv[i]);
  }
  int rc = int(rest.size());
  benchmark::Initialize(&rc, rest.data());
  // The level of the dispatched kernels (the forward pass, the table's blend): HF_SIMD caps it.
  benchmark::AddCustomContext("simd", fo::kernelSummary());
  const int n = coefficientsOf(nets[0]);
  benchmark::RegisterBenchmark(("Table/M+1=" + std::to_string(n)).c_str(), BM_Table, n);
  for (const std::string& f : nets) {
    auto net = std::make_shared<NeuralFresnelNetwork>(NeuralFresnelNetwork::fromBytes(slurp(f)));
    std::string name = net->describe();
    name = name.substr(name.find(", ") + 2);
    name = name.substr(0, name.find(','));
    benchmark::RegisterBenchmark(("Network/" + name).c_str(), BM_Network, net);
    benchmark::RegisterBenchmark(("NetworkReference/" + name).c_str(), BM_NetworkReference, net);
  }
  benchmark::RegisterBenchmark("Airy+projection", BM_Airy, n);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
