// `hydra-fourier cv-chart [--data DIR] [--out DIR] [--trials T] [--max-spp N] [--seed S]`
// The control-variate experiment (the paper's Figures 12 and 13; docs/spectral-cv.md): direct
// illumination of the 24 ColorChecker Classic patches (Ohta 1997) under real lamps with peaks,
// L(λ) = R(λ) E(λ), against the exact 1 nm integration. Methods, all the renderer's own code
// (hydra_core wavelength sets and CMF look-up as in spectral_cv, hydra_fourier projection, truncated
// product and zeroth-coefficient colour):
//   uniform, stratified, hero          C wavelengths per sample (integrators/spectral_cv.h sets)
//   fourier                            M+1 coefficients: P_M(proj E · proj R), zeroth-coefficient XYZ
//   cv_uniform, cv_stratified, cv_hero C' wavelengths + M'+1 coefficients, F + α(G − G̃), α = 1;
//                                      L̃ = b̃ E: the reflectance (the path throughput) as M'+1
//                                      coefficients, the lamp exact (spectral_cv's default,
//                                      cv_emission=exact; cv::EmitterWeights)
//   cv_*_est                           the same with α̂ = Cov/Var from this patch's EARLIER samples
//                                      (clamped to [0, 2]; α = 1 before 8 samples)
//   cvp_*                              the paper's literal form: L̃ = P_M(proj E · proj R), lamp
//                                      projected too (cv_emission=projected), α = 1
// Budgets: the paper's 12 (wavelength methods 12 samples, fourier 12 coefficients, the control
// variate 8 wavelengths + 4 coefficients), and a sweep B = 4..32 (CV: B − B/3 wavelengths + B/3
// coefficients). ΔE76 in CIELAB relative to the lamp's own white (a perfect reflector under it),
// mean and max over the 24 patches of the estimate after n samples, averaged over T independent
// trials, for n = 1, 2, 4, ..., max-spp. Writes <out>/cv_chart.csv (every number) and prints the
// budget-12 table (n = 1 and n = 16) per lamp. Plots: scripts/cv_chart_plot.py.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "hydra_core/spectra/color.h"
#include "hydra_core/base/error.h"
#include "tools/args.h"
#include "tools/command.h"
#include "hydra_core/spectra/spectrum.h"
#include "integrators/fourier_common.h"
#include "integrators/spectral_cv.h"
#include "tools/data_dir.h"
#include "scene_io/hydra/spectrum_files.h"

namespace hf {
namespace {

namespace fo = hf::fourier;

const char* kUsage =
    "usage: hydra-fourier cv-chart [--data DIR] [-out DIR] [--trials T] [--max-spp N] [--seed S]\n"
    "  DIR: the project's data/ folder (default: HF_DATA_DIR, the installed share/hydra-fourier/data\n"
    "  beside the executable, or the source tree's data/; never the current directory);\n"
    "  writes OUT/cv_chart.csv (default out/cv_chart; --out is the same);\n"
    "  T independent trials (default 64), samples n = 1, 2, 4, ..., N (default 256).\n";

struct Lamp {
  std::string label, file, column;
};
// Lamps with peaks: CIE 1 nm fluorescent and LED tables, NIST CQS 7.4 measured lamps (5 nm).
const std::vector<Lamp> kLamps = {
    {"CIE FL2", "spectra/illuminants/cie_illum_FL_1nm.csv", "FL2"},
    {"CIE FL11", "spectra/illuminants/cie_illum_FL_1nm.csv", "FL11"},
    {"CIE LED-B3", "spectra/illuminants/cie_illum_LED_1nm.csv", "LED-B3"},
    {"CIE LED-RGB1", "spectra/illuminants/cie_illum_LED_1nm.csv", "LED-RGB1"},
    {"NIST Mercury", "spectra/lamps/nist_cqs74_traditional_5nm.csv", "Mercury"},
    {"NIST Metal Halide", "spectra/lamps/nist_cqs74_traditional_5nm.csv", "Metal Halide"},
    {"NIST LPS", "spectra/lamps/nist_cqs74_traditional_5nm.csv", "LPS"},
};
const char* kChart = "spectra/reflectances/colorchecker_classic_ohta1997_5nm.csv";

std::vector<std::string> csvHeader(const std::string& path) {
  std::ifstream in(path);
  if (!in) fail(SourceLoc{path, 0}, "cannot open");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> cols;
  std::string cell;
  bool quoted = false;
  for (char ch : line) {
    if (ch == '"') quoted = !quoted;
    else if (ch == ',' && !quoted) cols.push_back(cell), cell.clear();
    else if (ch != '\r') cell += ch;
  }
  cols.push_back(cell);
  return cols;
}

struct Method {
  std::string name;
  // 0 wavelengths, 1 fourier, 2 cv (α = 1), 3 cv (α̂ from earlier samples), 4 cv with the lamp projected too
  int kind;
  cv::WavelengthSet set = cv::WavelengthSet::Uniform;
  int C = 0, N = 0;  // wavelengths, coefficients
};

std::vector<Method> methodsFor(int B) {
  const int cN = std::max(1, B / 3), cC = std::max(1, B - cN);
  std::vector<Method> m;
  for (auto s : {cv::WavelengthSet::Uniform, cv::WavelengthSet::Stratified, cv::WavelengthSet::Hero})
    m.push_back({cv::setName(s), 0, s, B, 0});
  m.push_back({"fourier", 1, cv::WavelengthSet::Uniform, 0, B});
  for (auto s : {cv::WavelengthSet::Uniform, cv::WavelengthSet::Stratified, cv::WavelengthSet::Hero})
    m.push_back({std::string("cv_") + cv::setName(s), 2, s, cC, cN});
  for (auto s : {cv::WavelengthSet::Uniform, cv::WavelengthSet::Stratified, cv::WavelengthSet::Hero})
    m.push_back({std::string("cv_") + cv::setName(s) + "_est", 3, s, cC, cN});
  for (auto s : {cv::WavelengthSet::Uniform, cv::WavelengthSet::Stratified, cv::WavelengthSet::Hero})
    m.push_back({std::string("cvp_") + cv::setName(s), 4, s, cC, cN});
  return m;
}

struct Patch {
  std::shared_ptr<TabulatedSpectrum> R;
  fo::XYZ truth;
  std::array<double, 3> lab;
};

double deltaE(const Vec3& xyz, const Patch& p, const fo::XYZ& white) {
  auto lab = fo::xyzToLab(fo::XYZ{xyz.x, xyz.y, xyz.z}, white);
  return fo::deltaE76(lab, p.lab);
}

class CvChartCommand : public Command {
 public:
  int run(int argc, char** argv) override {
    std::string data, out = "out/cv_chart";
    int trials = 64, maxSpp = 256;
    uint64_t seed = 1;
    using Values = cli::CommandArgs::Values;
    cli::CommandArgs args("cv-chart", kUsage);
    auto intValue = [](int& dst) {
      return [&dst](const std::string&, const Values& v) {
        dst = std::atoi(v[0].c_str());
        return std::string();
      };
    };
    args.text({"--data"}, data)
        .text({"--out", "-out"}, out)
        .option({"--trials"}, 1, intValue(trials))
        .option({"--max-spp"}, 1, intValue(maxSpp))
        .option({"--seed"}, 1,
                [&](const std::string&, const Values& v) {
                  seed = std::strtoull(v[0].c_str(), nullptr, 10);
                  return std::string();
                })
        .unknownOption([](const std::string& a) { return "unknown argument '" + a + "'"; })
        .missingValue([](const std::string& a) { return a + " needs a value"; })
        .extraArgument([](const std::string& a) { return "unknown argument '" + a + "'"; });
    if (auto status = args.parse(argc, argv)) return *status;
    if (trials < 1 || maxSpp < 1) return args.usageError("--trials and --max-spp must be >= 1");
    try {
      return runAll(findDataDir(data, kChart), out, trials, maxSpp, seed);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "cv-chart: %s\n", e.what());
      return 1;
    }
  }

 private:
  int runAll(const std::string& data, const std::string& out, int trials, int maxSpp, uint64_t seed) {
    const auto& cm = cieMatcher();
    const std::string chartPath = data + "/" + kChart;
    auto header = csvHeader(chartPath);
    std::vector<std::string> names(header.begin() + 1, header.end());
    if (names.size() != 24) fail(SourceLoc{chartPath, 1}, "expected 24 patch columns, got " + std::to_string(names.size()));
    std::vector<std::shared_ptr<TabulatedSpectrum>> refl;
    for (const auto& n : names) refl.push_back(std::make_shared<TabulatedSpectrum>(loadCsvSpectrum(chartPath, n)));

    std::filesystem::create_directories(out);
    std::ofstream csv(out + "/cv_chart.csv");
    csv << "lamp,method,budget,wavelengths,coefficients,spp,mean_de,max_de,mean_de_se\n";
    std::vector<int> spps;
    for (int n = 1; n <= maxSpp; n *= 2) spps.push_back(n);
    const std::vector<int> budgets = {4, 8, 12, 16, 24, 32};

    for (size_t li = 0; li < kLamps.size(); ++li) {
      const Lamp& L = kLamps[li];
      TabulatedSpectrum E = loadCsvSpectrum(data + "/" + L.file, L.column);
      // Normalise the lamp to luminance 1 (scale-free ΔE; keeps the numbers readable).
      double grid[fo::kGridCount];
      for (int i = 0; i < fo::kGridCount; ++i) grid[i] = E.eval(float(fo::kLambdaMin + i));
      const double yE = cm.xyzOfGrid(grid).y;
      std::vector<float> lv = E.lambdas(), vv = E.values();
      for (float& v : vv) v = float(v / yE);
      E = TabulatedSpectrum(lv, vv);
      for (int i = 0; i < fo::kGridCount; ++i) grid[i] = E.eval(float(fo::kLambdaMin + i));
      const fo::XYZ white = cm.xyzOfGrid(grid);
      std::vector<Patch> patches(24);
      for (int p = 0; p < 24; ++p) {
        double g[fo::kGridCount];
        for (int i = 0; i < fo::kGridCount; ++i) {
          const float l = float(fo::kLambdaMin + i);
          g[i] = double(refl[p]->eval(l)) * double(E.eval(l));
        }
        patches[p].R = refl[p];
        patches[p].truth = cm.xyzOfGrid(g);  // exact 1 nm integration (trapezoid), the ground truth
        patches[p].lab = fo::xyzToLab(patches[p].truth, white);
      }
      std::printf("\n%s (budget 12: wavelength methods 12, fourier 12 coefficients, cv 8 + 4)\n", L.label.c_str());
      // The second pair of columns is n = 16, or the largest n when --max-spp is below 16.
      const int nSecond = std::find(spps.begin(), spps.end(), 16) != spps.end() ? 16 : spps.back();
      const std::string meanN = "meanDE n=" + std::to_string(nSecond), maxN = "maxDE n=" + std::to_string(nSecond);
      std::printf("  %-20s %12s %12s %12s %12s\n", "method", "meanDE n=1", "maxDE n=1", meanN.c_str(), maxN.c_str());
      for (int B : budgets) {
        for (const Method& m : methodsFor(B)) {
          std::vector<double> meanDE(spps.size(), 0), maxDE(spps.size(), 0), meanSq(spps.size(), 0);
          evaluate(m, E, patches, white, cm, trials, maxSpp, seed + 7919 * li, spps, meanDE, maxDE, meanSq);
          for (size_t k = 0; k < spps.size(); ++k) {
            const double mu = meanDE[k] / trials;
            const double se = trials > 1 ? std::sqrt(std::max(0.0, meanSq[k] / trials - mu * mu) / (trials - 1)) : 0;
            csv << '"' << L.label << "\"," << m.name << ',' << B << ',' << m.C << ',' << m.N << ',' << spps[k] << ','
                << mu << ',' << maxDE[k] / trials << ',' << se << '\n';
          }
          if (B == 12) {
            auto at = [&](int n) {
              for (size_t k = 0; k < spps.size(); ++k)
                if (spps[k] == n) return k;
              return spps.size() - 1;
            };
            const size_t a = at(1), b = at(16);
            std::printf("  %-20s %12.3f %12.3f %12.3f %12.3f\n", m.name.c_str(), meanDE[a] / trials, maxDE[a] / trials,
                        meanDE[b] / trials, maxDE[b] / trials);
          }
        }
      }
    }
    std::printf("\nwrote %s/cv_chart.csv\n", out.c_str());
    return 0;
  }

  // Accumulates, per n in spps, the sum over trials of the mean and the max ΔE over the patches of
  // the n-sample estimate (and the sum of squares of the mean, for its standard error).
  void evaluate(const Method& m, const TabulatedSpectrum& E, const std::vector<Patch>& patches, const fo::XYZ& white,
                const fo::ColorMatcher& cm, int trials, int maxSpp, uint64_t seed, const std::vector<int>& spps,
                std::vector<double>& meanDE, std::vector<double>& maxDE, std::vector<double>& meanSq) const {
    // Fourier forms (only what the method uses): projections of the lamp and the patch, their
    // truncated product (the first bounce of the Fourier path) in float, as the renderer holds it.
    const int N = m.N;
    fo::Coeffs eC;
    if (N > 0) eC = fo::projectTabulated(E.lambdas().data(), E.values().data(), int(E.lambdas().size()), N).cast<float>();
    cv::EmitterWeights EW;  // the lamp's exact colour weights (cv_*: only the reflectance is a series)
    if (m.kind == 2 || m.kind == 3) EW.build([&](float l) { return E.eval(l); });
    for (int t = 0; t < trials; ++t) {
      std::vector<double> sumDE(spps.size(), 0), mx(spps.size(), 0);
      for (size_t p = 0; p < patches.size(); ++p) {
        const TabulatedSpectrum& R = *patches[p].R;
        fo::Coeffs Lc;
        Vec3 G;
        if (N > 0) {
          fo::Coeffs rC = fo::projectTabulated(R.lambdas().data(), R.values().data(), int(R.lambdas().size()), N).cast<float>();
          if (m.kind == 2 || m.kind == 3) {
            Lc = rC;  // the throughput's coefficients; the lamp enters exactly (EW)
          } else {
            Lc = fo::product(eC, rC);
            fo::XYZf g = cm.xyzZeroth(Lc);
            G = Vec3(g.x, g.y, g.z);
          }
        }
        if (m.kind == 1) {  // deterministic
          const double de = deltaE(G, patches[p], white);
          for (size_t k = 0; k < spps.size(); ++k) sumDE[k] += de, mx[k] = std::max(mx[k], de);
          continue;
        }
        Sampler smp(seed, uint64_t(t) * 1000 + p, 0);
        double acc[3] = {0, 0, 0};
        cv::AlphaStats st;
        size_t next = 0;
        float lambda[cv::kMaxWavelengths];
        int cell[cv::kMaxWavelengths];
        float frac[cv::kMaxWavelengths];
        for (int s = 1; s <= maxSpp; ++s) {
          cv::sampleWavelengths(m.set, m.C, smp, lambda);
          cv::XYZAccumulator a;
          float Ev[cv::kMaxWavelengths];
          for (int j = 0; j < m.C; ++j) {
            cv::gridCell(lambda[j], cell[j], frac[j]);
            Ev[j] = E.eval(lambda[j]);
            a.add(cv::cmfAt(cell[j], frac[j]), double(R.eval(lambda[j])) * double(Ev[j]));
          }
          cv::Terms tm;
          tm.F = a.result(m.C);
          Vec3 est = tm.F;
          if (m.kind >= 2) {
            if (m.kind == 4) {
              cv::fourierTerms(Lc, cm, m.C, lambda, cell, frac, tm.Gt, tm.G);
            } else {
              tm.Gt = tm.G = Vec3(0, 0, 0);
              cv::emitterTerms(Lc, EW, Ev, m.C, lambda, cell, frac, tm.Gt, tm.G);
            }
            Vec3 alpha(1, 1, 1);
            if (m.kind == 3) {
              double cov[3] = {0, 0, 0}, var[3] = {0, 0, 0};
              st.centred(cov, var);
              alpha = cv::alphaFromMoments(cov, var, st.n, 0.0f, 2.0f, 1.0f);
            }
            est = tm.estimate(alpha);
            st.add(tm);  // after its own use: α never sees the sample it weights
          }
          acc[0] += est.x, acc[1] += est.y, acc[2] += est.z;
          if (next < spps.size() && s == spps[next]) {
            Vec3 mean(float(acc[0] / s), float(acc[1] / s), float(acc[2] / s));
            const double de = deltaE(mean, patches[p], white);
            sumDE[next] += de;
            mx[next] = std::max(mx[next], de);
            ++next;
          }
        }
      }
      for (size_t k = 0; k < spps.size(); ++k) {
        const double mu = sumDE[k] / double(patches.size());
        meanDE[k] += mu;
        meanSq[k] += mu * mu;
        maxDE[k] += mx[k];
      }
    }
  }
};

}  // namespace
HF_REGISTER_COMMAND(CvChartCommand, "cv-chart",
                    "ColorChecker direct-illumination experiment: wavelength sampling, fourier, control variate");
}  // namespace hf
