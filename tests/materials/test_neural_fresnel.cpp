// Neural Fresnel networks (materials/neural_fresnel.h, hydra_fourier/sine_mlp.h): the vectorised
// forward pass against the scalar reference, the shipped network's held-out error against the exact
// Airy model, deterministic training, the weights file's errors, and the load-time checks of
// <fresnel type="neural"/>.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <fstream>
#include <sstream>

#include "hydra_core/base/error.h"
#include "scene_io/hydra/hydra_loader.h"
#include "hydra_core/film/image_metrics.h"
#include "hydra_core/render/integrator.h"
#include <regex>
#include "hydra_fourier/projection.h"
#include "hydra_fourier/simd.h"
#include "materials/neural_fresnel.h"
#include "materials/neural_fresnel_train.h"

namespace hf {
namespace {

namespace fo = hf::fourier;

const std::string kSceneDir = std::string(HF_SOURCE_DIR) + "/scenes/materials";
const std::string kScene = kSceneDir + "/neural_thin_film.xml";
const std::string kSoapNet = kSceneDir + "/neural/soap_film.hfnn";

std::string slurp(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// air | film (eta, one layer) | air, transparent or not.
NeuralFresnelStack soapStack(double eta, bool transparent) {
  NeuralFresnelStack s;
  s.kind = NeuralFresnelStack::Kind::ThinFilm;
  s.transparent = transparent;
  s.media.resize(3);
  for (auto& m : s.media) m.eta.assign(fo::kGridCount, 1.0), m.k.assign(fo::kGridCount, 0.0);
  s.media[1].eta.assign(fo::kGridCount, eta);
  s.media[1].thickness = 300;
  s.dMin = 100, s.dMax = 600, s.eta = eta;
  return s;
}

NeuralFresnelTrainOptions tinyOptions(uint64_t seed) {
  NeuralFresnelTrainOptions o;
  o.coefficients = 6;
  o.hidden = {8, 8};
  o.dMin = 100, o.dMax = 600, o.etaMin = 1.3, o.etaMax = 1.4;
  o.samples = 256, o.heldOut = 64, o.steps = 60, o.batch = 40, o.logEvery = 20;
  o.seed = seed;
  o.command = "test";
  return o;
}

// ---- forward pass

// The SIMD levels this machine runs (the forward pass is a dispatched kernel: simd.h).
std::vector<const fo::KernelTable*> runnableLevels() {
  std::vector<const fo::KernelTable*> v;
  for (int l = 0; l < fo::kSimdLevelCount; ++l)
    if (const fo::KernelTable* k = fo::kernelsFor(fo::SimdLevel(l))) v.push_back(k);
  return v;
}

TEST(SineMlp, VectorisedForwardPassMatchesScalarReferenceAtEverySimdLevel) {
  struct Case {
    int inputs;
    std::vector<int> hidden;
    int groupSize, groups;
  };
  // Widths that exercise the padding (not multiples of 16), one to three hidden layers, the widest
  // layer, 1 and 8 inputs, group sizes whose padding is 0 or not a multiple of 8/16.
  const std::vector<Case> cases = {{3, {16, 16}, 12, 4}, {3, {13, 21}, 10, 3}, {3, {32, 32, 7}, 10, 3},
                                   {1, {16, 16}, 12, 1}, {2, {128}, 64, 1},    {8, {40, 24}, 1, 5},
                                   {3, {48, 48}, 20, 2}, {3, {64, 64}, 16, 2},
                                   // the compile-time forms (2 equal hidden layers of 16 or 32, 1 or 3
                                   // inputs, group padding 4..16), each group size
                                   {1, {32, 32}, 4, 2},  {3, {32, 32}, 16, 2},  {3, {16, 16}, 7, 2},
                                   {1, {16, 16}, 16, 1}, {3, {16, 16}, 3, 3}};
  const auto levels = runnableLevels();
  ASSERT_GE(levels.size(), 1u);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const Case& c : cases) {
    fo::SineMlp net(c.inputs, c.hidden, c.groupSize * c.groups);
    net.initSiren(7, 30.0, 30.0);
    for (int i = 0; i < c.inputs; ++i) net.inOffset[i] = 0.3 * i, net.inScale[i] = 1.0 / (1 + i);
    for (int k = 0; k < net.outputs(); ++k) net.outOffset[k] = 0.01 * k, net.outScale[k] = 0.1 + 0.01 * k;
    for (double& p : net.parameters()) p = double(float(p));  // the evaluator holds floats
    fo::SineMlpEvaluator ev;
    ev.build(net, c.groupSize);
    ASSERT_EQ(ev.groups(), c.groups);
    std::vector<double> ref(net.outputs());
    for (const fo::KernelTable* k : levels) {
      double worst = 0;
      for (int s = 0; s < 300; ++s) {
        // Normalised inputs x' in [−1, 1]: the first 2^D samples are the corners of the trained
        // range (its edges), the rest uniform.
        float x[8];
        double xd[8];
        for (int i = 0; i < c.inputs; ++i) {
          const double xn = s < (1 << c.inputs) ? ((s >> i) & 1 ? 1.0 : -1.0) : u(rng);
          x[i] = float(xn / net.inScale[i] + net.inOffset[i]);
          xd[i] = x[i];
        }
        net.forwardReference(xd, ref.data());
        for (int g = 0; g < c.groups; ++g) {
          alignas(64) float out[80];
          for (float& o : out) o = -7.0f;
          ev.evalAt(*k, x, g, out);
          for (int j = 0; j < c.groupSize; ++j) worst = std::max(worst, std::abs(double(out[j]) - ref[g * c.groupSize + j]));
          for (int j = c.groupSize; j < ev.paddedGroupSize(); ++j) ASSERT_EQ(out[j], 0.0f) << k->name;
          for (int j = ev.paddedGroupSize(); j < 80; ++j) ASSERT_EQ(out[j], -7.0f) << k->name << ": wrote beyond the group";
        }
      }
      EXPECT_LT(worst, 1e-5) << k->name << ", " << c.inputs << " inputs, hidden " << c.hidden[0] << "...";
    }
  }
}

TEST(SineMlp, ShippedNetworkForwardPassMatchesReferenceAtEverySimdLevel) {
  const NeuralFresnelNetwork net = NeuralFresnelNetwork::fromBytes(slurp(kSoapNet));
  std::mt19937 rng(5);
  std::vector<double> ref(size_t(net.blocks) * net.coefficients);
  for (const fo::KernelTable* k : runnableLevels()) {
    double worst = 0;
    for (int s = 0; s < 2000; ++s) {
      float x[3];
      for (int i = 0; i < 3; ++i) {
        const double lo = net.inLo[i], hi = net.inHi[i];
        const double t = s < 8 ? double((s >> i) & 1) : std::uniform_real_distribution<double>(0, 1)(rng);
        x[i] = float(lo + t * (hi - lo));
        x[i] = std::clamp(x[i], float(lo), float(hi));
      }
      const double xd[3] = {x[0], x[1], x[2]};
      net.evalReference(xd, ref.data());
      for (int b = 0; b < net.blocks; ++b) {
        alignas(64) float out[fo::kMaxCoeffs + 4];
        net.evaluator().evalAt(*k, x, b, out);
        for (int j = 0; j < net.coefficients; ++j)
          worst = std::max(worst, std::abs(double(out[j]) - ref[size_t(b) * net.coefficients + j]));
      }
    }
    EXPECT_LT(worst, 1e-5) << k->name;
  }
}

TEST(SineMlp, VectorisedSineIsAccurateAtEverySimdLevel) {
  std::vector<float> x(8192), y(8192);
  for (const fo::KernelTable* k : runnableLevels()) {
    for (size_t i = 0; i < x.size(); ++i) x[i] = -200.0f + 400.0f * float(i) / float(x.size());
    x[0] = 0.0f, x[1] = -0.0f, x[2] = 1.5707964f, x[3] = -1.5707964f, x[4] = 3.1415927f, x[5] = 199.99998f;
    fo::sineMlpSinAt(*k, x.data(), y.data(), int(x.size()));
    double worst = 0;
    for (size_t i = 0; i < x.size(); ++i) worst = std::max(worst, std::abs(double(y[i]) - std::sin(double(x[i]))));
    EXPECT_LT(worst, 5e-7) << k->name << ": |x| <= 200";
    for (size_t i = 0; i < x.size(); ++i) x[i] = -3.2f + 6.4f * float(i) / float(x.size());
    fo::sineMlpSinAt(*k, x.data(), y.data(), int(x.size()));
    worst = 0;
    for (size_t i = 0; i < x.size(); ++i) worst = std::max(worst, std::abs(double(y[i]) - std::sin(double(x[i]))));
    EXPECT_LT(worst, 3e-7) << k->name << ": |x| <= 3.2";
  }
}

// The forward pass's activation: sin(π u), the hidden layers being stored divided by π. Its
// reduction u − round(u) is exact, so the bound holds over the whole range.
TEST(SineMlp, VectorisedSinPiIsAccurateAtEverySimdLevel) {
  std::vector<float> u(8192), y(8192);
  for (const fo::KernelTable* k : runnableLevels()) {
    for (int range : {1, 64}) {
      for (size_t i = 0; i < u.size(); ++i) u[i] = float(range) * (-1.0f + 2.0f * float(i) / float(u.size()));
      u[0] = 0.0f, u[1] = -0.0f, u[2] = 0.5f, u[3] = -0.5f, u[4] = 0.49999997f, u[5] = 1.0f, u[6] = -63.5f;
      fo::sineMlpSinPiAt(*k, u.data(), y.data(), int(u.size()));
      double worst = 0;
      for (size_t i = 0; i < u.size(); ++i)
        worst = std::max(worst, std::abs(double(y[i]) - std::sin(3.14159265358979323846 * double(u[i]))));
      EXPECT_LT(worst, 3e-7) << k->name << ": |u| <= " << range;
    }
  }
}

TEST(SineMlp, GradientMatchesFiniteDifferences) {
  fo::SineMlp net(2, {5, 4}, 3);
  net.initSiren(3, 4.0, 10.0);
  fo::SineMlp::Workspace ws;
  net.makeWorkspace(ws);
  const double xn[2] = {0.3, -0.6}, tn[3] = {0.1, -0.2, 0.5}, wt[3] = {1.0, 2.0, 0.5};
  std::vector<double> g(net.parameterCount(), 0.0), dummy(net.parameterCount(), 0.0);
  net.accumulateGradient(xn, tn, wt, 1.0, g.data(), ws);
  for (size_t p = 0; p < net.parameterCount(); p += 3) {
    const double h = 1e-6, v = net.parameters()[p];
    net.parameters()[p] = v + h;
    const double lp = net.accumulateGradient(xn, tn, wt, 0.0, dummy.data(), ws);
    net.parameters()[p] = v - h;
    const double lm = net.accumulateGradient(xn, tn, wt, 0.0, dummy.data(), ws);
    net.parameters()[p] = v;
    EXPECT_NEAR(g[p], (lp - lm) / (2 * h), 1e-5 * std::max(1.0, std::abs(g[p]))) << "parameter " << p;
  }
}

TEST(NeuralFresnel, NetworkEvalMatchesReferenceOfShippedWeights) {
  const NeuralFresnelNetwork net = NeuralFresnelNetwork::fromBytes(slurp(kSoapNet));
  std::vector<double> ref(size_t(net.blocks) * net.coefficients);
  alignas(32) float out[fo::kMaxCoeffs + 4];
  double worst = 0;
  for (int s = 0; s < 300; ++s) {
    const float x[3] = {float((s % 17 + 0.5) / 17.0), float(100 + 500 * ((s * 7) % 31) / 30.0), 1.33f};
    const double xd[3] = {x[0], x[1], x[2]};
    net.evalReference(xd, ref.data());
    for (int b = 0; b < net.blocks; ++b) {
      net.eval(b, x, out);
      for (int k = 0; k < net.coefficients; ++k)
        worst = std::max(worst, std::abs(double(out[k]) - ref[size_t(b) * net.coefficients + k]));
    }
  }
  EXPECT_LT(worst, 1e-5);
}

// ---- the shipped network against the exact model

// Held-out set: points on a grid offset from the training Halton points' structure and from the
// trainer's own held-out stream (another seed), compared with the exact Airy spectra projected.
TEST(NeuralFresnel, ShippedNetworkHeldOutErrorIsBounded) {
  const NeuralFresnelNetwork net = NeuralFresnelNetwork::fromBytes(slurp(kSoapNet));
  ASSERT_EQ(net.kind, NeuralFresnelStack::Kind::ThinFilm);
  ASSERT_TRUE(net.transparent);
  const NeuralFresnelStack stack = soapStack(1.33, true);
  EXPECT_EQ(net.mismatch(stack), "");
  NeuralFresnelTrainOptions o;
  o.coefficients = net.coefficients;
  o.dMin = 100, o.dMax = 600, o.etaMin = o.etaMax = 1.33;
  o.seed = 987654321;  // not the training seed
  const NeuralFresnelDataset held = makeNeuralFresnelDataset(stack, o, 1500, 1);
  const NeuralFresnelErrors e = evaluateNeuralFresnel(net, held);
  // The bound stated in docs/neural-fresnel.md for the shipped 3 -> 16 -> 16 network: spectral RMS
  // error of the coefficients (Parseval: the RMS over 360-830 nm of the M-term series) < 0.025 over
  // the set, < 0.16 at every held-out point (measured 0.022 / 0.138; the coefficient table's own
  // truncation error against the exact 1 nm Airy spectra is 0.016 RMS).
  EXPECT_LT(e.rms, 0.025);
  EXPECT_LT(e.max, 0.16);
  // The float forward pass (what renders use) is as good.
  double s2 = 0;
  alignas(32) float out[fo::kMaxCoeffs + 4];
  for (size_t i = 0; i < held.size(); ++i) {
    const float x[3] = {float(held.x[i * 3]), float(held.x[i * 3 + 1]), float(held.x[i * 3 + 2])};
    net.eval(0, x, out);
    std::vector<double> o0(out, out + net.coefficients);
    const double err = spectralRmsError(o0.data(), &held.y[i * held.outputs], 1, net.coefficients);
    s2 += err * err;
  }
  EXPECT_LT(std::sqrt(s2 / double(held.size())), 0.025);
}

// ---- training

TEST(NeuralFresnelTrain, DeterministicForASeedAndThreadCount) {
  const NeuralFresnelStack s = soapStack(1.33, false);
  std::string a, b, c;
  {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 1);
    a = trainNeuralFresnel(s, tinyOptions(5)).network.toBytes();
  }
  {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 4);
    b = trainNeuralFresnel(s, tinyOptions(5)).network.toBytes();
  }
  c = trainNeuralFresnel(s, tinyOptions(6)).network.toBytes();
  EXPECT_EQ(a, b) << "same seed, different thread count: the files differ";
  EXPECT_NE(a, c) << "a different seed gives the same file";
}

TEST(NeuralFresnelTrain, LossDecreases) {
  NeuralFresnelTrainOptions o = tinyOptions(2);
  o.steps = 600, o.logEvery = 100, o.samples = 2048, o.batch = 64, o.hidden = {12, 12};
  const auto r = trainNeuralFresnel(soapStack(1.33, false), o);
  ASSERT_GE(r.curve.size(), 2u);
  EXPECT_EQ(r.curve.front().step, 0);  // the initialised network
  EXPECT_LT(r.curve.back().heldOutRms, 0.5 * r.curve.front().heldOutRms);
  EXPECT_GT(r.network.heldOutRms, 0.0);
}

// ---- the weights file

class WeightsFile : public ::testing::Test {
 protected:
  void SetUp() override {
    NeuralFresnelTrainOptions o = tinyOptions(3);
    o.steps = 5;
    net_ = trainNeuralFresnel(soapStack(1.33, true), o).network;
    bytes_ = net_.toBytes();
  }
  std::string error(const std::string& b) {
    try {
      NeuralFresnelNetwork::fromBytes(b);
    } catch (const NeuralFresnelFormatError& e) {
      return e.what();
    }
    return "";
  }
  static void restamp(std::string& b) {  // a valid checksum for edited bytes
    const uint32_t c = crc32(b.data(), b.size() - 4);
    for (int i = 0; i < 4; ++i) b[b.size() - 4 + i] = char(uint8_t(c >> (8 * i)));
  }
  NeuralFresnelNetwork net_;
  std::string bytes_;
};

TEST_F(WeightsFile, RoundTrips) {
  const NeuralFresnelNetwork r = NeuralFresnelNetwork::fromBytes(bytes_);
  EXPECT_EQ(r.toBytes(), bytes_);
  EXPECT_EQ(r.coefficients, 6);
  EXPECT_EQ(r.blocks, 4);
  EXPECT_EQ(r.net.hidden(), (std::vector<int>{8, 8}));
  EXPECT_EQ(r.command, "test");
  EXPECT_EQ(r.net.parameters(), net_.net.parameters());
}

TEST_F(WeightsFile, CorruptTruncatedWrongVersionAreClearErrors) {
  std::string b = bytes_;
  b[bytes_.size() / 2] ^= 0x10;
  EXPECT_NE(error(b).find("checksum mismatch"), std::string::npos) << error(b);
  EXPECT_NE(error(bytes_.substr(0, bytes_.size() - 7)).find("truncated"), std::string::npos);
  EXPECT_NE(error(bytes_.substr(0, 10)).find("truncated"), std::string::npos) << error(bytes_.substr(0, 10));
  EXPECT_NE(error(bytes_ + "xx").find("trailing"), std::string::npos);
  b = bytes_;
  b[8] = 2;  // version 2
  restamp(b);
  EXPECT_NE(error(b).find("format version 2"), std::string::npos) << error(b);
  b = bytes_;
  b[0] = 'X';
  EXPECT_NE(error(b).find("not a neural Fresnel network"), std::string::npos);
  EXPECT_NE(error("").find("not a neural Fresnel network"), std::string::npos);
  b = bytes_;
  b[16] = 'N';  // convention
  restamp(b);
  EXPECT_NE(error(b).find("convention"), std::string::npos) << error(b);
  // Every truncation is an error (never a crash or a silent success).
  for (size_t n = 0; n < bytes_.size(); n += 13) EXPECT_NE(error(bytes_.substr(0, n)), "") << n;
}

// ---- the material side

std::string sceneError(const std::string& from, const std::string& to, const std::string& file = kScene) {
  std::string text = slurp(kScene);
  const size_t p = text.find(from);
  if (p == std::string::npos) return "pattern not found: " + from;
  text.replace(p, from.size(), to);
  LoadOptions o;
  o.readFile = [&](const std::string& path) -> std::optional<std::string> {
    if (path == file) return text;
    return std::nullopt;
  };
  try {
    loadHydraScene(kScene, o);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(NeuralFresnelMaterial, ShippedSceneLoadsAndReachableRangesAreChecked) {
  EXPECT_EQ(sceneError("<eta val=\"1.33\" />", "<eta val=\"1.33\" />"), "");
  const std::string e1 = sceneError("max=\"600\"", "max=\"700\"");
  EXPECT_NE(e1.find("trained for 100..600 nm"), std::string::npos) << e1;
  EXPECT_NE(e1.find("neural_thin_film.xml:"), std::string::npos) << e1;
  const std::string e2 = sceneError("<eta val=\"1.33\" />", "<eta val=\"1.5\" />");
  EXPECT_NE(e2.find("trained for"), std::string::npos) << e2;
  const std::string e3 = sceneError("loc=\"neural/soap_film.hfnn\"", "loc=\"neural/missing.hfnn\"");
  EXPECT_NE(e3.find("cannot open"), std::string::npos) << e3;
  const std::string e4 = sceneError("loc=\"neural/soap_film.hfnn\"", "loc=\"neural/gold.hfnn\"");
  EXPECT_NE(e4.find("conductor"), std::string::npos) << e4;
  const std::string e5 = sceneError("<ext_ior val=\"1\" />", "<ext_ior val=\"1.1\" />");
  EXPECT_NE(e5.find("the outside medium (ext_ior)"), std::string::npos) << e5;
}

// The shipped scene, rendered small with type="neural" and with type="exact" (same integrator and
// seed, so the same paths: the difference is the model's bias), in both domains.
Image renderScene(bool neural, const std::string& integrator) {
  std::string text = slurp(kScene);
  if (!neural) text = std::regex_replace(text, std::regex(R"(<fresnel type="neural" loc="[^"]*" />)"), "<fresnel type=\"exact\" />");
  LoadOptions lo;
  lo.readFile = [&](const std::string& path) -> std::optional<std::string> {
    if (path == kScene) return text;
    return std::nullopt;
  };
  auto scene = loadHydraScene(kScene, lo);
  ParamSet ps;
  if (integrator == "fourier") ps.set("coefficients", "12", SourceLoc{"test", 0});
  auto integ = IntegratorRegistry::instance().create("integrator", integrator, SourceLoc{"test", 0}, ps);
  RenderOptions opt;
  opt.width = 48, opt.height = 36, opt.spp = 8, opt.seed = 3;
  integ->prepare(*scene, opt);
  integ->render(*scene, opt);
  return integ->film().image();
}

TEST(NeuralFresnelMaterial, SceneRendersCloseToExactInBothDomains) {
  for (const char* integ : {"spec32", "fourier"}) {
    const Image a = renderScene(true, integ), b = renderScene(false, integ);
    const CompareResult r = compareImages(a, b, CropRect{});
    EXPECT_LT(r.meanDeltaE, 0.6) << integ;   // measured ~0.17 at 128x96
    EXPECT_GT(r.meanDeltaE, 1e-4) << integ;  // the network is really used
    for (float v : a.data) ASSERT_TRUE(std::isfinite(v));
  }
}

}  // namespace
}  // namespace hf
