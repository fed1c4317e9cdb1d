// The automatic number of coefficients (fourier `coefficients = 0`): FourierSetup::chooseSize
// (docs/math.md (14.1), (14.2)).
//
// Every spectrum the scene can put on a first bounce is checked: each light's emission (textured
// emission: every distinct texel spectrum) and, for each light, its product with every
// reflectance-like spectrum of every material (CoefficientMaterial::spectralParams), where a
// textured parameter contributes the spectrum of every distinct texel: base(λ) × the upsampled
// texel RGB (as CoeffParam projects it), or base(λ) × the texel's band spectrum for spectral
// textures (a procedural texture, which has no texels: base(λ) × its upsampled mean colour).
// The smallest n in 2..max_coefficients for which all of them are within target_de (CIE76,
// CIELAB relative to the light's own white; products as the first bounce computes them:
// truncated product of the projections) is chosen. With color=mese both the zeroth colour and
// MESE's colour (ColorMatcher::xyzMese) of each must be within target_de: MESE's colour of smooth
// spectra is biased at some n where the zeroth colour is not (docs/fourier.md, "MESE on smooth
// spectra"). checkMeseAt evaluates the same at a fixed n (the summary's warning).
//
// Efficiency: each texture's distinct texels are collected once per choice (TexelCache, for this
// one scene; never a process-wide cache keyed by addresses, which a later scene's texture can
// reuse; RGB texels quantised to 1/64 per channel, spectral texels by their exact bands) and
// capped at kMaxTexelSpectra per texture (a uniform subsample of the distinct ones beyond that). Every
// candidate is projected once at max_coefficients (the first n coefficients are its projection at
// n), its exact colour is computed once, and for each n the pairs are tried hardest-first (the
// pair that failed last is moved to the front) so that a failing n costs a few products.
#include <algorithm>
#include <cstring>
#include <map>
#include <unordered_map>

#include "hydra_core/spectra/color.h"
#include "hydra_core/shading/spectral_texture.h"
#include "integrators/fourier_common.h"

namespace hf {

namespace {

constexpr size_t kMaxTexelSpectra = 4096;

struct Candidate {
  std::string name;
  std::vector<double> grid;  // 471 values
};

double deltaERelative(const fourier::XYZ& a, const fourier::XYZ& b, const fourier::XYZ& white) {
  return fourier::deltaE76(fourier::xyzToLab(a, white), fourier::xyzToLab(b, white));
}

// The distinct texels of the textures of one scene, collected once per chooseSize call (the
// textures are alive for the whole call, so their addresses identify them).
struct TexelCache {
  std::map<const Texture*, std::vector<Vec3>> rgb;
  std::map<const SpectralTexture*, std::vector<std::pair<int, int>>> spectral;
};

// Distinct texels of an RGB texture (quantised to 1/64; the first texel of each cell represents it).
const std::vector<Vec3>& distinctTexels(const Texture* t, TexelCache& tc) {
  auto& cache = tc.rgb;
  auto it = cache.find(t);
  if (it != cache.end()) return it->second;
  std::unordered_map<uint32_t, Vec3> cells;
  auto q = [](float v) { return uint32_t(std::clamp(std::isfinite(v) ? v : 0.0f, 0.0f, 1.0f) * 64.0f + 0.5f); };
  for (const Vec4& v : t->texels()) cells.emplace((q(v.x) << 16) | (q(v.y) << 8) | q(v.z), Vec3(v.x, v.y, v.z));
  std::vector<std::pair<uint32_t, Vec3>> sorted(cells.begin(), cells.end());
  std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Vec3> out;
  const size_t step = std::max<size_t>(1, (sorted.size() + kMaxTexelSpectra - 1) / kMaxTexelSpectra);
  for (size_t i = 0; i < sorted.size(); i += step) out.push_back(sorted[i].second);
  return cache.emplace(t, std::move(out)).first->second;
}

// Distinct texels of a spectral texture: (x, y) of one texel per distinct band spectrum.
const std::vector<std::pair<int, int>>& distinctTexels(const SpectralTexture* t, TexelCache& tc) {
  auto& cache = tc.spectral;
  auto it = cache.find(t);
  if (it != cache.end()) return it->second;
  std::unordered_map<std::string, std::pair<int, int>> seen;
  std::vector<std::pair<int, int>> all;
  for (int y = 0; y < t->height(); ++y)
    for (int x = 0; x < t->width(); ++x) {
      std::string key(reinterpret_cast<const char*>(t->texelBands(x, y)), sizeof(float) * t->bands());
      if (seen.emplace(std::move(key), std::make_pair(x, y)).second) all.emplace_back(x, y);
    }
  std::vector<std::pair<int, int>> out;
  const size_t step = std::max<size_t>(1, (all.size() + kMaxTexelSpectra - 1) / kMaxTexelSpectra);
  for (size_t i = 0; i < all.size(); i += step) out.push_back(all[i]);
  return cache.emplace(t, std::move(out)).first->second;
}

// Every spectrum a SpectralParam can produce (its base, or base × each distinct texel).
void spectraOf(const SpectralParam& sp, const std::string& name, std::vector<Candidate>& out, TexelCache& tc) {
  std::vector<double> base(fourier::kGridCount);
  for (int i = 0; i < fourier::kGridCount; ++i) base[i] = sp.evalBase(float(fourier::kLambdaMin + i));
  if (!sp.hasTexture()) {
    out.push_back({name, std::move(base)});
    return;
  }
  const TextureRef& tr = sp.texture();
  if (tr.spectral) {
    const SpectralTexture& st = *tr.spectral;
    for (auto [x, y] : distinctTexels(&st, tc)) {
      Candidate c{name + " (spectral texture '" + st.name() + "' texel " + std::to_string(x) + "," +
                      std::to_string(y) + ")",
                  base};
      for (int i = 0; i < fourier::kGridCount; ++i) c.grid[i] *= st.texelValue(x, y, float(fourier::kLambdaMin + i));
      out.push_back(std::move(c));
    }
    return;
  }
  if (tr.procedural) {  // no texels (AmbOcc, falloff, …): base × its representative mean colour
    const Vec4 m = tr.procedural->average();
    RGBSpectrum up = rgbToSpectrum(Vec3(m.x, m.y, m.z), RGBUsage::Albedo);
    Candidate c{name + " (procedural texture " + tr.procedural->typeName() + ", its mean)", base};
    for (int i = 0; i < fourier::kGridCount; ++i) c.grid[i] *= up.eval(float(fourier::kLambdaMin + i));
    out.push_back(std::move(c));
    return;
  }
  for (const Vec3& rgb : distinctTexels(tr.texture.get(), tc)) {
    RGBSpectrum up = rgbToSpectrum(rgb, RGBUsage::Albedo);
    char b[96];
    std::snprintf(b, sizeof b, " (texture '%s' texel rgb %.3g %.3g %.3g)", tr.texture->name().c_str(), rgb.x, rgb.y,
                  rgb.z);
    Candidate c{name + b, base};
    for (int i = 0; i < fourier::kGridCount; ++i) c.grid[i] *= up.eval(float(fourier::kLambdaMin + i));
    out.push_back(std::move(c));
  }
}

fourier::CoeffsD firstN(const fourier::CoeffsD& c, int n) {
  fourier::CoeffsD r(n);
  for (int k = 0; k < n; ++k) r.c[k] = c.c[k];
  return r;
}

}  // namespace

namespace {
// The spectra the choice checks, built once per scene (lights normalised to Y = 1 with their
// white, reflectance-like spectra, their projections at maxN and every pair's exact colour).
struct ChoiceSet {
  struct LightC {
    Candidate c;
    fourier::XYZ white;
    fourier::CoeffsD coeffs;  // maxN
  };
  struct Pair {
    int l, r;
    fourier::XYZ exact;
  };
  int maxN = 0;
  std::vector<LightC> lights;
  std::vector<Candidate> refl;
  std::vector<fourier::CoeffsD> reflC;
  std::vector<Pair> pairs;
};

ChoiceSet buildChoiceSet(const Scene& scene, int maxCoefficients) {
  const auto& cm = cieMatcher();
  TexelCache texels;
  ChoiceSet cs;
  // A material whose coefficient form has a fixed size (a neural Fresnel network's M+1) caps the choice.
  int maxN = maxCoefficients;
  for (const auto& m : scene.materials)
    if (auto* cmat = dynamic_cast<const CoefficientMaterial*>(m.get()))
      if (cmat->coefficientLimit() > 0) maxN = std::min(maxN, cmat->coefficientLimit());
  cs.maxN = maxN;
  // Emitters: the lights, then the emission of materials that no light represents (Hydra's
  // <emission> without light_id: the emissive backdrops of the corpus's furnace scenes).
  std::vector<std::pair<const SpectralParam*, std::string>> emitters;
  for (size_t i = 0; i < scene.lights.size(); ++i)
    emitters.emplace_back(&scene.lights[i]->emission(), scene.lights[i]->typeName() + " light #" + std::to_string(i));
  for (size_t m = 0; m < scene.materials.size(); ++m)
    if (scene.materials[m])
      if (const SpectralParam* e = scene.materials[m]->emission())
        emitters.emplace_back(e, "emission of '" + (m < scene.materialNames.size() ? scene.materialNames[m] : std::to_string(m)) + "'");
  for (const auto& [emission, emitterName] : emitters) {
    std::vector<Candidate> cands;
    spectraOf(*emission, emitterName, cands, texels);
    for (Candidate& c : cands) {
      fourier::XYZ x = cm.xyzOfGrid(c.grid.data());
      if (!(x.y > 0)) continue;  // black: no colour to preserve
      for (double& v : c.grid) v /= x.y;
      ChoiceSet::LightC l{std::move(c), {x.x / x.y, 1.0, x.z / x.y}, {}};
      l.coeffs = fourier::projectGrid(l.c.grid.data(), maxN);
      cs.lights.push_back(std::move(l));
    }
  }
  // Reflectance-like spectra of the materials (textures: every distinct texel).
  for (size_t m = 0; m < scene.materials.size(); ++m) {
    auto* cmat = dynamic_cast<const CoefficientMaterial*>(scene.materials[m].get());
    if (!cmat) continue;
    const std::string name = "'" + (m < scene.materialNames.size() ? scene.materialNames[m] : std::to_string(m)) + "'";
    for (const SpectralParam& sp : cmat->spectralParams()) spectraOf(sp, name, cs.refl, texels);
  }
  cs.reflC.reserve(cs.refl.size());
  for (const Candidate& r : cs.refl) cs.reflC.push_back(fourier::projectGrid(r.grid.data(), maxN));
  // Pairs (light, reflectance) with their exact colour.
  cs.pairs.reserve(cs.lights.size() * cs.refl.size());
  double prod[fourier::kGridCount];
  for (int l = 0; l < int(cs.lights.size()); ++l)
    for (int r = 0; r < int(cs.refl.size()); ++r) {
      for (int i = 0; i < fourier::kGridCount; ++i) prod[i] = cs.lights[l].c.grid[i] * cs.refl[r].grid[i];
      cs.pairs.push_back({l, r, cm.xyzOfGrid(prod)});
    }
  return cs;
}

// The worst ΔE76 at n over the lights and the pairs, of the zeroth colour and (withMese) of
// MESE's colour of the same coefficients; fails fast (stops at the first candidate at or above
// targetDE, moving it to the front) when failFast. *why names the worst candidate; *worstMese
// (if given) is MESE's worst alone, *worstZeroth the zeroth colour's.
struct SizeCheck {
  double worst = 0, worstZeroth = 0, worstMese = 0;
  std::string why;
  bool fails = false;
};
SizeCheck checkSize(ChoiceSet& cs, int n, double targetDE, bool withMese, bool failFast) {
  const auto& cm = cieMatcher();
  SizeCheck r;
  auto note = [&](const fourier::CoeffsD& c, const fourier::XYZ& exact, const fourier::XYZ& white,
                  const std::string& name) {
    const double ez = deltaERelative(cm.xyzZeroth(c), exact, white);
    // MESE's colour on smooth spectra is biased at some M where the zeroth colour is not
    // (docs/fourier.md, "MESE on smooth spectra"), and the zeroth colour is what MESE falls back to:
    // with color=mese both must meet the target.
    const double em = withMese ? deltaERelative(cm.xyzMese(c), exact, white) : 0.0;
    r.worstZeroth = std::max(r.worstZeroth, ez);
    r.worstMese = std::max(r.worstMese, em);
    const double e = std::max(ez, em);
    if (e > r.worst) r.worst = e, r.why = name + (em > ez ? " (MESE colour)" : "");
    return e;
  };
  std::vector<fourier::CoeffsD> cl(cs.lights.size());
  for (size_t l = 0; l < cs.lights.size(); ++l) {
    cl[l] = firstN(cs.lights[l].coeffs, n);
    note(cl[l], cs.lights[l].white, cs.lights[l].white, cs.lights[l].c.name);
  }
  r.fails = r.worst >= targetDE;
  for (size_t i = 0; i < cs.pairs.size() && !(r.fails && failFast); ++i) {
    const ChoiceSet::Pair& p = cs.pairs[i];
    const fourier::CoeffsD prod = fourier::product(cl[p.l], firstN(cs.reflC[p.r], n));
    const double e = note(prod, p.exact, cs.lights[p.l].white, cs.lights[p.l].c.name + " x " + cs.refl[p.r].name);
    if (e >= targetDE && !r.fails) {
      r.fails = true;
      std::rotate(cs.pairs.begin(), cs.pairs.begin() + i, cs.pairs.begin() + i + 1);  // hardest first next time
    }
  }
  return r;
}
}  // namespace

int FourierSetup::chooseSize(const Scene& scene, double* worstDE, std::string* reason) const {
  ChoiceSet cs = buildChoiceSet(scene, maxCoefficients);
  spectraChecked = cs.refl.size();
  lightSpectraChecked = cs.lights.size();
  const bool withMese = method == fourier::ColorMethod::Mese;
  int chosen = cs.maxN;
  SizeCheck last;
  for (int n = 2; n <= cs.maxN; ++n) {
    // Fail fast below max_coefficients; at max_coefficients every pair is evaluated (the report).
    last = checkSize(cs, n, targetDE, withMese, n < cs.maxN);
    if (!last.fails) {
      chosen = n;
      break;
    }
  }
  *worstDE = last.worst;
  *reason = last.why;
  return chosen;
}

double FourierSetup::checkMeseAt(const Scene& scene, int n, double* worstZeroth, std::string* reason) const {
  ChoiceSet cs = buildChoiceSet(scene, std::max(n, 2));
  const SizeCheck r = checkSize(cs, std::min(n, cs.maxN), targetDE, true, false);
  *worstZeroth = r.worstZeroth;
  *reason = r.why;
  return r.worstMese;
}

}  // namespace hf
