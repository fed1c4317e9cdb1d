// Training of neural Fresnel networks (materials/neural_fresnel.h), the engine of
// `hydra-fourier train-fresnel` (docs/neural-fresnel.md):
//  1. reference data from the exact model of the stack (Airy thin film over cos θ, top-layer
//     thickness and top-layer index; complex conductor Fresnel over cos θ), each spectrum on the
//     1 nm grid projected to M+1 coefficients with the library's trapezoid rule
//     (fourier::projectGrid, the projection of the coefficient tables). Training inputs: a Halton
//     sequence (bases 2, 3, 5) with a Cranley–Patterson rotation from the seed; held-out inputs:
//     independent uniform random points (another stream of the seed);
//  2. Adam on mini-batches drawn with replacement, learning rate decaying exponentially from `lr`
//     to `lrEnd`; the loss is the spectral mean square error of the truncated spectra, averaged over
//     the output blocks: Σ_k w_k Δc_k² with w₀ = 1, w_k = 2 (Parseval for convention P), i.e. the
//     mean over 360–830 nm of (f_net − f_ref)² of the two M-term series (docs/math.md (16.2));
//  3. parallel over the mini-batch with TBB in fixed chunks whose gradients are summed in chunk
//     order, so the result is the same for any thread count: training is deterministic for a seed
//     (on one build and machine: libm's sin/cos are part of the arithmetic).
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "materials/neural_fresnel.h"

namespace hf {

struct NeuralFresnelTrainOptions {
  int coefficients = 12;            // M+1
  std::vector<int> hidden = {32, 32};
  double dMin = 0, dMax = 0;        // top-layer thickness range (nm); thin film only
  double etaMin = 0, etaMax = 0;    // top-layer index range; thin film only
  int samples = 16384;              // training set
  int heldOut = 2048;               // held-out set
  int steps = 20000;
  int batch = 256;
  double lr = 2e-3, lrEnd = 2e-5;
  double omegaFirst = 6.0, omegaHidden = 30.0;  // SIREN ω0 of the first and the hidden layers
  uint64_t seed = 1;
  int logEvery = 250;               // held-out evaluation and progress every N steps (and the last)
  std::string command;              // recorded in the file
};

struct NeuralFresnelLossPoint {
  int step = 0;
  double lr = 0;
  double trainRms = 0;     // sqrt of the mean training loss since the previous point
  double heldOutRms = 0;   // spectral RMS error on the held-out set (double weights)
  double heldOutMax = 0;   // its maximum over the held-out samples
  double seconds = 0;      // since the start of training
};

// Inputs (raw: cos θ [, d nm, η]) and target coefficients (blocks × (M+1)) of `count` samples.
struct NeuralFresnelDataset {
  int inputs = 0, outputs = 0;
  std::vector<double> x, y;
  size_t size() const { return inputs ? x.size() / inputs : 0; }
};

// stream 0: the training set (rotated Halton), 1: the held-out set (uniform random).
NeuralFresnelDataset makeNeuralFresnelDataset(const NeuralFresnelStack& s, const NeuralFresnelTrainOptions& o,
                                              size_t count, int stream);

// Per-sample spectral RMS error sqrt(mean over blocks of (Δc₀² + 2 Σ Δc_k²)) of `out` against `ref`
// (blocks × n each).
double spectralRmsError(const double* out, const double* ref, int blocks, int n);

struct NeuralFresnelErrors {
  double rms = 0, max = 0;       // over the set: sqrt(mean of squares) and max of the per-sample error
  std::vector<double> blockRms;  // per block
};
// Error of the network's reference forward pass (double; the stored float weights) on a data set.
NeuralFresnelErrors evaluateNeuralFresnel(const NeuralFresnelNetwork& net, const NeuralFresnelDataset& d);

struct NeuralFresnelTrainResult {
  NeuralFresnelNetwork network;  // weights rounded to float (as stored), evaluator prepared
  std::vector<NeuralFresnelLossPoint> curve;
  double dataSeconds = 0, trainSeconds = 0;
};

// progress (optional) is called at every loss point, from the calling thread.
NeuralFresnelTrainResult trainNeuralFresnel(const NeuralFresnelStack& s, const NeuralFresnelTrainOptions& o,
                                            const std::function<void(const NeuralFresnelLossPoint&)>& progress = {});

}  // namespace hf
