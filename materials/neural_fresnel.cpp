#include "materials/neural_fresnel.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "hydra_core/base/error.h"
#include "materials/airy.h"
#include "materials/fresnel.h"

namespace hf {

namespace fo = hf::fourier;

// ------------------------------------------------------------------ reference spectra

void NeuralFresnelStack::sideSpectra(int side, double mu, double d, double eta, double* R, double* T) const {
  if (kind == Kind::Conductor) {
    const Medium& m = media.back();
    const float c = float(std::max(1e-6, std::min(mu, 1.0)));
    for (int i = 0; i < fo::kGridCount; ++i) {
      R[i] = fresnelConductor(c, float(m.eta[i]), float(m.k[i]));
      if (T) T[i] = 0;
    }
    return;
  }
  // The thin_film material's media order (materials/thin_film.cpp ThinFilm::media): from the
  // outside ext, layers top first, substrate; from the substrate side the reverse, with the
  // substrate's real index as the incident medium. The top layer has thickness d and index eta
  // (+ its own k).
  const int L = layerCount(), count = L + 2;
  const bool outside = side == 0;
  std::vector<Complex> m(count);
  std::vector<double> t(count, 0.0);
  const double c = std::max(1e-3, std::min(mu, 1.0));  // as the tables (AngleThicknessTable::nodeCos)
  for (int i = 0; i < fo::kGridCount; ++i) {
    for (int j = 0; j < L; ++j) {
      const Medium& layer = media[1 + j];
      const int dst = outside ? j + 1 : L - j;
      m[dst] = Complex(j == 0 ? eta : layer.eta[i], layer.k[i]);
      t[dst] = j == 0 ? d : layer.thickness;
    }
    const Complex sub(media.back().eta[i], media.back().k[i]);
    m[0] = outside ? Complex(media[0].eta[i]) : Complex(sub.real());
    m[L + 1] = outside ? sub : Complex(media[0].eta[i]);
    AiryResult r = airyStack(fo::kLambdaMin + i, c, m.data(), t.data(), count);
    const double ratio = m[0].real() / m[count - 1].real();  // η_o / η_i, as ThinFilm::airyOf
    R[i] = r.R;
    if (T) T[i] = r.T * ratio * ratio;
  }
}

void NeuralFresnelStack::spectrum(int block, double mu, double d, double eta, double* out) const {
  double other[fo::kGridCount];
  const int side = block / 2;
  if (block % 2 == 0) sideSpectra(side, mu, d, eta, out, nullptr);
  else sideSpectra(side, mu, d, eta, other, out);
}

// ------------------------------------------------------------------ CRC-32

uint32_t crc32(const void* data, size_t size) {
  static const auto table = [] {
    std::vector<uint32_t> t(256);
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  uint32_t c = 0xFFFFFFFFu;
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < size; ++i) c = table[(c ^ p[i]) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

// ------------------------------------------------------------------ the file format

namespace {

constexpr char kMagic[8] = {'H', 'F', 'N', 'F', 'R', 'E', 'S', 'N'};
constexpr int kMaxHiddenLayers = 8, kMaxWidth = 128, kMaxMedia = 66;

class Writer {
 public:
  std::string s;
  void raw(const void* p, size_t n) { s.append(static_cast<const char*>(p), n); }
  void u8(uint8_t v) { s.push_back(char(v)); }
  void u32(uint32_t v) {
    for (int i = 0; i < 4; ++i) u8(uint8_t(v >> (8 * i)));
  }
  void u64(uint64_t v) {
    for (int i = 0; i < 8; ++i) u8(uint8_t(v >> (8 * i)));
  }
  void f32(float v) {
    uint32_t b;
    std::memcpy(&b, &v, 4);
    u32(b);
  }
  void f64(double v) {
    uint64_t b;
    std::memcpy(&b, &v, 8);
    u64(b);
  }
};

class Reader {
 public:
  Reader(const std::string& s, size_t end) : s_(s), end_(end) {}
  void need(size_t n, const char* what) {
    if (pos_ + n > end_)
      throw NeuralFresnelFormatError(std::string("truncated: the file ends inside ") + what + " (byte " +
                                     std::to_string(pos_) + ")");
  }
  uint8_t u8(const char* what) {
    need(1, what);
    return uint8_t(s_[pos_++]);
  }
  uint32_t u32(const char* what) {
    need(4, what);
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= uint32_t(uint8_t(s_[pos_ + i])) << (8 * i);
    pos_ += 4;
    return v;
  }
  uint64_t u64(const char* what) {
    need(8, what);
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= uint64_t(uint8_t(s_[pos_ + i])) << (8 * i);
    pos_ += 8;
    return v;
  }
  float f32(const char* what) {
    uint32_t b = u32(what);
    float v;
    std::memcpy(&v, &b, 4);
    if (!std::isfinite(v)) throw NeuralFresnelFormatError(std::string("non-finite number in ") + what);
    return v;
  }
  double f64(const char* what) {
    uint64_t b = u64(what);
    double v;
    std::memcpy(&v, &b, 8);
    if (!std::isfinite(v)) throw NeuralFresnelFormatError(std::string("non-finite number in ") + what);
    return v;
  }
  std::string bytes(size_t n, const char* what) {
    need(n, what);
    std::string r = s_.substr(pos_, n);
    pos_ += n;
    return r;
  }
  size_t pos() const { return pos_; }

 private:
  const std::string& s_;
  size_t end_, pos_ = 0;
};

double descriptorLambda(int i) { return fo::kLambdaMin + 10.0 * i; }

const char* kindName(NeuralFresnelStack::Kind k) {
  return k == NeuralFresnelStack::Kind::Conductor ? "conductor" : "thin film";
}

}  // namespace

std::vector<NeuralFresnelNetwork::MediumSummary> NeuralFresnelNetwork::summarize(const NeuralFresnelStack& s) {
  std::vector<MediumSummary> r(s.media.size());
  for (size_t m = 0; m < s.media.size(); ++m) {
    const bool input = s.kind == NeuralFresnelStack::Kind::ThinFilm && m == 1;  // the trained layer
    r[m].thickness = input ? 0.0 : s.media[m].thickness;
    for (int i = 0; i < kDescriptorSamples; ++i) {
      const int g = int(std::lround(descriptorLambda(i) - fo::kLambdaMin));
      r[m].eta[i] = input ? 0.0f : float(s.media[m].eta[g]);
      r[m].k[i] = float(s.media[m].k[g]);
    }
  }
  return r;
}

std::string NeuralFresnelNetwork::mismatch(const NeuralFresnelStack& s) const {
  if (s.kind != kind)
    return std::string("the network is for a ") + kindName(kind) + ", the material is a " + kindName(s.kind);
  if (s.kind == NeuralFresnelStack::Kind::ThinFilm && s.transparent && !transparent)
    return "the network was trained for an opaque film (R only); this film is transparent (needs R and T)";
  if (s.media.size() != media.size()) {
    if (kind == NeuralFresnelStack::Kind::ThinFilm)
      return "the network was trained for " + std::to_string(int(media.size()) - 2) + " layer(s), the film has " +
             std::to_string(s.layerCount());
    return "the network's stack has " + std::to_string(media.size()) + " media, the material " +
           std::to_string(s.media.size());
  }
  const auto mine = summarize(s);
  auto mediumName = [&](size_t m) -> std::string {
    if (m == 0) return "the outside medium (ext_ior)";
    if (m + 1 == media.size()) return kind == NeuralFresnelStack::Kind::Conductor ? "the conductor" : "the substrate";
    return "layer " + std::to_string(m - 1);
  };
  char buf[256];
  for (size_t m = 0; m < media.size(); ++m) {
    if (std::abs(mine[m].thickness - media[m].thickness) > 1e-3) {
      std::snprintf(buf, sizeof buf, "%s: thickness %.6g nm, the network was trained for %.6g nm", mediumName(m).c_str(),
                    mine[m].thickness, media[m].thickness);
      return buf;
    }
    for (int i = 0; i < kDescriptorSamples; ++i)
      for (int q = 0; q < 2; ++q) {
        const float a = q == 0 ? mine[m].eta[i] : mine[m].k[i], b = q == 0 ? media[m].eta[i] : media[m].k[i];
        if (std::abs(a - b) > 1e-4f * std::max(1.0f, std::abs(b))) {
          std::snprintf(buf, sizeof buf, "%s: %s = %.6g at %.0f nm, the network was trained for %.6g",
                        mediumName(m).c_str(), q == 0 ? "eta" : "k", a, descriptorLambda(i), b);
          return buf;
        }
      }
  }
  return "";
}

std::string NeuralFresnelNetwork::toBytes() const {
  Writer w;
  w.raw(kMagic, 8);
  w.u32(kVersion);
  w.u32(0);  // file size, patched below
  w.u8('P');
  w.u8(0), w.u8(0), w.u8(0);
  w.u32(uint32_t(coefficients));
  w.u32(uint32_t(kind));
  w.u32(transparent ? 1u : 0u);
  w.u32(uint32_t(net.inputs()));
  w.u32(uint32_t(net.hidden().size()));
  for (int h : net.hidden()) w.u32(uint32_t(h));
  w.u32(uint32_t(blocks));
  for (int i = 0; i < net.inputs(); ++i) w.f64(inLo[i]), w.f64(inHi[i]);
  for (int o = 0; o < net.outputs(); ++o) w.f64(net.outOffset[o]);
  for (int o = 0; o < net.outputs(); ++o) w.f64(net.outScale[o]);
  w.f64(omegaFirst);
  w.f64(omegaHidden);
  w.u32(uint32_t(media.size()));
  for (const MediumSummary& m : media) {
    w.f64(m.thickness);
    for (int i = 0; i < kDescriptorSamples; ++i) w.f32(m.eta[i]);
    for (int i = 0; i < kDescriptorSamples; ++i) w.f32(m.k[i]);
  }
  w.u64(seed);
  w.u32(steps);
  w.f64(trainLoss);
  w.f64(heldOutRms);
  w.f64(heldOutMax);
  w.u32(uint32_t(command.size()));
  w.raw(command.data(), command.size());
  for (double v : net.parameters()) w.f32(float(v));
  const uint32_t size = uint32_t(w.s.size() + 4);
  for (int i = 0; i < 4; ++i) w.s[12 + i] = char(uint8_t(size >> (8 * i)));
  w.u32(crc32(w.s.data(), w.s.size()));
  return w.s;
}

NeuralFresnelNetwork NeuralFresnelNetwork::fromBytes(const std::string& bytes) {
  if (bytes.size() < 8 || std::memcmp(bytes.data(), kMagic, 8) != 0)
    throw NeuralFresnelFormatError("not a neural Fresnel network (the file does not start with \"HFNFRESN\")");
  if (bytes.size() < 16)
    throw NeuralFresnelFormatError("truncated: " + std::to_string(bytes.size()) + " bytes, the header alone needs 16");
  Reader hdr(bytes, bytes.size());
  hdr.bytes(8, "the magic");
  const uint32_t version = hdr.u32("the version");
  if (version != kVersion)
    throw NeuralFresnelFormatError("format version " + std::to_string(version) + "; this build reads version " +
                                   std::to_string(kVersion) + " (retrain with hydra-fourier train-fresnel)");
  const uint32_t size = hdr.u32("the file size");
  if (bytes.size() < size)
    throw NeuralFresnelFormatError("truncated: " + std::to_string(bytes.size()) + " bytes, the header says " +
                                   std::to_string(size));
  if (bytes.size() > size || size < 20)
    throw NeuralFresnelFormatError(std::to_string(bytes.size()) + " bytes, the header says " + std::to_string(size) +
                                   " (trailing data or a damaged header)");
  const uint32_t stored = uint32_t(uint8_t(bytes[size - 4])) | uint32_t(uint8_t(bytes[size - 3])) << 8 |
                          uint32_t(uint8_t(bytes[size - 2])) << 16 | uint32_t(uint8_t(bytes[size - 1])) << 24;
  const uint32_t computed = crc32(bytes.data(), size - 4);
  if (stored != computed) {
    char b[128];
    std::snprintf(b, sizeof b, "checksum mismatch (stored CRC-32 %08x, computed %08x): the file is corrupt", stored,
                  computed);
    throw NeuralFresnelFormatError(b);
  }
  Reader r(bytes, size - 4);
  r.bytes(16, "the header");
  NeuralFresnelNetwork n;
  if (r.u8("the convention") != 'P') throw NeuralFresnelFormatError("coefficient convention is not 'P'");
  r.bytes(3, "the header");
  n.coefficients = int(r.u32("the coefficient count"));
  if (n.coefficients < 1 || n.coefficients > fo::kMaxCoeffs)
    throw NeuralFresnelFormatError("coefficient count " + std::to_string(n.coefficients) + " is outside 1..64");
  const uint32_t kind = r.u32("the kind");
  if (kind != 1 && kind != 2) throw NeuralFresnelFormatError("unknown kind " + std::to_string(kind));
  n.kind = NeuralFresnelStack::Kind(kind);
  const uint32_t flags = r.u32("the flags");
  if (flags > 1) throw NeuralFresnelFormatError("unknown flags " + std::to_string(flags));
  n.transparent = flags & 1;
  const int inputs = int(r.u32("the input count"));
  const int wantInputs = n.kind == NeuralFresnelStack::Kind::ThinFilm ? 3 : 1;
  if (inputs != wantInputs)
    throw NeuralFresnelFormatError(std::string("a ") + kindName(n.kind) + " network has " + std::to_string(wantInputs) +
                                   " input(s), the header says " + std::to_string(inputs));
  const int L = int(r.u32("the hidden layer count"));
  if (L < 1 || L > kMaxHiddenLayers)
    throw NeuralFresnelFormatError("hidden layer count " + std::to_string(L) + " is outside 1..8");
  std::vector<int> hidden(L);
  for (int& h : hidden) {
    h = int(r.u32("the layer widths"));
    if (h < 1 || h > kMaxWidth) throw NeuralFresnelFormatError("hidden width " + std::to_string(h) + " is outside 1..128");
  }
  n.blocks = int(r.u32("the block count"));
  const int wantBlocks = n.kind == NeuralFresnelStack::Kind::ThinFilm && n.transparent ? 4 : 1;
  if (n.blocks != wantBlocks)
    throw NeuralFresnelFormatError("block count " + std::to_string(n.blocks) + " (expected " +
                                   std::to_string(wantBlocks) + " for this kind)");
  n.net = fo::SineMlp(inputs, hidden, n.blocks * n.coefficients);
  n.inLo.resize(inputs);
  n.inHi.resize(inputs);
  for (int i = 0; i < inputs; ++i) {
    n.inLo[i] = r.f64("the input ranges");
    n.inHi[i] = r.f64("the input ranges");
    if (!(n.inHi[i] >= n.inLo[i])) throw NeuralFresnelFormatError("input " + std::to_string(i) + " has hi < lo");
    n.net.inOffset[i] = 0.5 * (n.inLo[i] + n.inHi[i]);
    n.net.inScale[i] = n.inHi[i] > n.inLo[i] ? 2.0 / (n.inHi[i] - n.inLo[i]) : 0.0;
  }
  for (int o = 0; o < n.net.outputs(); ++o) n.net.outOffset[o] = r.f64("the output offsets");
  for (int o = 0; o < n.net.outputs(); ++o) n.net.outScale[o] = r.f64("the output scales");
  n.omegaFirst = r.f64("omega0");
  n.omegaHidden = r.f64("omega0");
  const uint32_t mediaCount = r.u32("the media count");
  if (mediaCount < 2 || mediaCount > kMaxMedia ||
      (n.kind == NeuralFresnelStack::Kind::Conductor && mediaCount != 2) ||
      (n.kind == NeuralFresnelStack::Kind::ThinFilm && mediaCount < 3))
    throw NeuralFresnelFormatError("media count " + std::to_string(mediaCount) + " does not fit a " + kindName(n.kind));
  n.media.resize(mediaCount);
  for (MediumSummary& m : n.media) {
    m.thickness = r.f64("the media");
    for (float& v : m.eta) v = r.f32("the media");
    for (float& v : m.k) v = r.f32("the media");
  }
  n.seed = r.u64("the training record");
  n.steps = r.u32("the training record");
  n.trainLoss = r.f64("the training record");
  n.heldOutRms = r.f64("the training record");
  n.heldOutMax = r.f64("the training record");
  const uint32_t len = r.u32("the command line");
  n.command = r.bytes(len, "the command line");
  for (double& v : n.net.parameters()) v = r.f32("the weights");
  if (r.pos() != size - 4)
    throw NeuralFresnelFormatError(std::to_string(size - 4 - r.pos()) + " unexpected bytes after the weights");
  n.prepare();
  return n;
}

void NeuralFresnelNetwork::prepare() {
  ev_.build(net, coefficients);
  for (int i = 0; i < net.inputs() && i < 8; ++i) loF_[i] = float(inLo[i]), hiF_[i] = float(inHi[i]);
  ev_.setInputClamp(loF_, hiF_);  // the forward pass clamps (no copy and store/reload here)
}

void NeuralFresnelNetwork::clampInputs(float* x) const {
  for (int i = 0; i < net.inputs(); ++i) x[i] = std::clamp(x[i], loF_[i], hiF_[i]);
}

void NeuralFresnelNetwork::eval(int block, const float* x, float* out) const { ev_.eval(x, block, out); }

void NeuralFresnelNetwork::evalReference(const double* x, double* out) const {
  double xc[4];
  for (int i = 0; i < net.inputs(); ++i) xc[i] = std::clamp(x[i], inLo[i], inHi[i]);
  net.forwardReference(xc, out);
}

std::string NeuralFresnelNetwork::describe() const {
  std::string s = std::string(kindName(kind)) + (kind == NeuralFresnelStack::Kind::ThinFilm && transparent ? " (transparent)" : "") +
                  ", " + std::to_string(net.inputs());
  for (int h : net.hidden()) s += " -> " + std::to_string(h);
  s += " -> " + std::to_string(blocks) + "x" + std::to_string(coefficients) + ", " + std::to_string(parameterCount()) +
       " parameters, " + std::to_string(memoryBytes()) + " bytes";
  return s;
}

// ------------------------------------------------------------------ series at wavelengths

void evalSeriesAtWavelengths(const float* c, int n, const float* lambda, int count, float* out) {
  constexpr int B = 8;
  constexpr float kHalfPi = 1.57079632679f, kPiF = 3.14159265359f;
  for (int base = 0; base < count; base += B) {
    const int m = std::min(B, count - base);
    alignas(32) float arg[B], x[B];
    for (int i = 0; i < B; ++i) {
      const float l = i < m ? lambda[base + i] : float(fo::kLambdaMin);
      const float t = std::clamp((l - float(fo::kLambdaMin)) * float(1.0 / fo::kLambdaRange), 0.0f, 1.0f);
      arg[i] = kPiF * t - kHalfPi;  // x = cos φ = −cos(πt) = sin(πt − π/2)
    }
    fo::sineMlpSin(arg, x, B);
    alignas(32) float b1[B] = {}, b2[B] = {};
    for (int k = n - 1; k >= 1; --k) {
      const float ck = c[k];
      for (int i = 0; i < B; ++i) {
        const float b0 = ck + 2.0f * x[i] * b1[i] - b2[i];
        b2[i] = b1[i];
        b1[i] = b0;
      }
    }
    for (int i = 0; i < m; ++i) out[base + i] = c[0] + 2.0f * (x[i] * b1[i] - b2[i]);
  }
}

}  // namespace hf

// ------------------------------------------------------------------ material glue

namespace hf {

std::shared_ptr<const NeuralFresnelNetwork> loadNeuralFresnel(MaterialInput& in, const std::string& who,
                                                              const NeuralFresnelStack& stack) {
  const SourceLoc at = in.loc("fresnel");
  const std::string loc = in.getAttr("fresnel", "loc", "");
  if (loc.empty()) fail(at, who + ": <fresnel type=\"neural\"> needs loc=\"file.hfnn\" (a network written by "
                                  "hydra-fourier train-fresnel)");
  const std::string path = in.resolvePath(loc);
  std::string bytes;
  try {
    bytes = in.readFile(loc);
  } catch (const Error&) {
    fail(at, who + ": cannot open the neural Fresnel network '" + path + "'");
  }
  auto net = std::make_shared<NeuralFresnelNetwork>();
  try {
    *net = NeuralFresnelNetwork::fromBytes(bytes);
  } catch (const NeuralFresnelFormatError& e) {
    fail(at, who + ": neural Fresnel network '" + path + "': " + e.what());
  }
  const std::string why = net->mismatch(stack);
  if (!why.empty())
    fail(at, who + ": the neural Fresnel network '" + path + "' was trained for another material: " + why +
                 " (retrain it: hydra-fourier train-fresnel --scene <this scene> --material <name>)");
  if (stack.kind == NeuralFresnelStack::Kind::ThinFilm) {
    char b[512];
    if (!stack.etaConstant)
      fail(at, who + ": with type=\"neural\" the top layer's eta must be one value at every wavelength (the "
                     "network's input is a real index); it is a spectrum");
    const double lo = net->inLo[NeuralFresnelNetwork::kThickness], hi = net->inHi[NeuralFresnelNetwork::kThickness];
    const double tol = 1e-6 * std::max(1.0, hi);
    if (stack.dMin < lo - tol || stack.dMax > hi + tol) {
      std::snprintf(b, sizeof b,
                    "%s: the top layer's thickness reaches %.6g..%.6g nm; the neural Fresnel network '%s' was "
                    "trained for %.6g..%.6g nm (retrain with --thickness covering it)",
                    who.c_str(), stack.dMin, stack.dMax, path.c_str(), lo, hi);
      fail(at, b);
    }
    const double elo = net->inLo[NeuralFresnelNetwork::kFilmEta], ehi = net->inHi[NeuralFresnelNetwork::kFilmEta];
    if (stack.eta < elo - 1e-6 || stack.eta > ehi + 1e-6) {
      std::snprintf(b, sizeof b,
                    "%s: the top layer's eta is %.6g; the neural Fresnel network '%s' was trained for "
                    "%.6g..%.6g (retrain with --film-eta covering it)",
                    who.c_str(), stack.eta, path.c_str(), elo, ehi);
      fail(at, b);
    }
  }
  return net;
}

void neuralFresnelCoeffs(const NeuralFresnelNetwork& net, int block, const float* x, int n, fourier::Coeffs& out) {
  // Straight into out.c (68 aligned floats hold the padded group); then the padding invariant
  // beyond n (n may be below the network's M+1).
  net.eval(block, x, out.c);
  out.n = n;
  if (n == net.coefficients) {  // the pass zeroed [n, paddedSize(n)); four more zeros, one store
    float* t = out.c + net.evaluator().paddedGroupSize();
    t[0] = t[1] = t[2] = t[3] = 0.0f;
  } else {
    out.zeroTail();
  }
}

void neuralFresnelChannels(const NeuralFresnelNetwork& net, int block, const float* x, const float* lambdas, int count,
                           float upper, float* out) {
  alignas(32) float buf[fourier::kMaxCoeffs + 4];
  net.eval(block, x, buf);
  evalSeriesAtWavelengths(buf, net.coefficients, lambdas, count, out);
  for (int i = 0; i < count; ++i) {
    float v = std::isfinite(out[i]) ? std::max(out[i], 0.0f) : 0.0f;
    out[i] = upper >= 0 ? std::min(v, upper) : v;
  }
}

void checkNeuralCoefficients(const NeuralFresnelNetwork& net, int n, const SourceLoc& loc, const std::string& who,
                             const std::string& file) {
  if (n > net.coefficients)
    fail(loc, who + ": the neural Fresnel network '" + file + "' outputs " + std::to_string(net.coefficients) +
                  " coefficients (M+1) and this render uses " + std::to_string(n) + "; render with -D coefficients=" +
                  std::to_string(net.coefficients) + " or fewer, or retrain with --coefficients " + std::to_string(n));
}

}  // namespace hf
