// Spectral textures: band stacks, bilinear × band-linear lookup, the precomputed sRGB image and the
// EXR / band-image loaders. See spectral_texture.h and docs/textures.md.
#include "spectral_texture.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <regex>
#include <set>

#include "color.h"
#include "image.h"
#include "image_io.h"

namespace hf {

namespace fs = std::filesystem;

namespace {

std::mutex gLogMutex;
std::function<void(const std::string&)> gLog = [](const std::string& s) { std::cerr << s << "\n"; };
std::set<std::pair<const void*, int>> gLogged;

}  // namespace

void setTextureMemoryLog(std::function<void(const std::string&)> sink) {
  std::lock_guard<std::mutex> g(gLogMutex);
  gLog = std::move(sink);
}

void logTextureMemoryOnce(const void* texture, int n, const std::string& line) {
  std::lock_guard<std::mutex> g(gLogMutex);
  if (!gLog) return;
  if (!gLogged.insert({texture, n}).second) return;
  gLog(line);
}

SpectralTexture::SpectralTexture(int w, int h, std::vector<float> lambdas, std::vector<float> values, std::string name)
    : w_(w), h_(h), lambdas_(std::move(lambdas)), values_(std::move(values)), name_(std::move(name)) {
  if (w <= 0 || h <= 0) fail(name_ + ": spectral texture size " + std::to_string(w) + "x" + std::to_string(h) + " is invalid");
  if (lambdas_.empty()) fail(name_ + ": spectral texture has no bands");
  for (size_t i = 0; i < lambdas_.size(); ++i) {
    if (!std::isfinite(lambdas_[i])) fail(name_ + ": band wavelength is not finite");
    if (i > 0 && !(lambdas_[i] > lambdas_[i - 1]))
      fail(name_ + ": band wavelengths must be strictly ascending (" + std::to_string(lambdas_[i - 1]) + " then " +
           std::to_string(lambdas_[i]) + " nm)");
  }
  const size_t B = lambdas_.size();
  if (values_.size() != size_t(w) * h * B)
    fail(name_ + ": spectral texture has " + std::to_string(values_.size()) + " values, expected " +
         std::to_string(size_t(w) * h * B));
  for (float& v : values_)
    if (!std::isfinite(v)) v = 0.0f;  // never NaN/Inf into shading
  // The sRGB image: XYZ of texel(λ)·D65(λ) on the 1 nm grid, normalised by ∫D65ȳ (constant 1 -> Y = 1),
  // exactly as SpectralParam::baseRGB does for a reflectance.
  double d65y = 0;
  for (int i = 0; i < kCieCount; ++i) d65y += ((i == 0 || i == kCieCount - 1) ? 0.5 : 1.0) * double(cieD65()[i]) * cieY()[i];
  const float norm = float(double(kCieYIntegral) / d65y);
  // Per grid wavelength: segment and weight (shared by every texel).
  std::vector<int> segI(kCieCount);
  std::vector<float> segT(kCieCount), d65v(kCieCount);
  for (int i = 0; i < kCieCount; ++i) {
    segment(kLambdaMin + float(i), segI[i], segT[i]);
    d65v[i] = cieD65()[i];
  }
  std::vector<Vec4> rgb(size_t(w) * h);
  for (size_t p = 0; p < rgb.size(); ++p) {
    const float* b = &values_[p * B];
    int idx = 0;
    Vec3 xyz = spectrumToXYZ([&](float) {
      const int i = segI[idx];
      const float t = segT[idx];
      const float v = t == 0.0f ? b[i] : b[i] + t * (b[i + 1] - b[i]);
      return v * d65v[idx++];
    });
    Vec3 c = xyzToLinearSRGB(xyz * norm);
    rgb[p] = {std::max(0.0f, c.x), std::max(0.0f, c.y), std::max(0.0f, c.z), 1.0f};
  }
  rgb_ = std::make_shared<Texture>(w, h, std::move(rgb), name_);
}

void SpectralTexture::segment(float lambda, int& i, float& t) const {
  const int B = int(lambdas_.size());
  if (B == 1 || !(lambda > lambdas_[0])) {
    i = 0;
    t = 0;
    return;
  }
  if (lambda >= lambdas_[B - 1]) {
    i = B - 1;
    t = 0;
    return;
  }
  i = int(std::upper_bound(lambdas_.begin(), lambdas_.end(), lambda) - lambdas_.begin()) - 1;
  t = (lambda - lambdas_[i]) / (lambdas_[i + 1] - lambdas_[i]);
}

float SpectralTexture::texelValue(int x, int y, float lambda) const {
  int i;
  float t;
  segment(lambda, i, t);
  const float* b = texelBands(x, y);
  return t == 0.0f ? b[i] : b[i] + t * (b[i + 1] - b[i]);
}

void SpectralTexture::sample(Vec2 uv, AddressMode mu, AddressMode mv, const float* lambda, int n, float* out,
                             bool nearest) const {
  BilinearTaps tp = bilinearTaps(uv, w_, h_, mu, mv, nearest);
  const float* a = texelBands(tp.x0, tp.y0);
  const float* b = texelBands(tp.x1, tp.y0);
  const float* c = texelBands(tp.x0, tp.y1);
  const float* d = texelBands(tp.x1, tp.y1);
  const float w00 = (1 - tp.fx) * (1 - tp.fy), w10 = tp.fx * (1 - tp.fy), w01 = (1 - tp.fx) * tp.fy, w11 = tp.fx * tp.fy;
  for (int k = 0; k < n; ++k) {
    int i;
    float t;
    segment(lambda[k], i, t);
    float v = w00 * a[i] + w10 * b[i] + w01 * c[i] + w11 * d[i];
    if (t != 0.0f) {
      const float v1 = w00 * a[i + 1] + w10 * b[i + 1] + w01 * c[i + 1] + w11 * d[i + 1];
      v += t * (v1 - v);
    }
    out[k] = v;
  }
}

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
