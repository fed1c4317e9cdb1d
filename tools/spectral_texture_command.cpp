// Spectral-texture tools (docs/SPECTRAL_TEXTURES.md):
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
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>

#include "hydra_core/color.h"
#include "hydra_core/error.h"
#include "hydra_core/integrator.h"
#include "hydra_core/scene.h"
#include "hydra_core/spectral_texture.h"
#include "hydra_core/vsgf.h"
#include "hydra_fourier/fourier.h"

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

bool writeExr(const std::string& path, int w, int h, const std::vector<std::string>& names, const std::vector<float>& px,
              std::string& err) {
  auto out = OIIO::ImageOutput::create(path);
  if (!out) {
    err = OIIO::geterror();
    return false;
  }
  OIIO::ImageSpec spec(w, h, int(names.size()), OIIO::TypeDesc::FLOAT);
  spec.channelnames = names;
  spec.alpha_channel = -1;
  spec.attribute("compression", "zip");
  if (!out->open(path, spec) || !out->write_image(OIIO::TypeDesc::FLOAT, px.data())) {
    err = out->geterror();
    return false;
  }
  out->close();
  return true;
}

class MakeSpectralTextureCommand : public Command {
 public:
  int run(int argc, char** argv) override {
    std::string csv, out, bandsDir, planeMesh;
    int W = 256, H = 192, cols = 6, rows = 4;
    double lo = 380, hi = 780;
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto next = [&]() -> std::string {
        if (i + 1 >= argc) throw std::runtime_error(a + " needs a value");
        return argv[++i];
      };
      if (a == "--out") out = next();
      else if (a == "--size") { if (std::sscanf(next().c_str(), "%dx%d", &W, &H) != 2) return usage(); }
      else if (a == "--grid") { if (std::sscanf(next().c_str(), "%dx%d", &cols, &rows) != 2) return usage(); }
      else if (a == "--range") { lo = std::atof(next().c_str()); hi = std::atof(next().c_str()); }
      else if (a == "--bands-dir") bandsDir = next();
      else if (a == "--plane-mesh") planeMesh = next();
      else if (!a.empty() && a[0] != '-' && csv.empty()) csv = a;
      else return usage();
    }
    if (!planeMesh.empty()) {
      Mesh m;
      m.positions = {{-1, 0, -1}, {1, 0, -1}, {1, 0, 1}, {-1, 0, 1}};
      m.normals = {{0, 1, 0}, {0, 1, 0}, {0, 1, 0}, {0, 1, 0}};
      m.texcoords = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
      // clockwise seen from +y (HydraCore3's winding)
      m.indices = {0, 1, 2, 0, 2, 3};
      m.materialIds = {0, 0};
      std::ofstream o(planeMesh, std::ios::binary);
      const std::string b = writeVsgf(m);
      o.write(b.data(), std::streamsize(b.size()));
      if (!o) fail(planeMesh + ": cannot write");
      std::printf("wrote %s\n", planeMesh.c_str());
    }
    if (csv.empty() || out.empty()) return planeMesh.empty() ? usage() : 0;
    if (W <= 0 || H <= 0 || cols <= 0 || rows <= 0) return usage();
    // CSV: header, then λ,v1,v2,...
    std::ifstream in(csv);
    if (!in) fail(csv + ": cannot open");
    std::string line;
    std::getline(in, line);
    std::vector<double> lam;
    std::vector<std::vector<double>> patch;  // [patch][band]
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
        if (end == cell.c_str() || !std::isfinite(d)) fail(SourceLoc{csv, lineNo}, "not a number: '" + cell + "'");
        v.push_back(d);
      }
      if (v.size() < size_t(cols * rows) + 1)
        fail(SourceLoc{csv, lineNo}, "needs " + std::to_string(cols * rows) + " patch columns, has " + std::to_string(v.size() - 1));
      if (v[0] < lo - 1e-9 || v[0] > hi + 1e-9) continue;
      lam.push_back(v[0]);
      patch.resize(size_t(cols * rows));
      for (int p = 0; p < cols * rows; ++p) patch[p].push_back(v[1 + p]);
    }
    if (lam.empty()) fail(csv + ": no wavelengths inside the range");
    const size_t B = lam.size();
    // Zero-padded so that the alphabetical channel order OpenEXR stores is the wavelength order.
    std::vector<std::string> names = spectralChannelNames(lam);
    std::vector<float> px(size_t(W) * H * B);
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const int p = (y * rows / H) * cols + (x * cols / W);
        for (size_t b = 0; b < B; ++b) px[(size_t(y) * W + x) * B + b] = float(patch[p][b]);
      }
    std::string err;
    if (!writeExr(out, W, H, names, px, err)) fail(out + ": cannot write EXR (" + err + ")");
    std::printf("wrote %s: %dx%d, %zu bands %g..%g nm, %d patches\n", out.c_str(), W, H, B, lam.front(), lam.back(), cols * rows);
    if (!bandsDir.empty()) {
      std::filesystem::create_directories(bandsDir);
      std::vector<float> one(size_t(W) * H);
      for (size_t b = 0; b < B; ++b) {
        for (size_t i = 0; i < one.size(); ++i) one[i] = px[i * B + b];
        const std::string f = (std::filesystem::path(bandsDir) / ("band_" + lambdaName(lam[b]) + ".exr")).string();
        if (!writeExr(f, W, H, {"Y"}, one, err)) fail(f + ": cannot write EXR (" + err + ")");
      }
      std::printf("wrote %zu band images to %s\n", B, bandsDir.c_str());
    }
    return 0;
  }

 private:
  static int usage() {
    std::fprintf(stderr,
                 "usage: hydra-fourier make-spectral-texture CSV --out FILE.exr [--size WxH] [--grid COLSxROWS]\n"
                 "                     [--range LO HI] [--bands-dir DIR] [--plane-mesh FILE.vsgf]\n");
    return 2;
  }
};

class SpectralTextureTableCommand : public Command {
 public:
  int run(int argc, char** argv) override {
    std::string file;
    std::vector<int> counts = {8, 12, 16, 32};
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--coeffs" && i + 1 < argc) {
        counts.clear();
        std::stringstream ss(argv[++i]);
        std::string c;
        while (std::getline(ss, c, ',')) counts.push_back(std::atoi(c.c_str()));
      } else if (!a.empty() && a[0] != '-' && file.empty()) {
        file = a;
      } else {
        std::fprintf(stderr, "usage: hydra-fourier spectral-texture-table FILE.exr [--coeffs 8,12,16,32]\n");
        return 2;
      }
    }
    if (file.empty()) {
      std::fprintf(stderr, "usage: hydra-fourier spectral-texture-table FILE.exr [--coeffs 8,12,16,32]\n");
      return 2;
    }
    for (int n : counts)
      if (n < 1 || n > fo::kMaxCoeffs) fail("--coeffs: counts must be 1.." + std::to_string(fo::kMaxCoeffs));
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
    return 0;
  }
};

}  // namespace

HF_REGISTER_COMMAND(MakeSpectralTextureCommand, "make-spectral-texture",
                    "build a multispectral EXR chart from a CSV of spectra (docs/SPECTRAL_TEXTURES.md)");
HF_REGISTER_COMMAND(SpectralTextureTableCommand, "spectral-texture-table",
                    "memory of a spectral texture as 1 nm volume / bands / M+1 coefficients, with ΔE per M");

}  // namespace hf
