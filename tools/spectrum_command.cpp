// `hydra-fourier spectrum FILE.spd|FILE.csv[:column] [--coefficients N] [--json] [--plot out.png] [--min-m]`
// Projects a tabulated spectrum to N = M+1 Fourier coefficients (convention P, hydra_fourier) and
// prints the coefficients, XYZ by each conversion method (zeroth coefficient, cosine LUT, Clenshaw
// series, MESE) next to the 1 nm reference, and the reconstruction error (max / RMS over the 1 nm
// grid). --min-m adds the smallest M with CIE76 ΔE < 1 (as an emitter, Y normalised to 1, D65
// white; and, for values in [0,1], as a reflectance under D65). --plot writes a PNG via
// /usr/bin/python3 + matplotlib. Exit codes: 0 ok, 1 error (file:line: message), 2 usage.
#include <unistd.h>

#include <cctype>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "hydra_core/spectra/color.h"
#include "hydra_core/base/error.h"
#include "tools/args.h"
#include "tools/command.h"
#include "scene_io/image/output_files.h"
#include "hydra_core/spectra/spectrum.h"
#include "hydra_fourier/fourier.h"
#include "scene_io/hydra/spectrum_files.h"

namespace hf {
namespace {

namespace fo = hf::fourier;

const char* kUsage =
    "usage: hydra-fourier spectrum FILE.spd|FILE.csv[:column] [--coefficients N] [--json] [--plot out.png]\n"
    "                              [--min-m]\n"
    "  N = M+1 coefficients, 1..64 (default 16; --coeffs is the same). Also printed: the luminance the\n"
    "  spectrum has as a light (multiplier 1; RGB white has 1) and the multiplier that gives 1.\n"
    "  Coefficients in convention P: c_k = (1/pi) int_{-pi}^{0} f cos(k phi),\n"
    "  phi = pi (lambda-360)/470 - pi, f = c0 + 2 sum c_k cos(k phi); outside the tabulated range the\n"
    "  outermost value is held. XYZ = int f cmf dlambda / int ybar dlambda (CIE 1931 2 deg, 1 nm).\n";

// Line number (1-based) of the idx-th data row of a spectrum file, for messages; 0 if unknown.
int dataLine(const std::string& pathAndColumn, int idx) {
  std::string path = pathAndColumn;
  const auto csvPos = path.find(".csv:");
  if (csvPos != std::string::npos) path = path.substr(0, csvPos + 4);
  const bool csv = path.size() > 4 && path.substr(path.size() - 4) == ".csv";
  std::ifstream in(path);
  std::string line;
  int lineNo = 0, data = 0;
  bool header = csv;
  while (std::getline(in, line)) {
    ++lineNo;
    size_t p = line.find_first_not_of(" \t\r");
    if (p == std::string::npos || line[p] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    if (data++ == idx) return lineNo;
  }
  return 0;
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}
std::string xyzJson(const fo::XYZ& v) {
  std::string s("[");  // appended piecewise (GCC 12 warns falsely on "[" + std::string)
  s.append(num(v.x)).append(", ").append(num(v.y)).append(", ").append(num(v.z)).append("]");
  return s;
}

struct MinMResult {
  int m = -1;
  double deAtM = 0;
};
// Smallest M with ΔE < 1 for every M' ≥ M up to 63 (xyzAt(n) with n = M+1).
template <class F>
MinMResult minM(const F& xyzAt, const fo::XYZ& ref, double yScale) {
  auto lab = [&](const fo::XYZ& v) { return fo::xyzToLab({v.x / yScale, v.y / yScale, v.z / yScale}); };
  const auto labRef = lab(ref);
  MinMResult r;
  int last = -1;
  double lastDe = 0;
  for (int n = fo::kMaxCoeffs; n >= 1; --n) {
    const double de = fo::deltaE76(lab(xyzAt(n)), labRef);
    if (de < 1 && (n == fo::kMaxCoeffs || last == n + 1)) last = n, lastDe = de;
  }
  if (last > 0) r.m = last - 1, r.deAtM = lastDe;
  return r;
}

const char* kPlotScript = R"PY(
import sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
rows = [list(map(float, l.split())) for l in open(sys.argv[1]) if l.strip()]
lam = [r[0] for r in rows]
fig, ax = plt.subplots(figsize=(8, 4.5), dpi=100)
ax.plot(lam, [r[1] for r in rows], "k-", lw=1.5, label="data (piecewise linear)")
ax.plot(lam, [r[2] for r in rows], "C0-", lw=1.2, label="Fourier series")
ax.plot(lam, [r[3] for r in rows], "C1--", lw=1.2, label=sys.argv[4])
ax.plot(lam, [r[4] for r in rows], "C2:", lw=1.2, label="Jackson window")
ax.set_xlabel("wavelength (nm)")
ax.set_xlim(360, 830)
ax.set_title(sys.argv[3])
ax.grid(alpha=0.3)
ax.legend()
fig.tight_layout()
fig.savefig(sys.argv[2])
)PY";

// A shell word in single quotes ('\'' for a quote inside).
std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

// Writes the plot to `out` (a temporary of OutputFiles; its extension picks the format).
bool writePlot(const std::string& out, const std::string& title, const std::vector<double>& data,
               const fo::CoeffsD& c, std::string& err) {
  std::error_code ec;
  const std::string base = (std::filesystem::temp_directory_path(ec) /
                            ("hydra-fourier-plot-" + std::to_string(::getpid()) + "-" + std::to_string(std::rand())))
                               .string();
  const std::string dat = base + ".txt", py = base + ".py";
  std::string mesLabel;
  {
    std::ofstream d(dat), s(py);
    if (!d || !s) {
      err = "cannot write temporary files in " + std::filesystem::temp_directory_path(ec).string();
      return false;
    }
    // Reflectance-like data (all values in [0, 1]): bounded MESE; otherwise the unbounded one.
    bool bounded = true;
    for (double x : data) bounded = bounded && x >= 0 && x <= 1;
    mesLabel = bounded ? "bounded MESE" : "MESE";
    fo::Mese mese(c);
    fo::BoundedMese bmese(c);
    for (int i = 0; i < fo::kGridCount; ++i) {
      const double l = fo::kLambdaMin + i;
      d << l << " " << data[i] << " " << fo::evalSeries(c, l) << " " << (bounded ? bmese.eval(l) : mese.eval(l)) << " "
        << fo::evalWindowed(c, l, fo::Window::Jackson) << "\n";
    }
    s << kPlotScript;
  }
  std::string safeTitle;
  for (char ch : title) safeTitle += (std::isalnum((unsigned char)ch) || std::strchr(" ._:-()/+=", ch)) ? ch : '_';
  const std::string cmd = "/usr/bin/python3 " + shellQuote(py) + " " + shellQuote(dat) + " " + shellQuote(out) + " " +
                          shellQuote(safeTitle) + " " + shellQuote(mesLabel) + " 2>&1";
  const int rc = std::system(cmd.c_str());
  std::remove(dat.c_str());
  std::remove(py.c_str());
  if (rc != 0) {
    err = "plot failed (needs /usr/bin/python3 with matplotlib): exit status " + std::to_string(rc);
    return false;
  }
  return true;
}

class SpectrumCommand : public Command {
 public:
  int run(int argc, char** argv) override {
    std::string file, plot;
    int n = 16;
    bool json = false, wantMinM = false;
    cli::CommandArgs args("hydra-fourier spectrum", kUsage);
    args.option({"--coefficients", "--coeffs"}, 1,
                [&](const std::string& flag, const cli::CommandArgs::Values& v) {
                  char* end = nullptr;
                  const long x = std::strtol(v[0].c_str(), &end, 10);
                  if (!end || *end || x < 1 || x > fo::kMaxCoeffs) return flag + " expects an integer in 1..64";
                  n = int(x);
                  return std::string();
                })
        .flag({"--json"}, json)
        .flag({"--min-m"}, wantMinM)
        .text({"--plot"}, plot)
        .positional(file);
    if (auto status = args.parse(argc, argv)) return *status;
    if (file.empty()) return args.usageError("missing spectrum file");
    try {
      return runFor(file, n, json, plot, wantMinM);
    } catch (const fo::FourierError& e) {
      const int line = e.index() >= 0 ? dataLine(file, e.index()) : 0;
      std::fprintf(stderr, "%s: %s\n", (line > 0 ? file + ":" + std::to_string(line) : file).c_str(), e.what());
      return 1;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "hydra-fourier spectrum: %s\n", e.what());
      return 1;
    }
  }

 private:
  int runFor(const std::string& file, int n, bool json, const std::string& plot, bool wantMinM) {
    const TabulatedSpectrum spec = loadSpectrumFile(file);
    std::vector<double> l(spec.lambdas().begin(), spec.lambdas().end());
    std::vector<double> v(spec.values().begin(), spec.values().end());
    const int count = int(l.size());
    const fo::ColorMatcher cm(cieX(), cieY(), cieZ());
    const fo::CoeffsD c = fo::projectTabulated(l.data(), v.data(), count, n);

    // Reference: the piecewise-linear data on the 1 nm grid, trapezoid (the library's rule).
    std::vector<double> grid(fo::kGridCount);
    for (int i = 0; i < fo::kGridCount; ++i) grid[i] = fo::evalTabulated(l.data(), v.data(), count, 360.0 + i);
    const fo::XYZ ref = cm.xyzOfGrid(grid.data());
    const fo::CosineLut lut(cm, n);
    const fo::XYZ xZeroth = cm.xyzZeroth(c), xLut = lut.xyz(c), xSeries = cm.xyzSeries(c), xMese = cm.xyzMese(c);

    double maxErr = 0, sumSq = 0, maxErrM = 0, sumSqM = 0, vmin = 1e300, vmax = -1e300;
    fo::Mese mese(c);
    for (int i = 0; i < fo::kGridCount; ++i) {
      const double e = fo::evalSeries(c, 360.0 + i) - grid[i], em = mese.eval(360.0 + i) - grid[i];
      maxErr = std::max(maxErr, std::abs(e));
      sumSq += e * e;
      maxErrM = std::max(maxErrM, std::abs(em));
      sumSqM += em * em;
      vmin = std::min(vmin, grid[i]);
      vmax = std::max(vmax, grid[i]);
    }
    const double rms = std::sqrt(sumSq / fo::kGridCount), rmsM = std::sqrt(sumSqM / fo::kGridCount);

    MinMResult emitM, reflM;
    bool haveRefl = false;
    if (wantMinM) {
      if (ref.y > 0)
        emitM = minM([&](int k) { return cm.xyzZeroth(fo::projectTabulated(l.data(), v.data(), count, k)); }, ref, ref.y);
      if (vmin >= 0 && vmax <= 1) {
        haveRefl = true;
        std::vector<double> d65(fo::kGridCount), prod(fo::kGridCount);
        for (int i = 0; i < fo::kGridCount; ++i) d65[i] = cieD65()[i], prod[i] = d65[i] * grid[i];
        const fo::XYZ refR = cm.xyzOfGrid(prod.data()), white = cm.xyzOfGrid(d65.data());
        reflM = minM(
            [&](int k) {
              return cm.xyzZeroth(fo::product(fo::projectTabulated(l.data(), v.data(), count, k), fo::projectGrid(d65.data(), k)));
            },
            refR, white.y);
      }
    }

    // The plot is made (into a temporary file) before anything is printed: a plot that cannot be
    // written fails the command with no results printed; it is committed after printing.
    OutputFiles files;
    if (!plot.empty())
      files.addWith(plot, [&](const std::string& tmp) {
        std::string err;
        if (!writePlot(tmp, file + " (M = " + std::to_string(n - 1) + ")", grid, c, err)) fail(plot + ": " + err);
      });

    if (json) {
      std::string s = "{\n  \"file\": \"" + file + "\",\n  \"convention\": \"P\",\n  \"coeffs\": [";
      for (int k = 0; k < n; ++k) s += (k ? ", " : "") + num(c.c[k]);
      s += "],\n  \"xyz\": {\"reference\": " + xyzJson(ref) + ", \"zeroth\": " + xyzJson(xZeroth) +
           ", \"lut\": " + xyzJson(xLut) + ", \"series\": " + xyzJson(xSeries) + ", \"mese\": " + xyzJson(xMese) +
           "},\n  \"reconstruction_error\": {\"series\": {\"max\": " + num(maxErr) + ", \"rms\": " + num(rms) +
           "}, \"mese\": {\"max\": " + num(maxErrM) + ", \"rms\": " + num(rmsM) + "}}" +
           ",\n  \"as_light\": {\"luminance\": " + num(ref.y) + ", \"multiplier_for_luminance_1\": " +
           (ref.y > 0 ? num(1.0 / ref.y) : std::string("null")) + "}";
      if (wantMinM) {
        s += ",\n  \"min_m\": {\"emitter\": " + std::to_string(emitM.m);
        if (haveRefl) s += ", \"reflectance_under_d65\": " + std::to_string(reflM.m);
        s += "}";
      }
      s += "\n}\n";
      std::fputs(s.c_str(), stdout);
    } else {
      std::printf("%s: %d samples, %.6g..%.6g nm; %d coefficients (M = %d), convention P\n", file.c_str(), count,
                  l.front(), l.back(), n, n - 1);
      for (int k = 0; k < n; ++k) std::printf("  c[%2d] = % .10e\n", k, c.c[k]);
      auto row = [](const char* name, const fo::XYZ& x) { std::printf("  %-10s X = %.8g  Y = %.8g  Z = %.8g\n", name, x.x, x.y, x.z); };
      std::printf("XYZ (/ integral of ybar):\n");
      row("reference", ref);
      row("zeroth", xZeroth);
      row("lut", xLut);
      row("series", xSeries);
      row("mese", xMese);
      std::printf("reconstruction error over 360..830 nm (1 nm): series max %.4g rms %.4g; mese max %.4g rms %.4g\n",
                  maxErr, rms, maxErrM, rmsM);
      // As a light (docs/lights.md, "Units of light spectra"): luminance Y with multiplier 1, on the
      // scale where a flat spectrum of 1 (and RGB white) has Y = 1.
      if (ref.y > 0) {
        std::printf("as a light   luminance %.6g with multiplier 1 (RGB white: 1); multiplier %.6g gives luminance 1\n",
                    ref.y, 1.0 / ref.y);
        if (ref.y > 3 || ref.y < 0.3)
          std::printf("note         used as a lamp spectrum as it is, this is %.3g x as bright as RGB white%s\n", ref.y,
                      ref.y > 3 ? " (CIE tables are normalised to 100 at 560 nm or similar)" : "");
      } else {
        std::printf("as a light   luminance %.6g: no visible light\n", ref.y);
      }
      if (wantMinM) {
        std::printf("min M for CIE76 dE < 1: emitter %s", emitM.m >= 0 ? std::to_string(emitM.m).c_str() : "> 63");
        if (haveRefl) std::printf(", reflectance under D65 %s", reflM.m >= 0 ? std::to_string(reflM.m).c_str() : "> 63");
        std::printf("\n");
      }
    }
    if (!plot.empty()) {
      files.commit();
      if (!json) std::printf("plot written to %s\n", plot.c_str());
    }
    return 0;
  }
};

}  // namespace

HF_REGISTER_COMMAND(SpectrumCommand, "spectrum", "project a spectrum file to Fourier coefficients; XYZ and error");

}  // namespace hf
