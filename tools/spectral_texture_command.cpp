// Spectral-texture tools (docs/textures.md):
//
//   hydra-fourier make-spectral-texture CSV --out FILE.exr [--size 256x192] [--grid 6x4]
//                 [--range 380 780] [--bands-dir DIR] [--plane-mesh FILE.vsgf]
//     Builds a chart texture whose texels are the spectra of the CSV's columns (first column the
//     wavelength in nm, one column per patch, patches row-major over the grid, nearest-neighbour
//     upsampled to --size), written as a multispectral OpenEXR with one float channel "S0.<λ>nm" per
//     CSV wavelength inside --range (ZIP compressed). --bands-dir also writes the same bands as
//     single-channel EXRs "band_<λ>nm.exr" (the spectral_bands form). --plane-mesh writes a unit
//     quad (x, z in [-1, 1], y = 0, normal +y, uv (0,0) at (-1,-1) and (1,1) at (1,1)) as .vsgf.
//
//   hydra-fourier spectral-texture-table FILE.exr [--coeffs 8,12,16,32]
//     Memory of the texture as a 1 nm volume (W×H×471 floats), as its band stack (W×H×B) and as
//     M+1 coefficients (W×H×(M+1)) for each count, with the colour error of the coefficient form
//     against the band stack (CIE76 ΔE under D65, mean and max over texels) — a markdown table.
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "hydra_core/spectra/color.h"
#include "hydra_core/base/error.h"
#include "tools/args.h"
#include "tools/command.h"
#include "scene_io/image/output_files.h"
#include "hydra_core/render/scene.h"
#include "hydra_core/shading/spectral_texture.h"
#include "scene_io/hydra/vsgf.h"
#include "hydra_fourier/fourier.h"
#include "scene_io/image/spectral_texture_files.h"

namespace hf {
namespace {

namespace fo = hf::fourier;

std::string lambdaName(double l) {
  char b[32];
  if (l == std::floor(l)) {
    std::snprintf(b, sizeof b, "%dnm", int(l));
  } else {
    std::snprintf(b, sizeof b, "%g", l);
    std::string s = b;
    for (char& c : s)
      if (c == '.') c = ',';
    return s + "nm";
  }
  return b;
}

// Strict "AxB" (two positive integers).
bool parseDims(const std::string& v, int& a, int& b) {
  char* end = nullptr;
  long x = std::strtol(v.c_str(), &end, 10);
  if (end == v.c_str() || *end != 'x') return false;
  const char* s2 = end + 1;
  long y = std::strtol(s2, &end, 10);
  if (end == s2 || *end != '\0' || x <= 0 || y <= 0 || x > (1 << 16) || y > (1 << 16)) return false;
  a = int(x), b = int(y);
  return true;
}
bool parseNumber(const std::string& v, double& out) {
  char* end = nullptr;
  out = std::strtod(v.c_str(), &end);
  return end != v.c_str() && *end == '\0' && std::isfinite(out);
}

const char* kMakeUsage =
    "usage: hydra-fourier make-spectral-texture CSV -out FILE.exr [--size WxH] [--grid COLSxROWS]\n"
    "                     [--range LO HI] [--bands-dir DIR] [--plane-mesh FILE.vsgf]\n"
    "  CSV: a header line, then rows 'lambda_nm,v1,...,vN' with exactly COLS x ROWS patch columns\n"
    "  (default grid 6x4, size 256x192, range 380 780 nm). Writes a multispectral OpenEXR (one channel\n"
    "  S0.<lambda>nm per CSV wavelength in the range); --bands-dir also one EXR per band; --plane-mesh a\n"
    "  unit quad (.vsgf). All files are written together or not at all.\n";

class MakeSpectralTextureCommand : public Command {
 public:
  int run(int argc, char** argv) override {
    std::string csv, out, bandsDir, planeMesh;
    int W = 256, H = 192, cols = 6, rows = 4;
    double lo = 380, hi = 780;
    using Values = cli::CommandArgs::Values;
    cli::CommandArgs args("hydra-fourier make-spectral-texture", kMakeUsage);
    args.text({"-out", "--out"}, out)
        .option({"--size"}, 1,
                [&](const std::string&, const Values& v) {
                  return parseDims(v[0], W, H) ? std::string()
                                               : "--size expects WxH with positive integers, got '" + v[0] + "'";
                })
        .option({"--grid"}, 1,
                [&](const std::string&, const Values& v) {
                  return parseDims(v[0], cols, rows)
                             ? std::string()
                             : "--grid expects COLSxROWS with positive integers, got '" + v[0] + "'";
                })
        .option({"--range"}, 2,
                [&](const std::string&, const Values& v) {
                  if (!parseNumber(v[0], lo) || !parseNumber(v[1], hi))
                    return "--range expects two numbers (nm), got '" + v[0] + " " + v[1] + "'";
                  if (!(lo < hi)) return "--range LO HI needs LO < HI, got " + num(lo) + " " + num(hi);
                  return std::string();
                })
        .text({"--bands-dir"}, bandsDir)
        .text({"--plane-mesh"}, planeMesh)
        .positional(csv);
    if (auto status = args.parse(argc, argv)) return *status;
    if (csv.empty() != out.empty()) return args.usageError(csv.empty() ? "missing the CSV file" : "missing -out FILE.exr");
    if (csv.empty() && planeMesh.empty()) return args.usageError("nothing to do");
    if (!out.empty()) {
      std::string ext = std::filesystem::path(out).extension().string();
      for (char& c : ext) c = char(std::tolower((unsigned char)c));
      if (ext != ".exr")
        return args.usageError("-out must be an OpenEXR file (.exr): a spectral texture has one channel per band, got '" + out + "'");
    }
    try {
      return make(csv, out, W, H, cols, rows, lo, hi, bandsDir, planeMesh);
    } catch (const Error& e) {
      std::fprintf(stderr, "hydra-fourier make-spectral-texture: %s\n", e.what());
      return 1;
    }
  }

 private:
  static std::string num(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
  }

  int make(const std::string& csv, const std::string& out, int W, int H, int cols, int rows, double lo, double hi,
           const std::string& bandsDir, const std::string& planeMesh) {
    // Every file is written to a temporary first and committed at the end, all or none.
    OutputFiles files;
    std::vector<std::string> report;
    if (!planeMesh.empty()) {
      Mesh m;
      m.positions = {{-1, 0, -1}, {1, 0, -1}, {1, 0, 1}, {-1, 0, 1}};
      m.normals = {{0, 1, 0}, {0, 1, 0}, {0, 1, 0}, {0, 1, 0}};
      m.texcoords = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
      // clockwise seen from +y (HydraCore3's winding)
      m.indices = {0, 1, 2, 0, 2, 3};
      m.materialIds = {0, 0};
      files.addBytes(planeMesh, writeVsgf(m));
      report.push_back("wrote " + planeMesh);
    }
    bool createdBandsDir = false;
    if (!csv.empty()) {
      // CSV: header, then λ,v1,v2,...
      std::ifstream in(csv);
      if (!in) fail(csv + ": cannot open");
      std::string line;
      std::getline(in, line);
      std::vector<double> lam;
      std::vector<std::vector<double>> patch(size_t(cols) * rows);  // [patch][band]
      int lineNo = 1;
      while (std::getline(in, line)) {
        ++lineNo;
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        std::stringstream ss(line);
        std::string cell;
        std::vector<double> v;
        while (std::getline(ss, cell, ',')) {
          char* end = nullptr;
          double d = std::strtod(cell.c_str(), &end);
          while (end && (*end == ' ' || *end == '\t' || *end == '\r')) ++end;
          if (end == cell.c_str() || *end != '\0' || !std::isfinite(d))
            fail(SourceLoc{csv, lineNo}, "not a number: '" + cell + "'");
          v.push_back(d);
        }
        if (v.size() != size_t(cols) * rows + 1)
          fail(SourceLoc{csv, lineNo}, "--grid " + std::to_string(cols) + "x" + std::to_string(rows) + " needs exactly " +
                                           std::to_string(cols * rows) + " patch columns, the row has " +
                                           std::to_string(v.size() - 1));
        if (v[0] < lo - 1e-9 || v[0] > hi + 1e-9) continue;
        lam.push_back(v[0]);
        for (int p = 0; p < cols * rows; ++p) patch[p].push_back(v[1 + p]);
      }
      if (lam.empty()) fail(csv + ": no wavelengths inside the range " + num(lo) + ".." + num(hi) + " nm");
      const size_t B = lam.size();
      Image tex(W, H, int(B));
      // Zero-padded so that the alphabetical channel order OpenEXR stores is the wavelength order.
      tex.channelNames = spectralChannelNames(lam);
      for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
          const int p = (y * rows / H) * cols + (x * cols / W);
          for (size_t b = 0; b < B; ++b) tex.data[(size_t(y) * W + x) * B + b] = float(patch[p][b]);
        }
      files.addImage(out, tex);
      char b[256];
      std::snprintf(b, sizeof b, ": %dx%d, %zu bands %g..%g nm, %d patches", W, H, B, lam.front(), lam.back(), cols * rows);
      report.push_back("wrote " + out + b);
      if (!bandsDir.empty()) {
        std::error_code ec;
        if (!std::filesystem::is_directory(bandsDir, ec)) {
          std::filesystem::create_directories(bandsDir, ec);
          if (ec) fail(bandsDir + ": cannot create the folder: " + ec.message());
          createdBandsDir = true;
        }
        try {
          Image one(W, H, 1);
          one.channelNames = {"Y"};
          for (size_t b2 = 0; b2 < B; ++b2) {
            for (size_t i = 0; i < one.data.size(); ++i) one.data[i] = tex.data[i * B + b2];
            files.addImage((std::filesystem::path(bandsDir) / ("band_" + lambdaName(lam[b2]) + ".exr")).string(), one);
          }
          files.commit();
        } catch (const Error&) {
          files.discard();
          if (createdBandsDir) std::filesystem::remove(bandsDir, ec);  // the folder made here, still empty
          throw;
        }
        report.push_back("wrote " + std::to_string(B) + " band images to " + bandsDir);
      }
    }
    files.commit();
    for (const auto& r : report) std::printf("%s\n", r.c_str());
    return 0;
  }
};

const char* kTableUsage =
    "usage: hydra-fourier spectral-texture-table FILE.exr [--coeffs 8,12,16,32]\n"
    "  Memory of a spectral texture as a 1 nm volume, as its band stack and as M+1 coefficients for\n"
    "  each count (1..64), with the colour error of the coefficient form (a markdown table).\n";

class SpectralTextureTableCommand : public Command {
 public:
  int run(int argc, char** argv) override {
    std::string file;
    std::vector<int> counts = {8, 12, 16, 32};
    cli::CommandArgs args("hydra-fourier spectral-texture-table", kTableUsage);
    args.option({"--coeffs"}, 1,
                [&](const std::string&, const cli::CommandArgs::Values& v) {
                  counts.clear();
                  std::stringstream ss(v[0]);
                  std::string c;
                  while (std::getline(ss, c, ',')) {
                    char* end = nullptr;
                    long n = std::strtol(c.c_str(), &end, 10);
                    if (end == c.c_str() || *end != '\0' || n < 1 || n > fo::kMaxCoeffs)
                      return "--coeffs expects a comma-separated list of counts in 1.." +
                             std::to_string(fo::kMaxCoeffs) + ", got '" + v[0] + "'";
                    counts.push_back(int(n));
                  }
                  if (counts.empty()) return std::string("--coeffs expects at least one count");
                  return std::string();
                })
        .positional(file);
    if (auto status = args.parse(argc, argv)) return *status;
    if (file.empty()) return args.usageError("missing the spectral EXR file");
    try {
      table(file, counts);
    } catch (const Error& e) {
      std::fprintf(stderr, "hydra-fourier spectral-texture-table: %s\n", e.what());
      return 1;
    }
    return 0;
  }

 private:
  void table(const std::string& file, const std::vector<int>& counts) {
    auto st = loadSpectralEXR(file, SourceLoc{file, 0});
    const int W = st->width(), H = st->height(), B = st->bands();
    static const fo::ColorMatcher cm(cieX(), cieY(), cieZ());
    double d65[fo::kGridCount];
    for (int i = 0; i < fo::kGridCount; ++i) d65[i] = cieD65()[i];
    const fo::XYZ white = cm.xyzOfGrid(d65);
    const fo::XYZ wn{white.x / white.y, 1.0, white.z / white.y};
    auto lab = [&](fo::XYZ x) { return fo::xyzToLab({x.x / white.y, x.y / white.y, x.z / white.y}, wn); };
    // Unique texels (with multiplicity), reference Lab per texel.
    std::map<std::vector<float>, int> uniq;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) ++uniq[std::vector<float>(st->texelBands(x, y), st->texelBands(x, y) + B)];
    std::vector<double> lamd(st->lambdas().begin(), st->lambdas().end());
    const double texels = double(W) * H;
    auto mib = [](double bytes) { return bytes / (1024.0 * 1024.0); };
    std::printf("texture %s: %dx%d, %d bands (%g..%g nm), %zu distinct texel spectra\n\n", file.c_str(), W, H, B,
                st->lambdas().front(), st->lambdas().back(), uniq.size());
    std::printf("| form | floats per texel | memory (MiB) | vs 1 nm volume | ΔE76 trunc. product with D65_M: mean / max | ΔE76 r_M under exact D65: mean / max |\n");
    std::printf("|---|---:|---:|---:|---|---|\n");
    std::printf("| 1 nm spectral volume (360..830) | %d | %.3f | 1 | – | – |\n", fo::kGridCount, mib(texels * fo::kGridCount * 4));
    std::printf("| band stack (as loaded) | %d | %.3f | 1/%.1f | 0 (reference) | 0 (reference) |\n", B, mib(texels * B * 4),
                double(fo::kGridCount) / B);
    for (int n : counts) {
      const fo::CoeffsD d65c = fo::projectGrid(d65, n);
      fo::CosineLut lut(cm, n);
      double sumA = 0, maxA = 0, sumB = 0, maxB = 0;
      for (const auto& [bands, mult] : uniq) {
        std::vector<double> v(bands.begin(), bands.end());
        double grid[fo::kGridCount], prod[fo::kGridCount];
        for (int i = 0; i < fo::kGridCount; ++i) {
          grid[i] = fo::evalTabulated(lamd.data(), v.data(), B, fo::kLambdaMin + i);
          prod[i] = grid[i] * d65[i];
        }
        const auto ref = lab(cm.xyzOfGrid(prod));
        const fo::CoeffsD r = fo::projectTabulated(lamd.data(), v.data(), B, n);
        // (a) the renderer's path: truncated product r_M · D65_M, colour from the zeroth coefficient
        const double dA = fo::deltaE76(ref, lab(cm.xyzZeroth(fo::product(r, d65c))));
        // (b) the M-term reconstruction of r under the exact D65
        double rec[fo::kGridCount];
        lut.reconstruct(r, rec);
        for (int i = 0; i < fo::kGridCount; ++i) rec[i] *= d65[i];
        const double dB = fo::deltaE76(ref, lab(cm.xyzOfGrid(rec)));
        sumA += dA * mult;
        sumB += dB * mult;
        maxA = std::max(maxA, dA);
        maxB = std::max(maxB, dB);
      }
      std::printf("| M+1 = %d coefficients | %d | %.3f | 1/%.1f | %.3f / %.3f | %.3f / %.3f |\n", n, n, mib(texels * n * 4),
                  double(fo::kGridCount) / n, sumA / texels, maxA, sumB / texels, maxB);
    }
  }
};

}  // namespace

HF_REGISTER_COMMAND(MakeSpectralTextureCommand, "make-spectral-texture",
                    "build a multispectral EXR chart from a CSV of spectra (docs/textures.md)");
HF_REGISTER_COMMAND(SpectralTextureTableCommand, "spectral-texture-table",
                    "memory of a spectral texture as 1 nm volume / bands / M+1 coefficients, with ΔE per M");

}  // namespace hf
