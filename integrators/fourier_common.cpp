#include "integrators/fourier_common.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "hydra_core/spectra/color.h"
#include "scene_io/image/output_files.h"
#include "hydra_core/shading/spectral_texture.h"
#include "scene_io/image/image_files.h"
#include "scene_io/image/spectral_texture_files.h"

namespace hf {

const fourier::ColorMatcher& cieMatcher() {
  static const fourier::ColorMatcher cm(cieX(), cieY(), cieZ());
  return cm;
}

fourier::ColorMethod parseColorMethod(const std::string& s) {
  if (s == "series") return fourier::ColorMethod::Series;
  if (s == "lut") return fourier::ColorMethod::Lut;
  if (s == "mese") return fourier::ColorMethod::Mese;
  return fourier::ColorMethod::Zeroth;
}

FourierSetup::FourierSetup(const ParamSet& p) {
  requested = p.getInt("coefficients", 0);
  if (requested < 0 || requested > fourier::kMaxCoeffs)  // 0 = automatic
    fail(p.where("coefficients"), "coefficients (M+1) must be in 1.." + std::to_string(fourier::kMaxCoeffs) + " (0 = automatic)" +
                                      ", got " + std::to_string(requested));
  targetDE = p.getFloat("target_de", 1.0f);
  if (!(targetDE > 0)) fail(p.where("target_de"), "target_de must be > 0");
  maxCoefficients = p.getInt("max_coefficients", 32);
  if (maxCoefficients < 2 || maxCoefficients > fourier::kMaxCoeffs)
    fail(p.where("max_coefficients"), "max_coefficients must be in 2..64");
  method = parseColorMethod(p.getEnum("color", {"series", "lut", "zeroth", "mese"}, "zeroth"));
  coefficientBuffer = p.getEnum("framebuffer", {"coefficients", "rgb"}, "coefficients") == "coefficients";
  writeCoefficients = p.getBool("write_coefficients", false);
  foldProducts = p.getBool("fold_products", true);
  loc = p.where("write_coefficients");
  if (writeCoefficients && !coefficientBuffer) fail(loc, "write_coefficients needs framebuffer=coefficients");
  colorLoc = p.where("color");
}

void FourierSetup::prepareScene(const Scene& scene, FourierRep& rep) {
  // Coefficient forms of the materials (a clear error for a material without one).
  rep.materials.assign(scene.materials.size(), nullptr);
  std::vector<CoefficientMaterial*> mats(scene.materials.size(), nullptr);
  for (size_t m = 0; m < scene.materials.size(); ++m) {
    auto* cmat = dynamic_cast<CoefficientMaterial*>(scene.materials[m].get());
    const std::string name = m < scene.materialNames.size() ? scene.materialNames[m] : std::to_string(m);
    if (!cmat)
      fail(SourceLoc{scene.path, 0}, "material '" + name + "' of type '" + scene.materials[m]->typeName() +
                           "' has no coefficient (Fourier) form yet; render it with a wavelength integrator "
                           "(spectral, spec32)");
    mats[m] = cmat;
  }
  meseChecked = false;
  if (requested > 0) {
    rep.n = requested;
    autoChosen = false;
    if (method == fourier::ColorMethod::Mese) {
      meseWorstDE = checkMeseAt(scene, rep.n, &meseZerothDE, &meseReason);
      meseChecked = true;
    }
  } else {
    if (estimated.scene && estimated.sameScene(scene)) {
      rep.n = estimated.n;  // chosen for the memory estimate just before (the summary fields are its)
      chosenWorstDE = estimated.worst;
      chosenReason = estimated.reason;
    } else {
      rep.n = chooseSize(scene, &chosenWorstDE, &chosenReason);
    }
    estimated = EstimatedChoice();
    autoChosen = true;
  }
  for (size_t m = 0; m < mats.size(); ++m) {
    mats[m]->prepareCoefficients(rep.n);
    rep.materials[m] = mats[m];
  }
  rep.emitters.clear();
  for (const auto& l : scene.lights) rep.emitters.emplace_back(l->emission(), rep.n);
  rep.rrProbe = fourier::SeriesMaxProbe(rep.n);
  rep.surfaceEmitters.assign(scene.materials.size(), CoeffParam());
  for (size_t m = 0; m < scene.materials.size(); ++m)
    if (const SpectralParam* e = scene.materials[m]->emission()) rep.surfaceEmitters[m] = CoeffParam(*e, rep.n);
  rep.color.method = method;
  rep.color.cm = &cieMatcher();
  if (method == fourier::ColorMethod::Lut) {
    lut = std::make_unique<fourier::CosineLut>(cieMatcher(), rep.n);
    rep.color.lut = lut.get();
  }
  prepareProductFolding(scene, rep);
}

void FourierSetup::prepareProductFolding(const Scene& scene, FourierRep& rep) const {
  // The linear colour methods as their 3×(M+1) matrices (per-sample colour at the cost of zeroth),
  // and, for an RGB framebuffer, each untextured emitter's product folded into that matrix
  // (integrators/fourier_products.h).
  rep.foldProducts = foldProducts;
  rep.materialOperands.assign(rep.materials.size(), fourier::ProductOperand());
  rep.emitterOperands.assign(rep.emitters.size(), fourier::ProductOperand());
  if (foldProducts) {
    for (size_t m = 0; m < rep.materials.size(); ++m)
      if (const fourier::Coeffs* s = rep.materials[m]->constantSpectrum(); s && s->n == rep.n)
        rep.materialOperands[m] = fourier::ProductOperand(*s);
    // (the splat multiplies by the emitters with a coefficient framebuffer or a non-linear colour;
    // otherwise only when more lights than ProductFolding::kSlots meet on one path)
    const bool splatProducts = coefficientBuffer || !fourier::isLinearMethod(method);
    for (size_t i = 0; i < rep.emitters.size(); ++i)
      if ((splatProducts || rep.emitters.size() > size_t(ProductFolding::kSlots)) && !rep.emitters[i].textured() &&
          rep.emitters[i].base().n == rep.n)
        rep.emitterOperands[i] = fourier::ProductOperand(rep.emitters[i].base());
  }
  rep.emitterColor.clear();
  if (!fourier::isLinearMethod(method)) return;
  rep.color.linear = fourier::linearColor(cieMatcher(), method, rep.n, rep.color.lut);
  if (coefficientBuffer || !foldProducts) return;
  rep.emitterColor.resize(scene.lights.size());
  for (size_t i = 0; i < scene.lights.size(); ++i)
    if (!rep.emitters[i].textured())
      rep.emitterColor[i] = fourier::composeWithProduct(rep.color.linear, rep.emitters[i].base().cast<double>());
}

fourier::XYZf meseSampleXYZ(const fourier::ColorMatcher& cm, const fourier::Coeffs& c, MeseSampleTally* tally) {
  fourier::MeseOutcome o;
  double beta = 0;
  const fourier::XYZ x = cm.xyzMese(c.cast<double>(), &o, &beta);
  if (tally && o == fourier::MeseOutcome::Fallback) {
    bool any = false;
    for (int k = 0; k < c.n; ++k) any = any || c.c[k] != 0;
    if (!any) {
      ++tally->empty;
      return {};
    }
  }
  if (tally && o != fourier::MeseOutcome::Exact) {
    if (o == fourier::MeseOutcome::Shrunk) {
      ++tally->shrunk;
      double cur = tally->maxShrink.load(std::memory_order_relaxed);
      while (beta > cur && !tally->maxShrink.compare_exchange_weak(cur, beta, std::memory_order_relaxed)) {
      }
    } else {
      ++tally->fallback;
    }
  }
  return {float(x.x), float(x.y), float(x.z)};
}

std::string meseSummaryLine(const fourier::MeseCounts& c, const char* what) {
  char b[400];
  std::snprintf(b, sizeof b,
                "mese         %llu %s: %llu exact, %llu with moments shrunk toward the uniform spectrum (largest "
                "beta %.1e), %llu linear (zeroth) fallback, %llu without energy",
                (unsigned long long)c.total(), what, (unsigned long long)c.exact, (unsigned long long)c.shrunk,
                c.maxShrink, (unsigned long long)c.fallback, (unsigned long long)c.empty);
  return b;
}

std::string FourierSetup::autoSummaryLine() const {
  if (!autoChosen) return {};
  char b[400];
  std::snprintf(b, sizeof b, "auto M       worst dE76 %.3f (target_de %g%s%s) over %zu emitter and %zu reflectance spectra",
                chosenWorstDE, double(targetDE), chosenFails ? "; NOT reached within max_coefficients" : "",
                method == fourier::ColorMethod::Mese ? "; zeroth and MESE colour" : "", lightSpectraChecked,
                spectraChecked);
  std::string line = b;
  if (texturesChecked > 0) {
    std::snprintf(b, sizeof b,
                  " (textures: %zu, as %zu texel colours weighted by the texels they cover%s; at most %.1f%% of a "
                  "texture's texels above target",
                  texturesChecked, texelCellsChecked, texelCellsLeftOut ? ", the rarest left out" : "",
                  100.0 * chosenTexelShare);
    line += b;
    if (chosenTexelShare > 0) line += " (" + chosenShareTexture + ")";
    std::snprintf(b, sizeof b, ", worst texel dE76 %.3f at ", chosenWorstTexel);
    line += b + chosenTexelReason + ")";
  }
  if (!chosenReason.empty()) line += ", at " + chosenReason;
  return line;
}

int FourierSetup::chooseSizeForEstimate(const Scene& scene) const {
  EstimatedChoice e;
  e.n = chooseSize(scene, &e.worst, &e.reason);
  e.scene = &scene;
  e.path = scene.path;
  e.materials = scene.materials.size(), e.lights = scene.lights.size(), e.textures = scene.textures.size();
  estimated = std::move(e);
  return estimated.n;
}

std::string FourierSetup::meseCheckLine(int n) const {
  if (!meseChecked || meseWorstDE < targetDE) return {};
  char b[400];
  std::snprintf(b, sizeof b,
                "mese check   WARNING: at M+1 = %d MESE's colour of the scene's first-bounce spectra is off by up to "
                "dE76 %.3f (zeroth colour: %.3f; target_de %g): MESE is biased on smooth spectra at this M "
                "(docs/fourier.md, 'MESE on smooth spectra'); coefficients=0 chooses an M where it is not. Worst at ",
                n, meseWorstDE, meseZerothDE, double(targetDE));
  return b + meseReason;
}

std::vector<std::string> FourierSetup::warnings() const {
  if (method != fourier::ColorMethod::Mese || coefficientBuffer) return {};
  return {(colorLoc.file.empty() ? std::string() : colorLoc.str() + ": ") +
          "color=mese with framebuffer=rgb applies MESE (a non-linear map) to every one-sample coefficient "
          "vector: the image is biased (measured in docs/integrators.md, 'Per-sample MESE'); use "
          "framebuffer=coefficients (the default) to apply MESE once per pixel"};
}

Image FourierSetup::framebufferToRGB(const fourier::CoeffFramebuffer& fb, fourier::ColorMethod m,
                                     float exposure, fourier::MeseCounts* mese) const {
  // Rows in parallel (the library itself is single-threaded).
  std::unique_ptr<fourier::CosineLut> ownLut;
  const fourier::CosineLut* l = nullptr;
  if (m == fourier::ColorMethod::Lut) {
    if (lut && lut->size() == fb.size()) {
      l = lut.get();
    } else {
      ownLut = std::make_unique<fourier::CosineLut>(cieMatcher(), fb.size());
      l = ownLut.get();
    }
  }
  // Linear methods: their 3×(M+1) matrix, once (the cost of zeroth per pixel).
  std::unique_ptr<fourier::LinearColor> linear;
  if (fourier::isLinearMethod(m)) linear = std::make_unique<fourier::LinearColor>(fourier::linearColor(cieMatcher(), m, fb.size(), l));
  // XYZ then RGB per row block; every pixel is independent, so the image is the same bit for bit
  // whatever the split. The XYZ buffer is written in full by toXYZRows: not zeroed first.
  std::unique_ptr<float[]> xyz(new float[3 * fb.pixelCount()]);
  Image img(fb.width(), fb.height(), 3);
  img.channelNames = {"R", "G", "B"};
  std::mutex countsMutex;
  const size_t W = size_t(fb.width());
  tbb::parallel_for(tbb::blocked_range<int>(0, fb.height(), 4), [&](const tbb::blocked_range<int>& r) {
    fourier::MeseCounts local;
    fb.toXYZRows(cieMatcher(), m, l, r.begin(), r.end(), xyz.get(), mese ? &local : nullptr, linear.get());
    if (mese) {
      std::lock_guard<std::mutex> g(countsMutex);
      mese->merge(local);
    }
    for (size_t p = size_t(r.begin()) * W; p < size_t(r.end()) * W; ++p) {
      Vec3 rgb = xyzToLinearSRGB(Vec3(xyz[3 * p], xyz[3 * p + 1], xyz[3 * p + 2])) * exposure;
      for (int c = 0; c < 3; ++c) img.data[3 * p + c] = std::isfinite(rgb[c]) ? rgb[c] : 0.0f;
    }
  });
  return img;
}

static std::string stemOf(const std::string& outPath) {
  std::filesystem::path p(outPath);
  return (p.parent_path() / p.stem()).string();
}

std::string coefficientChannelName(int k) {
  char b[16];
  std::snprintf(b, sizeof b, "c%02d", k);
  return b;
}

int parseCoefficientChannel(const std::string& name) {
  if (name.size() < 2 || name.size() > 4 || name[0] != 'c') return -1;
  int k = 0;
  for (size_t i = 1; i < name.size(); ++i) {
    if (name[i] < '0' || name[i] > '9') return -1;
    k = k * 10 + (name[i] - '0');
  }
  return k;
}

fourier::CoeffFramebuffer normalizedFramebuffer(const SampleFilm& sums, float exposure) {
  // Every plane (and the weight plane) is written below: no zeroing first. Pixels in parallel; each
  // value is SampleFilm::mean's expression times the exposure, so the result does not depend on the
  // split.
  const int n = sums.channels();
  fourier::CoeffFramebuffer out(sums.width(), sums.height(), n, fourier::CoeffFramebuffer::Uninitialized{});
  const size_t P = sums.pixelCount();
  const double e = double(exposure);
  std::vector<float*> planes(size_t(n) + 1);
  for (int k = 0; k <= n; ++k) planes[size_t(k)] = out.plane(k);
  // Blocks of kRun pixels: each pixel's contiguous sums converted into a small local transpose, then
  // copied to the planes as runs (a few full cache lines per plane instead of one float each).
  constexpr size_t kRun = 64;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, P, 2048), [&](const tbb::blocked_range<size_t>& r) {
    float block[fourier::kMaxCoeffs * kRun];  // n <= kMaxCoeffs (CoeffFramebuffer checks)
    for (size_t p0 = r.begin(); p0 < r.end(); p0 += kRun) {
      const size_t len = std::min(kRun, r.end() - p0);
      for (size_t i = 0; i < len; ++i) {
        const FixedSum* s = sums.sums(p0 + i);
        const uint32_t count = sums.count(p0 + i);
        const double dn = double(count);
        for (int k = 0; k < n; ++k) block[size_t(k) * kRun + i] = float((count ? fixedToDouble(s[k]) / dn : 0.0) * e);
      }
      for (int k = 0; k < n; ++k) std::memcpy(planes[size_t(k)] + p0, block + size_t(k) * kRun, len * sizeof(float));
      std::fill(planes[size_t(n)] + p0, planes[size_t(n)] + p0 + len, 1.0f);
    }
  });
  return out;
}

namespace {
std::vector<std::string> coefficientNames(int n) {
  std::vector<std::string> v;
  for (int k = 0; k < n; ++k) v.push_back(coefficientChannelName(k));
  return v;
}
}  // namespace

Image coefficientExrImage(const fourier::CoeffFramebuffer& fb, const Attributes& attributes, const SampleFilm* sums) {
  const int n = fb.size();
  const size_t P = fb.pixelCount();
  Image ci(fb.width(), fb.height(), n);
  ci.channelNames = coefficientNames(n);
  ci.attributes = {{kCoeffAttrConvention, kCoeffConventionP},
                   {kCoeffAttrRange, "360 830"},
                   {kCoeffAttrCount, std::to_string(n)},
                   {"hydraFourier:units", "radiance relative to the scene's emitters (Y = 1 for white under E = 1)"}};
  ci.attributes.insert(ci.attributes.end(), attributes.begin(), attributes.end());
  for (size_t p = 0; p < P; ++p)
    for (int k = 0; k < n; ++k) ci.data[p * n + k] = fb.plane(k)[p];
  if (sums) appendSumLayer(ci, *sums, ci.channelNames);
  return ci;
}

void writeCoefficientExr(const std::string& path, const fourier::CoeffFramebuffer& fb, const Attributes& attributes,
                         const SampleFilm* sums) {
  writeImage(path, coefficientExrImage(fb, attributes, sums));
}

std::vector<std::pair<std::string, Image>> coefficientOutputs(const fourier::CoeffFramebuffer& fb,
                                                             const std::string& outPath, const Attributes& attributes,
                                                             const SampleFilm* sums) {
  const int n = fb.size();
  const size_t P = fb.pixelCount();
  const std::string stem = stemOf(outPath);
  const std::string cpath = stem + ".coeffs.exr", spath = stem + ".spectral.exr";
  Image ci = coefficientExrImage(fb, attributes, sums);
  const int bands = 95;  // 360, 365, ..., 830
  Image si(fb.width(), fb.height(), bands);
  std::vector<double> lambdas;
  for (int b = 0; b < bands; ++b) lambdas.push_back(360 + 5 * b);
  si.channelNames = spectralChannelNames(lambdas);
  si.attributes = {{"spectralLayoutVersion", "1.0"}, {"emissiveUnits", "W.m^-2.sr^-1"},
                   {"hydraFourier:reconstruction", "truncated cosine series (may ring slightly below 0)"}};
  si.attributes.insert(si.attributes.end(), attributes.begin(), attributes.end());
  for (size_t p = 0; p < P; ++p) {
    fourier::Coeffs c(n);
    for (int k = 0; k < n; ++k) c.c[k] = fb.plane(k)[p];
    float* sp = &si.data[p * bands];
    for (int b = 0; b < bands; ++b) sp[b] = float(fourier::evalSeries(c, 360.0 + 5.0 * b));
  }
  std::vector<std::pair<std::string, Image>> out;
  out.emplace_back(cpath, std::move(ci));
  out.emplace_back(spath, std::move(si));
  return out;
}

std::vector<std::string> writeCoefficientOutputs(const fourier::CoeffFramebuffer& fb, const std::string& outPath,
                                                 const Attributes& attributes, const SampleFilm* sums) {
  OutputFiles files;
  for (const auto& [path, img] : coefficientOutputs(fb, outPath, attributes, sums)) files.addImage(path, img);
  return files.commit();
}

namespace {
const std::string* findAttribute(const Image& img, const std::string& name) {
  for (const auto& kv : img.attributes)
    if (kv.first == name) return &kv.second;
  return nullptr;
}
}  // namespace

CoefficientImage readCoefficientExr(const std::string& path) { return coefficientImageOf(readImage(path), path); }

CoefficientImage coefficientImageOf(Image img, const std::string& path) {
  const SourceLoc loc{path, 0};
  const int nc = img.channels;
  // Channels by name: index -> channel position.
  std::vector<int> where(fourier::kMaxCoeffs, -1);
  int maxIndex = -1;
  for (int c = 0; c < nc; ++c) {
    const std::string name = c < int(img.channelNames.size()) ? img.channelNames[c] : std::string();
    if (isSumLayerChannel(name)) continue;  // the exact-sum layer, read below
    const int k = parseCoefficientChannel(name);
    if (k < 0)
      fail(loc, "unexpected channel '" + name + "': a coefficient image holds only the channels c00..cMM");
    if (k >= fourier::kMaxCoeffs)
      fail(loc, "channel '" + name + "': coefficient " + std::to_string(k) + " is beyond the largest M+1 = " +
                    std::to_string(fourier::kMaxCoeffs));
    if (where[k] >= 0)
      fail(loc, "channels '" + img.channelNames[where[k]] + "' and '" + name + "' both hold coefficient " +
                    std::to_string(k));
    where[k] = c;
    maxIndex = std::max(maxIndex, k);
  }
  if (maxIndex < 0) fail(loc, "not a hydra-fourier coefficient image: no channel c00..cMM");
  // The header: M+1, convention, wavelength range.
  int n = maxIndex + 1;
  if (const std::string* a = findAttribute(img, kCoeffAttrCount)) {
    char* end = nullptr;
    long v = std::strtol(a->c_str(), &end, 10);
    if (a->empty() || *end != '\0' || v < 1 || v > fourier::kMaxCoeffs)
      fail(loc, std::string("header attribute ") + kCoeffAttrCount + " = '" + *a + "' is not an M+1 in 1.." +
                    std::to_string(fourier::kMaxCoeffs));
    n = int(v);
    if (maxIndex >= n)
      fail(loc, "extra channel '" + img.channelNames[where[maxIndex]] + "': the header says M+1 = " +
                    std::to_string(n) + " (channels " + coefficientChannelName(0) + ".." +
                    coefficientChannelName(n - 1) + ")");
  }
  for (int k = 0; k < n; ++k)
    if (where[k] < 0)
      fail(loc, "channel '" + coefficientChannelName(k) + "' (coefficient " + std::to_string(k) +
                    ") is missing; M+1 = " + std::to_string(n) + " needs " + coefficientChannelName(0) + ".." +
                    coefficientChannelName(n - 1));
  if (const std::string* a = findAttribute(img, kCoeffAttrConvention))
    if (a->rfind("P:", 0) != 0)
      fail(loc, std::string("header attribute ") + kCoeffAttrConvention + " = '" + *a +
                    "': only convention P is supported (" + kCoeffConventionP + ")");
  if (const std::string* a = findAttribute(img, kCoeffAttrRange)) {
    double lo = 0, hi = 0;
    if (std::sscanf(a->c_str(), "%lf %lf", &lo, &hi) != 2 || lo != fourier::kLambdaMin || hi != fourier::kLambdaMax)
      fail(loc, std::string("header attribute ") + kCoeffAttrRange + " = '" + *a + "': the coefficients must span 360 830 nm");
  }
  CoefficientImage out;
  out.fb = fourier::CoeffFramebuffer(img.width, img.height, n);
  const size_t P = size_t(img.width) * img.height;
  for (int k = 0; k < n; ++k) {
    float* d = out.fb.plane(k);
    const int c = where[k];
    for (size_t p = 0; p < P; ++p) {
      const float v = img.data[p * nc + c];
      if (!std::isfinite(v))
        fail(loc, "channel '" + img.channelNames[c] + "' is not finite at pixel (" + std::to_string(p % img.width) +
                      ", " + std::to_string(p / img.width) + ")");
      d[p] = v;
    }
  }
  float* w = out.fb.plane(n);
  for (size_t p = 0; p < P; ++p) w[p] = 1.0f;
  // The exact-sum layer, named after the channels as this file spells them (c07 or c7).
  std::vector<std::string> names(n);
  for (int k = 0; k < n; ++k) names[k] = img.channelNames[where[k]];
  out.hasSums = readSumLayer(img, names, path, out.sums);
  out.attributes = std::move(img.attributes);
  return out;
}

fourier::CoeffFramebuffer readCoefficientImage(const std::string& path) { return readCoefficientExr(path).fb; }

}  // namespace hf
