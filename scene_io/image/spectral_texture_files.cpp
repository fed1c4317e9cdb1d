// Spectral texture files: multispectral EXR (Fichet / pbrt-v4 "S0.<λ>nm" channels) and stacks of
// per-band images. See spectral_texture_files.h and docs/textures.md.
#include "scene_io/image/spectral_texture_files.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <regex>
#include <set>

#include "hydra_core/spectra/color.h"
#include "scene_io/image/image_files.h"
#include "scene_io/image/image_io.h"
#include "scene_io/image/texture_files.h"

namespace hf {

namespace fs = std::filesystem;

bool parseSpectralChannel(const std::string& name, float& lambda) {
  // S0.<digits>[(,|.)<digits>]nm
  static const std::regex re(R"(^S0\.([0-9]+)(?:[,.]([0-9]+))?nm$)");
  std::smatch m;
  if (!std::regex_match(name, m, re)) return false;
  std::string num = m[1].str();
  if (m[2].matched) num += "." + m[2].str();
  lambda = std::strtof(num.c_str(), nullptr);
  return std::isfinite(lambda);
}

std::vector<std::string> spectralChannelNames(const std::vector<double>& lambdas) {
  int intWidth = 1, decimals = 0;
  for (double l : lambdas) {
    char b[64];
    std::snprintf(b, sizeof b, "%.0f", std::floor(std::abs(l)));
    intWidth = std::max(intWidth, int(std::strlen(b)));
    // up to 3 decimals are kept (0.001 nm)
    double frac = std::abs(l) - std::floor(std::abs(l));
    for (int d = 0; d <= 3; ++d) {
      double scaled = frac * std::pow(10.0, d);
      if (std::abs(scaled - std::round(scaled)) < 1e-6) {
        decimals = std::max(decimals, d);
        break;
      }
      if (d == 3) decimals = 3;
    }
  }
  std::vector<std::string> names;
  for (double l : lambdas) {
    char b[96];
    if (decimals == 0)
      std::snprintf(b, sizeof b, "S0.%0*.0fnm", intWidth, l);
    else
      std::snprintf(b, sizeof b, "S0.%0*.*fnm", intWidth + 1 + decimals, decimals, l);
    std::string s = b;
    if (decimals > 0) std::replace(s.begin(), s.end(), '.', ',');
    s[2] = '.';  // the "S0." separator stays a point
    names.push_back(s);
  }
  return names;
}

bool hasSpectralChannels(const std::string& path) {
  try {
    checkImageFile(path);  // a damaged header is reported when the texture is read
  } catch (const Error&) {
    return false;
  }
  QuietStderr quiet;
  auto in = OIIO::ImageInput::open(path);
  if (!in) OIIO::geterror();  // clear it: the loader reports the file when it reads it
  if (!in) return false;
  float l;
  for (const auto& c : in->spec().channelnames)
    if (parseSpectralChannel(c, l)) return true;
  return false;
}

std::shared_ptr<SpectralTexture> loadSpectralEXR(const std::string& path, const SourceLoc& loc) {
  checkImageFile(path, loc);
  QuietStderr quiet;
  auto in = OIIO::ImageInput::open(path);
  if (!in) fail(loc, path + ": cannot open spectral image (" + oneLine(OIIO::geterror()) + ")");
  const OIIO::ImageSpec& spec = in->spec();
  const int w = spec.width, h = spec.height, nc = spec.nchannels;
  if (w <= 0 || h <= 0 || nc <= 0) fail(loc, path + ": image has no pixels");
  std::vector<std::pair<float, int>> bands;  // (λ, channel)
  for (int c = 0; c < nc; ++c) {
    float l;
    const std::string name = c < int(spec.channelnames.size()) ? spec.channelnames[c] : std::string();
    if (parseSpectralChannel(name, l)) {
      if (!(l > 0)) fail(loc, path + ": channel '" + name + "': the wavelength must be positive");
      bands.push_back({l, c});
    } else if (name.rfind("S0.", 0) == 0) {
      fail(loc, path + ": channel '" + name + "' is not a spectral band name S0.<wavelength>nm (e.g. S0.550nm, S0.550,5nm)");
    }
  }
  if (bands.empty()) fail(loc, path + ": no spectral channels named S0.<wavelength>nm (e.g. S0.550nm)");
  std::sort(bands.begin(), bands.end());
  for (size_t i = 1; i < bands.size(); ++i)
    if (bands[i].first == bands[i - 1].first)
      fail(loc, path + ": two channels for " + std::to_string(bands[i].first) + " nm ('" +
                    spec.channelnames[bands[i - 1].second] + "', '" + spec.channelnames[bands[i].second] + "')");
  std::vector<float> px = readPixels(*in, path, loc);
  in->close();
  const size_t B = bands.size();
  std::vector<float> lambdas(B), values(size_t(w) * h * B);
  for (size_t b = 0; b < B; ++b) lambdas[b] = bands[b].first;
  for (size_t p = 0; p < size_t(w) * h; ++p)
    for (size_t b = 0; b < B; ++b) values[p * B + b] = px[p * nc + bands[b].second];
  return std::make_shared<SpectralTexture>(w, h, std::move(lambdas), std::move(values), path);
}

std::shared_ptr<SpectralTexture> loadSpectralBands(std::vector<SpectralBandFile> files, float gamma,
                                                   const std::string& name, const SourceLoc& loc) {
  if (files.empty()) fail(loc, name + ": spectral_bands texture has no band images");
  std::sort(files.begin(), files.end(), [](const auto& a, const auto& b) { return a.lambda < b.lambda; });
  for (size_t i = 1; i < files.size(); ++i)
    if (!(files[i].lambda > files[i - 1].lambda))
      fail(loc, name + ": two band images for " + std::to_string(files[i].lambda) + " nm ('" + files[i - 1].path +
                    "', '" + files[i].path + "')");
  const size_t B = files.size();
  int w = 0, h = 0;
  std::vector<float> lambdas(B), values;
  for (size_t b = 0; b < B; ++b) {
    lambdas[b] = files[b].lambda;
    std::error_code ec;
    if (!fs::is_regular_file(files[b].path, ec)) fail(loc, "band image '" + files[b].path + "' not found");
    auto t = loadImageOIIO(files[b].path, gamma, loc);
    if (b == 0) {
      w = t->width();
      h = t->height();
      values.assign(size_t(w) * h * B, 0.0f);
    } else if (t->width() != w || t->height() != h) {
      fail(loc, files[b].path + ": band image is " + std::to_string(t->width()) + "x" + std::to_string(t->height()) +
                    ", the first band ('" + files[0].path + "') is " + std::to_string(w) + "x" + std::to_string(h));
    }
    for (size_t p = 0; p < size_t(w) * h; ++p) values[p * B + b] = t->texels()[p].x;
  }
  return std::make_shared<SpectralTexture>(w, h, std::move(lambdas), std::move(values), name);
}

std::vector<SpectralBandFile> listSpectralBandFolder(const std::string& dir, const SourceLoc& loc) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) fail(loc, "spectral_bands folder '" + dir + "' not found");
  static const std::set<std::string> kExt = {".exr", ".png", ".tif", ".tiff", ".jpg", ".jpeg", ".hdr", ".pfm", ".bmp", ".tga"};
  static const std::regex nmRe(R"(([0-9]+(?:[.,][0-9]+)?)\s*nm)", std::regex::icase);
  static const std::regex numRe(R"([0-9]+(?:[.][0-9]+)?)");
  std::vector<SpectralBandFile> out;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_regular_file()) continue;
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    if (!kExt.count(ext)) continue;
    const std::string stem = e.path().stem().string();
    std::string num;
    std::smatch m;
    if (std::regex_search(stem, m, nmRe)) {
      num = m[1].str();
    } else {
      for (auto it = std::sregex_iterator(stem.begin(), stem.end(), numRe); it != std::sregex_iterator(); ++it)
        num = it->str();
    }
    if (num.empty())
      fail(loc, "band image '" + e.path().string() + "': the file name carries no wavelength (e.g. band_550nm.png)");
    std::replace(num.begin(), num.end(), ',', '.');
    out.push_back({std::strtof(num.c_str(), nullptr), e.path().string()});
  }
  if (out.empty()) fail(loc, "spectral_bands folder '" + dir + "' has no images");
  return out;
}
}  // namespace hf
