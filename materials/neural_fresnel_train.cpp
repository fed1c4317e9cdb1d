#include "materials/neural_fresnel_train.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "hydra_fourier/projection.h"

namespace hf {

namespace fo = hf::fourier;

namespace {

uint64_t mix64(uint64_t z) {  // SplitMix64's finaliser
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
double uniformOf(uint64_t seed, uint64_t stream, uint64_t index, uint64_t dim) {
  const uint64_t h = mix64(seed * 0x9E3779B97F4A7C15ull ^ mix64(stream * 0xD1B54A32D192ED03ull ^ mix64(index * 8 + dim)));
  return double(h >> 11) * (1.0 / 9007199254740992.0);
}
double radicalInverse(uint64_t i, int base) {
  double inv = 1.0 / base, f = inv, r = 0;
  while (i > 0) {
    r += f * double(i % base);
    i /= base;
    f *= inv;
  }
  return r;
}

bool thinFilm(const NeuralFresnelStack& s) { return s.kind == NeuralFresnelStack::Kind::ThinFilm; }

std::vector<double> lows(const NeuralFresnelStack& s, const NeuralFresnelTrainOptions& o) {
  if (!thinFilm(s)) return {0.0};
  return {0.0, o.dMin, o.etaMin};
}
std::vector<double> highs(const NeuralFresnelStack& s, const NeuralFresnelTrainOptions& o) {
  if (!thinFilm(s)) return {1.0};
  return {1.0, o.dMax, o.etaMax};
}

void checkOptions(const NeuralFresnelStack& s, const NeuralFresnelTrainOptions& o) {
  auto bad = [](const std::string& m) { throw std::invalid_argument(m); };
  if (o.coefficients < 1 || o.coefficients > fo::kMaxCoeffs) bad("coefficients must be 1..64");
  if (o.hidden.empty() || o.hidden.size() > 8) bad("1..8 hidden layers");
  for (int h : o.hidden)
    if (h < 1 || h > 128) bad("hidden widths must be 1..128");
  if (thinFilm(s)) {
    if (!(o.dMin >= 0) || !(o.dMax >= o.dMin)) bad("thickness range must satisfy 0 <= min <= max");
    if (!(o.etaMin > 0) || !(o.etaMax >= o.etaMin)) bad("film index range must satisfy 0 < min <= max");
    if (s.layerCount() < 1) bad("a thin-film network needs at least one layer");
  }
  if (o.samples < 1 || o.heldOut < 1 || o.steps < 1 || o.batch < 1) bad("samples, held-out, steps and batch must be >= 1");
  if (!(o.lr > 0) || !(o.lrEnd > 0)) bad("learning rates must be > 0");
}

}  // namespace

NeuralFresnelDataset makeNeuralFresnelDataset(const NeuralFresnelStack& s, const NeuralFresnelTrainOptions& o,
                                              size_t count, int stream) {
  checkOptions(s, o);
  NeuralFresnelDataset d;
  d.inputs = s.inputs();
  const int n = o.coefficients, B = s.blocks();
  d.outputs = B * n;
  d.x.assign(count * d.inputs, 0.0);
  d.y.assign(count * d.outputs, 0.0);
  const auto lo = lows(s, o), hi = highs(s, o);
  static const int kBases[3] = {2, 3, 5};
  double rot[3];
  for (int j = 0; j < 3; ++j) rot[j] = uniformOf(o.seed, 1000 + stream, 0, j);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, count, 16), [&](const tbb::blocked_range<size_t>& r) {
    std::vector<double> R(fo::kGridCount), T(fo::kGridCount);
    for (size_t i = r.begin(); i < r.end(); ++i) {
      double* x = &d.x[i * d.inputs];
      for (int j = 0; j < d.inputs; ++j) {
        double u = stream == 0 ? radicalInverse(i + 1, kBases[j]) + rot[j] : uniformOf(o.seed, stream, i, j);
        u -= std::floor(u);
        x[j] = lo[j] + (hi[j] - lo[j]) * u;
      }
      const double dd = d.inputs > 1 ? x[1] : 0.0, eta = d.inputs > 2 ? x[2] : 0.0;
      double* y = &d.y[i * d.outputs];
      for (int side = 0; side < (B == 4 ? 2 : 1); ++side) {
        s.sideSpectra(side, x[0], dd, eta, R.data(), B == 4 ? T.data() : nullptr);
        fo::CoeffsD cr = fo::projectGrid(R.data(), n);
        for (int k = 0; k < n; ++k) y[(2 * side) * n + k] = cr[k];
        if (B == 4) {
          fo::CoeffsD ct = fo::projectGrid(T.data(), n);
          for (int k = 0; k < n; ++k) y[(2 * side + 1) * n + k] = ct[k];
        }
      }
    }
  });
  return d;
}

double spectralRmsError(const double* out, const double* ref, int blocks, int n) {
  double s = 0;
  for (int b = 0; b < blocks; ++b)
    for (int k = 0; k < n; ++k) {
      const double e = out[b * n + k] - ref[b * n + k];
      s += (k == 0 ? 1.0 : 2.0) * e * e;
    }
  return std::sqrt(s / blocks);
}

NeuralFresnelErrors evaluateNeuralFresnel(const NeuralFresnelNetwork& net, const NeuralFresnelDataset& d) {
  const int n = net.coefficients, B = net.blocks;
  const size_t N = d.size();
  std::vector<double> per(N), perBlock(N * B);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, N, 64), [&](const tbb::blocked_range<size_t>& r) {
    std::vector<double> out(size_t(B) * n);
    for (size_t i = r.begin(); i < r.end(); ++i) {
      net.evalReference(&d.x[i * d.inputs], out.data());
      const double* ref = &d.y[i * d.outputs];
      per[i] = spectralRmsError(out.data(), ref, B, n);
      for (int b = 0; b < B; ++b) perBlock[i * B + b] = spectralRmsError(out.data() + b * n, ref + b * n, 1, n);
    }
  });
  NeuralFresnelErrors e;
  e.blockRms.assign(B, 0.0);
  double s = 0;
  for (size_t i = 0; i < N; ++i) {
    s += per[i] * per[i];
    e.max = std::max(e.max, per[i]);
    for (int b = 0; b < B; ++b) e.blockRms[b] += perBlock[i * B + b] * perBlock[i * B + b];
  }
  e.rms = N ? std::sqrt(s / N) : 0.0;
  for (double& v : e.blockRms) v = N ? std::sqrt(v / N) : 0.0;
  return e;
}

NeuralFresnelTrainResult trainNeuralFresnel(const NeuralFresnelStack& s, const NeuralFresnelTrainOptions& o,
                                            const std::function<void(const NeuralFresnelLossPoint&)>& progress) {
  checkOptions(s, o);
  using Clock = std::chrono::steady_clock;
  NeuralFresnelTrainResult res;
  const auto t0 = Clock::now();
  const NeuralFresnelDataset train = makeNeuralFresnelDataset(s, o, size_t(o.samples), 0);
  const NeuralFresnelDataset held = makeNeuralFresnelDataset(s, o, size_t(o.heldOut), 1);
  const auto t1 = Clock::now();
  res.dataSeconds = std::chrono::duration<double>(t1 - t0).count();

  const int D = train.inputs, O = train.outputs, n = o.coefficients, B = s.blocks();
  NeuralFresnelNetwork& net = res.network;
  net.coefficients = n;
  net.kind = s.kind;
  net.transparent = s.kind == NeuralFresnelStack::Kind::ThinFilm && s.transparent;
  net.blocks = B;
  net.inLo = lows(s, o);
  net.inHi = highs(s, o);
  net.omegaFirst = o.omegaFirst;
  net.omegaHidden = o.omegaHidden;
  net.media = NeuralFresnelNetwork::summarize(s);
  net.seed = o.seed;
  net.steps = uint32_t(o.steps);
  net.command = o.command;
  net.net = fo::SineMlp(D, o.hidden, O);
  fo::SineMlp& mlp = net.net;
  for (int i = 0; i < D; ++i) {
    mlp.inOffset[i] = 0.5 * (net.inLo[i] + net.inHi[i]);
    mlp.inScale[i] = net.inHi[i] > net.inLo[i] ? 2.0 / (net.inHi[i] - net.inLo[i]) : 0.0;
  }
  // Output normalisation: the training targets' mean and standard deviation per output (floored
  // at 1e-3 of the largest, so near-constant outputs are not blown up).
  const size_t N = train.size();
  double maxStd = 0;
  for (int k = 0; k < O; ++k) {
    double m = 0, q = 0;
    for (size_t i = 0; i < N; ++i) m += train.y[i * O + k];
    m /= double(N);
    for (size_t i = 0; i < N; ++i) q += (train.y[i * O + k] - m) * (train.y[i * O + k] - m);
    mlp.outOffset[k] = m;
    mlp.outScale[k] = std::sqrt(q / double(N));
    maxStd = std::max(maxStd, mlp.outScale[k]);
  }
  for (int k = 0; k < O; ++k) mlp.outScale[k] = std::max(mlp.outScale[k], 1e-3 * maxStd + 1e-12);
  mlp.initSiren(o.seed, o.omegaFirst, o.omegaHidden);

  // Normalised training data and loss weights (spectral MSE in raw units, mean over blocks).
  std::vector<double> xn(train.x.size()), tn(train.y.size()), wt(O);
  for (size_t i = 0; i < N; ++i) {
    for (int j = 0; j < D; ++j) xn[i * D + j] = (train.x[i * D + j] - mlp.inOffset[j]) * mlp.inScale[j];
    for (int k = 0; k < O; ++k) tn[i * O + k] = (train.y[i * O + k] - mlp.outOffset[k]) / mlp.outScale[k];
  }
  for (int k = 0; k < O; ++k) wt[k] = ((k % n) == 0 ? 1.0 : 2.0) / B * mlp.outScale[k] * mlp.outScale[k];

  // Learning-rate multipliers: the folded hidden layers train at ω0 × the rate (see sine_mlp.h).
  const size_t P = mlp.parameterCount();
  std::vector<double> lrScale(P, 1.0);
  for (int l = 0; l + 1 < mlp.layerCount(); ++l) {
    const double w = l == 0 ? o.omegaFirst : o.omegaHidden;
    const size_t begin = mlp.weightOffset(l), end = mlp.biasOffset(l) + size_t(mlp.layerOut(l));
    for (size_t p = begin; p < end; ++p) lrScale[p] = w;
  }

  constexpr int kChunk = 16;
  const int chunks = (o.batch + kChunk - 1) / kChunk;
  std::vector<std::vector<double>> chunkGrad(chunks, std::vector<double>(P, 0.0));
  std::vector<double> chunkLoss(chunks, 0.0), grad(P, 0.0);
  std::vector<size_t> batch(o.batch);
  fo::Adam adam(P);
  double lossSum = 0;
  int lossCount = 0;

  auto heldOutPoint = [&](int step, double lr) {
    NeuralFresnelErrors e = evaluateNeuralFresnel(net, held);
    NeuralFresnelLossPoint p;
    p.step = step;
    p.lr = lr;
    p.trainRms = lossCount ? std::sqrt(lossSum / lossCount) : e.rms;  // step 0: no training loss yet
    p.heldOutRms = e.rms;
    p.heldOutMax = e.max;
    p.seconds = std::chrono::duration<double>(Clock::now() - t1).count();
    res.curve.push_back(p);
    if (progress) progress(p);
    lossSum = 0;
    lossCount = 0;
  };

  heldOutPoint(0, o.lr);  // the initialised network: the start of the curve
  for (int step = 1; step <= o.steps; ++step) {
    const double f = o.steps > 1 ? double(step - 1) / double(o.steps - 1) : 0.0;
    const double lr = o.lr * std::pow(o.lrEnd / o.lr, f);
    for (int i = 0; i < o.batch; ++i)
      batch[i] = size_t(uniformOf(o.seed, 2, uint64_t(step), uint64_t(i) * 8 + 8) * double(N)) % N;
    const double scale = 1.0 / o.batch;
    tbb::parallel_for(tbb::blocked_range<int>(0, chunks, 1), [&](const tbb::blocked_range<int>& r) {
      fo::SineMlp::Workspace ws;
      mlp.makeWorkspace(ws);
      for (int c = r.begin(); c < r.end(); ++c) {
        std::vector<double>& g = chunkGrad[c];
        std::fill(g.begin(), g.end(), 0.0);
        double l = 0;
        for (int i = c * kChunk; i < std::min(o.batch, (c + 1) * kChunk); ++i)
          l += mlp.accumulateGradient(&xn[batch[i] * D], &tn[batch[i] * O], wt.data(), scale, g.data(), ws);
        chunkLoss[c] = l;
      }
    });
    std::fill(grad.begin(), grad.end(), 0.0);
    double loss = 0;
    for (int c = 0; c < chunks; ++c) {  // fixed order: independent of the thread count
      const std::vector<double>& g = chunkGrad[c];
      for (size_t p = 0; p < P; ++p) grad[p] += g[p];
      loss += chunkLoss[c];
    }
    lossSum += loss / o.batch;
    ++lossCount;
    adam.step(mlp.parameters().data(), grad.data(), lr, lrScale.data());
    if (step % std::max(1, o.logEvery) == 0 || step == o.steps) heldOutPoint(step, lr);
  }
  // Round to the stored precision, then the final errors of exactly what is written.
  for (double& v : mlp.parameters()) v = double(float(v));
  net.prepare();
  NeuralFresnelErrors e = evaluateNeuralFresnel(net, held);
  net.heldOutRms = e.rms;
  net.heldOutMax = e.max;
  net.trainLoss = res.curve.empty() ? 0.0 : res.curve.back().trainRms;
  res.trainSeconds = std::chrono::duration<double>(Clock::now() - t1).count();
  return res;
}

}  // namespace hf
