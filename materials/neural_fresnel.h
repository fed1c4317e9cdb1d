// Neural Fresnel networks (docs/neural-fresnel.md): a small sine-activated MLP
// (hydra_fourier/sine_mlp.h) whose inputs are the angle and material parameters and whose outputs
// are the M+1 Fourier coefficients (convention P) of a reflectance / transmittance spectrum. It
// stands in for the per-angle (× thickness) coefficient tables of thin_film and rough_conductor:
//   <fresnel type="neural" loc="film.hfnn"/>
// and is trained by `hydra-fourier train-fresnel` (materials/neural_fresnel_train.h).
//
// NeuralFresnelStack   what a network is trained for: a thin-film stack (outside medium, layers,
//                      substrate; the TOP layer's thickness and real index are network inputs) or a
//                      conductor (η + ik); its reference spectra (Airy / complex Fresnel on the 1 nm
//                      grid, exactly what thin_film / rough_conductor evaluate).
// NeuralFresnelNetwork the weights file (format below), the reference forward pass and the fast one.
//
// Inputs: thin film: (cos θ, top-layer thickness [nm], top-layer η); conductor: (cos θ).
// Output blocks of M+1 coefficients: thin film R_ext (and, when transparent, T_ext, R_int, T_int,
// T with the radiance factor (η_o/η_i)² as thin_film's tables); conductor: F.
//
// Weights file (".hfnn", little-endian; version 1):
//   char[8]  magic "HFNFRESN"
//   u32      version (1)
//   u32      file size in bytes (all of it, checksum included)
//   u8       convention 'P', u8[3] zero
//   u32      coefficients M+1 (1..64)
//   u32      kind (1 thin film, 2 conductor)
//   u32      flags (bit 0: transparent)
//   u32      inputs D (thin film 3, conductor 1); u32 hidden layers L (1..8); u32 widths[L] (1..128)
//   u32      output blocks B (thin film 1 or 4, conductor 1); outputs = B·(M+1)
//   f64×2·D  input ranges [lo, hi]: the normalisation x' = 2(x − lo)/(hi − lo) − 1 (x' = 0 when lo = hi)
//   f64×2·O  output denormalisation: offset[O], scale[O] (out = offset + scale·y)
//   f64×2    ω0 of the first layer and of the hidden layers (information: the weights are folded)
//   u32      media count (thin film: 2 + layers, conductor 2), then per medium: f64 thickness nm,
//            f32×48 η, f32×48 k at 360, 370, ..., 830 nm (the top layer's η is the input: stored 0)
//   u64      seed; u32 steps; f64 final training loss (spectral RMS); f64 held-out RMS; f64 held-out max
//   u32      length, then that many bytes: the trainer's command line (UTF-8, no terminator)
//   f32      weights, layer by layer: W_l (out × in, row-major) then b_l, l = 1..L+1
//   u32      CRC-32 (IEEE 802.3, reflected, as zlib) of every byte before it
#pragma once
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "hydra_core/shading/material.h"
#include "hydra_fourier/coeffs.h"
#include "hydra_fourier/sine_mlp.h"

namespace hf {

struct NeuralFresnelStack {
  enum class Kind : uint32_t { ThinFilm = 1, Conductor = 2 };
  Kind kind = Kind::ThinFilm;
  bool transparent = false;  // thin film: R and T from both sides (4 output blocks)
  // Media on the 1 nm grid (fourier::kGridCount values): [0] outside (real), [1..L] layers top first,
  // [L+1] substrate. A conductor: {outside = 1, the metal}. media[1].eta/thickness of a thin film are
  // the network's inputs (ignored here).
  struct Medium {
    std::vector<double> eta, k;
    double thickness = 0;
  };
  std::vector<Medium> media;
  // What the material can reach (thin film): the top layer's thickness range (a thickness map's
  // [min, max], or the fixed thickness twice) and its index (etaConstant: one value at every
  // wavelength, which the network's scalar input needs).
  double dMin = 0, dMax = 0, eta = 0;
  bool etaConstant = true;
  int layerCount() const { return int(media.size()) - 2; }
  int blocks() const { return kind == Kind::ThinFilm && transparent ? 4 : 1; }
  int inputs() const { return kind == Kind::ThinFilm ? 3 : 1; }
  // The block's spectrum on the 1 nm grid at cos θ = mu (thin film: top-layer thickness d, index eta;
  // conductor: d, eta unused). Blocks: 0 R_ext, 1 T_ext, 2 R_int, 3 T_int (cos θ on the side of
  // incidence).
  void spectrum(int block, double mu, double d, double eta, double* out471) const;
  // R and T of one side at once (side 0 outside, 1 substrate); T includes (η_o/η_i)².
  void sideSpectra(int side, double mu, double d, double eta, double* R471, double* T471) const;
};

// The format's errors (bad magic, version, size, checksum, inconsistent header): what(), no location.
class NeuralFresnelFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class NeuralFresnelNetwork {
 public:
  static constexpr uint32_t kVersion = 1;
  static constexpr int kDescriptorSamples = 48;  // 360, 370, ..., 830 nm
  enum Input { kCos = 0, kThickness = 1, kFilmEta = 2 };

  struct MediumSummary {
    double thickness = 0;
    float eta[kDescriptorSamples] = {}, k[kDescriptorSamples] = {};
  };

  // Header
  int coefficients = 0;  // M+1
  NeuralFresnelStack::Kind kind = NeuralFresnelStack::Kind::ThinFilm;
  bool transparent = false;
  int blocks = 1;
  std::vector<double> inLo, inHi;  // per input
  double omegaFirst = 0, omegaHidden = 0;
  std::vector<MediumSummary> media;
  uint64_t seed = 0;
  uint32_t steps = 0;
  double trainLoss = 0, heldOutRms = 0, heldOutMax = 0;
  std::string command;
  fourier::SineMlp net;  // the weights (as stored: float values held in double)

  // Serialisation (toBytes rounds the weights to float; fromBytes throws NeuralFresnelFormatError).
  std::string toBytes() const;
  static NeuralFresnelNetwork fromBytes(const std::string& bytes);
  // Prepares the fast evaluator (called by fromBytes; call after changing net by hand).
  void prepare();
  // The stack summary of `s` as stored in the header (thin film: media[1].eta stored as 0).
  static std::vector<MediumSummary> summarize(const NeuralFresnelStack& s);
  // Compares this network's stack with `s`: "" when they match (η, k within 1e-4 relative at the 48
  // samples, fixed thicknesses within 1e-3 nm, same kind, layer count, transparency available),
  // else what differs.
  std::string mismatch(const NeuralFresnelStack& s) const;

  int inputs() const { return net.inputs(); }
  // The fast forward pass: `block`'s M+1 coefficients at the (clamped, see clampInputs) inputs;
  // out holds at least fourier::paddedSize(coefficients) floats, 16-byte aligned.
  void eval(int block, const float* x, float* out) const;
  // The fast evaluator (its evalAt runs the forward pass of a given SIMD level: tests, benchmarks).
  const fourier::SineMlpEvaluator& evaluator() const { return ev_; }
  // The scalar reference (double, std::sin) of the same weights: all blocks × (M+1) outputs.
  void evalReference(const double* x, double* out) const;
  // Inputs outside [lo, hi] are clamped to it (documented: only rounding can get there once the
  // material has checked its parameter ranges at load).
  void clampInputs(float* x) const;
  size_t memoryBytes() const { return ev_.memoryBytes(); }  // resident weights (padded floats)
  size_t parameterCount() const { return net.parameterCount(); }
  std::string describe() const;  // "thin film (transparent), 3 -> 32 -> 32 -> 4x12, 2,768 parameters"

 private:
  fourier::SineMlpEvaluator ev_;
  float loF_[8] = {}, hiF_[8] = {};  // inLo, inHi in float (prepare)
};

// Implemented by the materials that accept <fresnel type="neural"/> (thin_film, rough_conductor):
// the stack a network for them is trained for (train-fresnel reads it from a scene's material).
class NeuralFresnelSource {
 public:
  virtual ~NeuralFresnelSource() = default;
  virtual NeuralFresnelStack neuralFresnelStack() const = 0;
};

// Reads <fresnel type="neural" loc="…"/> of a material: the file through MaterialInput::readFile,
// parsed, and checked against the material's stack (kind, layers, media) and against the inputs
// the material can reach (thin film: thickness range, film index). Every problem is an error at
// the <fresnel> element naming the file and what is wrong. `who` = "thin_film 'name'".
std::shared_ptr<const NeuralFresnelNetwork> loadNeuralFresnel(MaterialInput& in, const std::string& who,
                                                              const NeuralFresnelStack& stack);
// Coefficient domain: the first n (≤ M+1) coefficients of `block` at inputs x, as a Coeffs of size n.
void neuralFresnelCoeffs(const NeuralFresnelNetwork& net, int block, const float* x, int n, fourier::Coeffs& out);
// Wavelength domain: the block's M-term series at `count` wavelengths, clamped to [0, upper]
// (1 for R and F; no upper bound, i.e. upper < 0, for T with its radiance factor).
void neuralFresnelChannels(const NeuralFresnelNetwork& net, int block, const float* x, const float* lambdas, int count,
                           float upper, float* out);
// prepareCoefficients: a render with more coefficients than the network has is an error at loc.
void checkNeuralCoefficients(const NeuralFresnelNetwork& net, int n, const SourceLoc& loc, const std::string& who,
                             const std::string& file);

// CRC-32 (IEEE 802.3 polynomial 0xEDB88320, reflected, initial and final xor 0xFFFFFFFF).
uint32_t crc32(const void* data, size_t size);

// The truncated series f(λ) = c₀ + 2 Σ_{k=1}^{n−1} c_k cos kφ(λ) at `count` wavelengths (λ clamped to
// 360..830 nm), vectorised across the wavelengths (Clenshaw). c holds n coefficients.
void evalSeriesAtWavelengths(const float* c, int n, const float* lambda, int count, float* out);

}  // namespace hf
