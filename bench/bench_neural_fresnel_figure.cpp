// Measurement (not a test) of the neural Fresnel network against the coefficient table and the
// exact Airy model, for the soap film of scenes/materials/neural_thin_film.xml
// (docs/neural-fresnel.md; plotted by scripts/measure_neural_fresnel.py):
//
// 1. The paper's Figure 3: R(θ, λ) at one film thickness (--thickness, nm) on a 90 angle × 471 λ
//    grid: explicit 1 nm storage (the exact Airy values), the reconstruction from the coefficient
//    table thin_film builds (M+1 coefficients, 180 angles × 101 thicknesses, bilinear) and from the
//    network (both: the M-term series at each λ). Written as CSV (out/neural/fig3_*.csv: rows = angle,
//    columns = λ) with the storage of each (values, bytes) in fig3_summary.csv.
//    Also the errors over the whole (θ, d) domain on a 90 × 101 grid (fig3_domain.csv).
// 2. Renders of the scene (--width x --height) against a spec32 exact reference at --ref-spp (another
//    seed): spec32 exact (Airy at the path's 32 λ), fourier + table, fourier + network, spec32 +
//    network (the network's series at the path's λ), each at --spp: mean/max ΔE76 against the
//    reference, ΔE against the render with the same integrator/seed and the exact model (isolates the
//    model's bias from the noise), time per pixel-sample (render only, best of --repeats) and the
//    prepare time (the table build happens there), the coefficient memory
//    of the bubble (CoefficientMaterial::coefficientMemoryBytes). Both materials of the scene switch
//    together (type="exact" <-> type="neural"), as the scene's documentation says.
//
//   ./build/bench/bench_neural_fresnel_figure [--out out/neural] [--thickness 400]
//        [--spp 64] [--ref-spp 1024] [--width 128 --height 96] [--repeats 2] [--no-renders]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>

#include "hydra_core/base/error.h"
#include "scene_io/hydra/hydra_loader.h"
#include "hydra_core/film/image.h"
#include "scene_io/image/image_files.h"
#include "hydra_core/film/image_metrics.h"
#include "hydra_core/render/integrator.h"
#include "hydra_fourier/projection.h"
#include "materials/airy.h"
#include "materials/coefficient_material.h"
#include "materials/neural_fresnel.h"

using namespace hf;
namespace fo = hf::fourier;

namespace {

const std::string kDir = std::string(HF_SOURCE_DIR) + "/scenes/materials";
const std::string kScene = kDir + "/neural_thin_film.xml";
constexpr double kEta = 1.33, kDMin = 100, kDMax = 600;
int gCoefficients = 12;

std::string slurp(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  if (!f) fail("cannot open " + p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

double airyR(double lambda, double c, double d) {
  const Complex m[3] = {Complex(1.0), Complex(kEta), Complex(1.0)};
  const double t[3] = {0, d, 0};
  return airyStack(lambda, std::max(c, 1e-3), m, t, 3).R;
}

void writeGrid(const std::string& path, const std::vector<double>& v, int rows, int cols) {
  std::ofstream f(path);
  if (!f) fail("cannot write " + path);
  char b[32];
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      std::snprintf(b, sizeof b, "%.7g", v[size_t(r) * cols + c]);
      f << (c ? "," : "") << b;
    }
    f << "\n";
  }
}

void figure(const std::string& outDir, double thickness) {
  const NeuralFresnelNetwork net = NeuralFresnelNetwork::fromBytes(slurp(kDir + "/neural/soap_film.hfnn"));
  const int n = net.coefficients;
  gCoefficients = n;
  const int K = int(std::ceil((kDMax - kDMin) / 5.0)) + 1;  // as thin_film
  AngleThicknessTable table;
  table.build([](double c, double l, double d) { return airyR(l, c, d); }, n, kDMin, kDMax, K);
  constexpr int A = 90, W = fo::kGridCount;
  std::vector<float> lambdas(W);
  for (int l = 0; l < W; ++l) lambdas[l] = float(fo::kLambdaMin + l);
  std::vector<double> exact(A * W), tab(A * W), nn(A * W);
  alignas(32) float c[fo::kMaxCoeffs + 4];
  std::vector<float> s(W);
  fo::Coeffs tc(n);
  for (int a = 0; a < A; ++a) {
    const double theta = (a + 0.5) / A * (M_PI / 2);
    const float cs = float(std::cos(theta));
    for (int l = 0; l < W; ++l) exact[a * W + l] = airyR(lambdas[l], cs, thickness);
    table.eval(cs, float(thickness), tc);
    evalSeriesAtWavelengths(tc.c, n, lambdas.data(), W, s.data());
    for (int l = 0; l < W; ++l) tab[a * W + l] = s[l];
    const float x[3] = {cs, float(thickness), float(kEta)};
    net.eval(0, x, c);
    evalSeriesAtWavelengths(c, n, lambdas.data(), W, s.data());
    for (int l = 0; l < W; ++l) nn[a * W + l] = s[l];
  }
  writeGrid(outDir + "/fig3_exact.csv", exact, A, W);
  writeGrid(outDir + "/fig3_table.csv", tab, A, W);
  writeGrid(outDir + "/fig3_network.csv", nn, A, W);
  // Whole domain: RMS over λ of (series − exact) per (θ, d), for the table and the network, and
  // of the network's series against the table's (the fit error alone).
  constexpr int DA = 90, DK = 101;
  std::vector<double> eTab(DA * DK), eNet(DA * DK), eFit(DA * DK);
  for (int q = 0; q < DK; ++q)
    for (int a = 0; a < DA; ++a) {
      const double theta = (a + 0.5) / DA * (M_PI / 2), d = kDMin + (kDMax - kDMin) * (q + 0.37) / DK;
      const float cs = float(std::cos(theta));
      table.eval(cs, float(d), tc);
      std::vector<float> st(W), sn(W);
      evalSeriesAtWavelengths(tc.c, n, lambdas.data(), W, st.data());
      const float x[3] = {cs, float(d), float(kEta)};
      net.eval(0, x, c);
      evalSeriesAtWavelengths(c, n, lambdas.data(), W, sn.data());
      double s1 = 0, s2 = 0, s3 = 0;
      for (int l = 0; l < W; ++l) {
        const double e = airyR(lambdas[l], cs, d);
        s1 += (st[l] - e) * (st[l] - e);
        s2 += (sn[l] - e) * (sn[l] - e);
        s3 += (sn[l] - st[l]) * (sn[l] - st[l]);
      }
      eTab[q * DA + a] = std::sqrt(s1 / W);
      eNet[q * DA + a] = std::sqrt(s2 / W);
      eFit[q * DA + a] = std::sqrt(s3 / W);
    }
  writeGrid(outDir + "/fig3_domain_table_rms.csv", eTab, DK, DA);
  writeGrid(outDir + "/fig3_domain_network_rms.csv", eNet, DK, DA);
  writeGrid(outDir + "/fig3_domain_fit_rms.csv", eFit, DK, DA);
  auto rms = [](const std::vector<double>& v) {
    double s = 0, m = 0;
    for (double x : v) s += x * x, m = std::max(m, x);
    return std::make_pair(std::sqrt(s / double(v.size())), m);
  };
  // Storage of the 4 blocks thin_film needs for this transparent film (R, T from both sides).
  const size_t exactValues = size_t(4) * AngleThicknessTable::kAngles * K * W;
  const size_t tableValues = size_t(4) * AngleThicknessTable::kAngles * K * n;
  std::ofstream f(outDir + "/fig3_summary.csv");
  f << "what,values,bytes,domain_rms_vs_exact,domain_max_vs_exact,thickness_nm,coefficients,description\n";
  const auto rt = rms(eTab), rn = rms(eNet);
  f << "explicit 1 nm storage," << exactValues << "," << exactValues * 4 << ",0,0," << thickness << "," << n
    << ",\"180 angles x " << K << " thicknesses x 471 wavelengths x 4 blocks (float)\"\n";
  f << "coefficient table," << tableValues << "," << tableValues * 4 << "," << rt.first << "," << rt.second << ","
    << thickness << "," << n << ",\"180 angles x " << K << " thicknesses x " << n << " coefficients x 4 blocks (float)\"\n";
  f << "network," << net.parameterCount() << "," << net.memoryBytes() << "," << rn.first << "," << rn.second << ","
    << thickness << "," << n << ",\"" << net.describe() << "\"\n";
  const auto rf = rms(eFit);
  std::printf("figure 3 (d = %g nm): table %zu values (%zu bytes), network %zu parameters (%zu bytes resident)\n",
              thickness, tableValues, tableValues * 4, net.parameterCount(), net.memoryBytes());
  std::printf("  over the (theta, d) domain, RMS over lambda of the reconstructed R - exact: table rms %.4g max %.4g; "
              "network rms %.4g max %.4g; network - table rms %.4g max %.4g\n",
              rt.first, rt.second, rn.first, rn.second, rf.first, rf.second);
}

struct Run {
  Image img;
  double seconds = 0, prepareSeconds = 0;
  size_t bubbleBytes = 0, allBytes = 0;
};

Run render(const std::string& model, const std::string& integrator, int spp, uint64_t seed, int w, int h) {
  std::string text = slurp(kScene);
  if (model == "exact") text = std::regex_replace(text, std::regex(R"(<fresnel type="neural" loc="[^"]*" />)"), "<fresnel type=\"exact\" />");
  LoadOptions lo;
  lo.readFile = [&](const std::string& path) -> std::optional<std::string> {
    if (path == kScene) return text;
    return std::nullopt;
  };
  auto scene = loadHydraScene(kScene, lo);
  ParamSet ps;
  // The same M+1 for the table and the network (the network's: the automatic choice is capped at it).
  if (integrator == "fourier") ps.set("coefficients", std::to_string(gCoefficients), SourceLoc{"bench", 0});
  auto integ = IntegratorRegistry::instance().create("integrator", integrator, SourceLoc{"bench", 0}, ps);
  RenderOptions opt;
  opt.width = w;
  opt.height = h;
  opt.spp = spp;
  opt.seed = seed;
  Run r;
  auto t0 = std::chrono::steady_clock::now();
  integ->prepare(*scene, opt);
  auto t1 = std::chrono::steady_clock::now();
  r.prepareSeconds = std::chrono::duration<double>(t1 - t0).count();
  integ->render(*scene, opt);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  r.img = integ->film().image();
  for (const auto& m : scene->materials)
    if (auto* cm = dynamic_cast<const CoefficientMaterial*>(m.get())) {
      r.allBytes += cm->coefficientMemoryBytes();
      if (m->typeName() == "thin_film") r.bubbleBytes += cm->coefficientMemoryBytes();
    }
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  std::string outDir = "out/neural";
  double thickness = 400;
  int spp = 64, refSpp = 1024, w = 128, h = 96, repeats = 2;
  bool renders = true;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto next = [&]() { return std::string(i + 1 < argc ? argv[++i] : ""); };
    if (a == "--out") outDir = next();
    else if (a == "--thickness") thickness = std::stod(next());
    else if (a == "--spp") spp = std::stoi(next());
    else if (a == "--ref-spp") refSpp = std::stoi(next());
    else if (a == "--width") w = std::stoi(next());
    else if (a == "--height") h = std::stoi(next());
    else if (a == "--repeats") repeats = std::stoi(next());
    else if (a == "--no-renders") renders = false;
    else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  try {
    figure(outDir, thickness);
    if (!renders) return 0;
    Run ref = render("exact", "spec32", refSpp, 987654321ull, w, h);
    writeImage(outDir + "/render_reference.exr", ref.img);
    std::printf("\nrenders %dx%d; reference spec32 exact %d spp (%.1f s)\n", w, h, refSpp, ref.seconds);
    std::printf("%-8s %-8s %6s %12s %10s %9s %8s %10s %12s %12s\n", "integr.", "fresnel", "spp", "ns/sample",
                "prepare s", "mean dE", "max dE", "vs exact", "bubble bytes", "all bytes");
    std::ofstream csv(outDir + "/renders.csv");
    csv << "integrator,fresnel,spp,ns_per_sample,prepare_seconds,mean_dE,max_dE,mean_dE_vs_exact_same_seed,bubble_bytes,all_bytes\n";
    for (const char* integ : {"spec32", "fourier"}) {
      Image exactImg;
      for (const char* model : {"exact", "neural"}) {
        Run best;
        for (int r = 0; r < repeats; ++r) {
          Run x = render(model, integ, spp, 1, w, h);
          if (r == 0 || x.seconds < best.seconds) best = std::move(x);
        }
        writeImage(outDir + "/render_" + integ + "_" + model + ".exr", best.img);
        if (std::string(model) == "exact") exactImg = best.img;
        const CompareResult cr = compareImages(best.img, ref.img, CropRect{});
        const double vsExact = compareImages(best.img, exactImg, CropRect{}).meanDeltaE;
        const double ns = best.seconds * 1e9 / (double(w) * h * spp);
        const char* label = std::string(model) == "exact" ? (std::string(integ) == "fourier" ? "table" : "airy") : "network";
        std::printf("%-8s %-8s %6d %12.1f %10.3f %9.4f %8.3f %10.4f %12zu %12zu\n", integ, label, spp, ns,
                    best.prepareSeconds, cr.meanDeltaE, cr.maxDeltaE, vsExact, best.bubbleBytes, best.allBytes);
        std::fflush(stdout);
        csv << integ << "," << label << "," << spp << "," << ns << "," << best.prepareSeconds << "," << cr.meanDeltaE << "," << cr.maxDeltaE << ","
            << vsExact << "," << best.bubbleBytes << "," << best.allBytes << "\n";
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_neural_fresnel_figure: %s\n", e.what());
    return 1;
  }
  return 0;
}
