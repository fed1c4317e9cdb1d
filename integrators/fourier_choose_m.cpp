// The automatic number of coefficients (fourier `coefficients = 0`): FourierSetup::chooseSize
// (docs/math.md (14.1), (14.2); the rule and its measurements: docs/integrators.md#automatic-m).
//
// The candidates are the spectra the scene can put on a first bounce, each with the share of the
// image it stands for:
//  * emitters: each light's emission and the emission of materials that no light represents,
//    compared in CIELAB relative to their own white (normalised to Y = 1). A textured emission
//    contributes its texel colours at their actual radiance: normalised by the brightest texel,
//    whose level is the white, so that a near-black texel of an emissive texture is a near-black
//    colour (L* near 0), not a light of its own;
//  * illuminants × reflectances: each emitter (a textured one as its luminance-weighted mean texel
//    spectrum) times every reflectance-like spectrum of every material
//    (CoefficientMaterial::spectralParams), as the first bounce computes it: the truncated product
//    of the projections, in CIELAB relative to the illuminant's white. A textured parameter
//    contributes its texel colours: base(λ) × the upsampled texel RGB (RGB textures) or × the band
//    spectrum (spectral textures); a procedural texture, which has no texels, its mean colour.
//
// Texel colours are grouped into cells (RGB: 32 steps per channel in √value, the eye's rough
// lightness scale; spectral: exact band vectors), each weighted by the share of the texture's texels
// it holds (the area it covers in uv), represented by its mean texel, and capped at the
// kMaxTexelCells heaviest cells per texture (the weight left out is reported).
//
// The rule: the smallest n in 2..max_coefficients at which every untextured candidate is below
// target_de, and, for every texture (per illuminant), the texels above target_de hold at most
// kTexelShare (1 %) of its texels. So a few rare texels (near-black or extreme colours of a
// photograph) cannot decide, while a chart's patch (1/16 of its texture) still must pass. With
// color=mese both the zeroth colour and MESE's colour (ColorMatcher::xyzMese) must meet it: MESE's
// colour of smooth spectra is biased at some n where the zeroth colour is not (docs/fourier.md,
// "MESE on smooth spectra"). checkMeseAt evaluates the same at a fixed n (the summary's warning).
//
// Efficiency: every candidate is projected once at max_coefficients (the first n coefficients are
// its projection at n) and its exact colour computed once; for each n the pairs are tried
// hardest-first (the pair that failed last is moved to the front) and a failing n stops as soon as
// a group fails, so that a failing n costs a few products. The texel cells are collected once per
// choice (for this one scene; never a process-wide cache keyed by addresses, which a later scene's
// texture can reuse).
#include <algorithm>
#include <cstring>
#include <map>
#include <unordered_map>

#include <tbb/parallel_for.h>

#include "hydra_core/spectra/color.h"
#include "hydra_core/shading/spectral_texture.h"
#include "hydra_core/base/phase_times.h"
#include "integrators/fourier_common.h"

namespace hf {

namespace {

constexpr size_t kMaxTexelCells = 4096;
constexpr double kTexelShare = 0.01;  // of a texture's texels that may miss target_de
constexpr int kCellSteps = 32;        // RGB cells per channel, evenly spaced in √value

struct Candidate {
  std::string name;
  std::vector<double> grid;  // 471 values
  int group = -1;            // texture group (-1: untextured, must pass on its own)
  double weight = 1;         // share of its texture's texels
};

double deltaERelative(const fourier::XYZ& a, const fourier::XYZ& b, const fourier::XYZ& white) {
  return fourier::deltaE76(fourier::xyzToLab(a, white), fourier::xyzToLab(b, white));
}

// The texel colours of one texture: representative value and share of the texels.
struct TexelCell {
  Vec3 rgb;        // RGB textures: the cell's mean texel
  int x = 0, y = 0;  // spectral textures: one texel of the band vector
  double weight = 0;
};
struct TexelCells {
  std::vector<TexelCell> cells;  // heaviest first
  size_t distinct = 0;           // cells before the cap
  double leftOut = 0;            // weight of the cells beyond the cap
};

// The texel cells of the textures of one scene, collected once per chooseSize call (the textures
// are alive for the whole call, so their addresses identify them).
struct TexelCache {
  std::map<const void*, TexelCells> cells;
};

void capCells(TexelCells& tc) {
  std::stable_sort(tc.cells.begin(), tc.cells.end(), [](const TexelCell& a, const TexelCell& b) { return a.weight > b.weight; });
  tc.distinct = tc.cells.size();
  if (tc.cells.size() > kMaxTexelCells) {
    for (size_t i = kMaxTexelCells; i < tc.cells.size(); ++i) tc.leftOut += tc.cells[i].weight;
    tc.cells.resize(kMaxTexelCells);
  }
}

const TexelCells& texelCells(const Texture* t, TexelCache& cache) {
  auto it = cache.cells.find(t);
  if (it != cache.cells.end()) return it->second;
  struct Acc {
    double r = 0, g = 0, b = 0;
    uint64_t count = 0;
  };
  // Cells of texels within [0, 1] in a flat table (33³ cells: the usual 8-bit texture), the rest
  // (HDR texels, up to 16 per channel) in a map.
  constexpr uint32_t S = kCellSteps + 1;
  std::vector<Acc> unit(size_t(S) * S * S);
  std::unordered_map<uint32_t, Acc> hdr;
  auto q = [](float c) { return uint32_t(std::min(std::sqrt(c), 4.0f) * float(kCellSteps) + 0.5f); };
  for (const Vec4& v : t->texels()) {
    const float r = std::isfinite(v.x) ? std::max(v.x, 0.0f) : 0.0f, g = std::isfinite(v.y) ? std::max(v.y, 0.0f) : 0.0f,
                b = std::isfinite(v.z) ? std::max(v.z, 0.0f) : 0.0f;
    const uint32_t qr = q(r), qg = q(g), qb = q(b);
    Acc& a = qr < S && qg < S && qb < S ? unit[(size_t(qr) * S + qg) * S + qb] : hdr[(qr << 20) | (qg << 10) | qb];
    a.r += r, a.g += g, a.b += b;
    ++a.count;
  }
  // (cells in key order: the list, and so the choice, does not depend on hashing)
  std::vector<std::pair<uint32_t, Acc>> sorted;
  for (uint32_t qr = 0; qr < S; ++qr)
    for (uint32_t qg = 0; qg < S; ++qg)
      for (uint32_t qb = 0; qb < S; ++qb)
        if (const Acc& a = unit[(size_t(qr) * S + qg) * S + qb]; a.count) sorted.emplace_back((qr << 20) | (qg << 10) | qb, a);
  for (const auto& kv : hdr) sorted.push_back(kv);
  std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  TexelCells tc;
  const double total = double(t->texels().size());
  for (const auto& [key, a] : sorted) {
    const double c = double(a.count);
    tc.cells.push_back({Vec3(float(a.r / c), float(a.g / c), float(a.b / c)), 0, 0, c / total});
  }
  capCells(tc);
  return cache.cells.emplace(t, std::move(tc)).first->second;
}

const TexelCells& texelCells(const SpectralTexture* t, TexelCache& cache) {
  auto it = cache.cells.find(t);
  if (it != cache.cells.end()) return it->second;
  std::unordered_map<std::string, size_t> seen;
  TexelCells tc;
  const double total = double(t->width()) * t->height();
  for (int y = 0; y < t->height(); ++y)
    for (int x = 0; x < t->width(); ++x) {
      std::string key(reinterpret_cast<const char*>(t->texelBands(x, y)), sizeof(float) * t->bands());
      auto [at, added] = seen.emplace(std::move(key), tc.cells.size());
      if (added) tc.cells.push_back({Vec3(), x, y, 0});
      tc.cells[at->second].weight += 1.0 / total;
    }
  capCells(tc);
  return cache.cells.emplace(t, std::move(tc)).first->second;
}

// One textured parameter's texels, as a group of candidates.
struct Group {
  std::string texture;  // its name, for the summary
  size_t distinct = 0;
  double leftOut = 0;
};

// Every spectrum a SpectralParam can produce (its base, or base × each texel cell); usage: how the
// texel RGB is upsampled. Returns the group index of a textured parameter (-1 otherwise).
int spectraOf(const SpectralParam& sp, const std::string& name, std::vector<Candidate>& out, TexelCache& tc,
              std::vector<Group>& groups) {
  std::vector<double> base(fourier::kGridCount);
  for (int i = 0; i < fourier::kGridCount; ++i) base[i] = sp.evalBase(float(fourier::kLambdaMin + i));
  if (!sp.hasTexture()) {
    out.push_back({name, std::move(base)});
    return -1;
  }
  const TextureRef& tr = sp.texture();
  if (tr.procedural) {  // no texels (AmbOcc, falloff, …): base × its representative mean colour
    const Vec4 m = tr.procedural->average();
    RGBSpectrum up = rgbToSpectrum(Vec3(m.x, m.y, m.z), sp.texelUsage());
    Candidate c{name + " (procedural texture " + tr.procedural->typeName() + ", its mean)", base};
    for (int i = 0; i < fourier::kGridCount; ++i) c.grid[i] *= up.eval(float(fourier::kLambdaMin + i));
    out.push_back(std::move(c));
    return -1;
  }
  const int g = int(groups.size());
  if (tr.spectral) {
    const SpectralTexture& st = *tr.spectral;
    const TexelCells& cells = texelCells(&st, tc);
    groups.push_back({"spectral texture '" + st.name() + "'", cells.distinct, cells.leftOut});
    for (const TexelCell& cell : cells.cells) {
      Candidate c{name + " (spectral texture '" + st.name() + "' texel " + std::to_string(cell.x) + "," +
                      std::to_string(cell.y) + ")",
                  base, g, cell.weight};
      for (int i = 0; i < fourier::kGridCount; ++i) c.grid[i] *= st.texelValue(cell.x, cell.y, float(fourier::kLambdaMin + i));
      out.push_back(std::move(c));
    }
    return g;
  }
  const TexelCells& cells = texelCells(tr.texture.get(), tc);
  groups.push_back({"texture '" + tr.texture->name() + "'", cells.distinct, cells.leftOut});
  const size_t first = out.size();
  out.resize(first + cells.cells.size());
  tbb::parallel_for(size_t(0), cells.cells.size(), [&](size_t k) {
    const TexelCell& cell = cells.cells[k];
    RGBSpectrum up = rgbToSpectrum(cell.rgb, sp.texelUsage());
    char b[128];
    std::snprintf(b, sizeof b, " (texture '%s' texel rgb %.3g %.3g %.3g)", tr.texture->name().c_str(), cell.rgb.x,
                  cell.rgb.y, cell.rgb.z);
    Candidate c{name + b, base, g, cell.weight};
    for (int i = 0; i < fourier::kGridCount; ++i) c.grid[i] *= up.eval(float(fourier::kLambdaMin + i));
    out[first + k] = std::move(c);
  });
  return g;
}

fourier::CoeffsD firstN(const fourier::CoeffsD& c, int n) {
  fourier::CoeffsD r(n);
  for (int k = 0; k < n; ++k) r.c[k] = c.c[k];
  return r;
}

// The spectra the choice checks, built once per scene: the emitters' own colours (each against its
// white), the illuminants (each emitter as one spectrum of Y = 1), the reflectance-like spectra,
// their projections at maxN and every pair's exact colour.
struct ChoiceSet {
  struct Direct {  // an emitter's colour as seen directly
    Candidate c;
    fourier::XYZ exact, white;
    fourier::CoeffsD coeffs;  // maxN
  };
  struct Illuminant {
    std::string name;
    std::vector<double> grid;  // Y = 1
    fourier::XYZ white;
    fourier::CoeffsD coeffs;  // maxN
  };
  struct Pair {
    int l, r;
    fourier::XYZ exact;
  };
  int maxN = 0;
  std::vector<Direct> direct;
  std::vector<Illuminant> illuminants;
  std::vector<Candidate> refl;
  std::vector<fourier::CoeffsD> reflC;
  std::vector<Pair> pairs;
  std::vector<Group> groups;  // texture groups (emitters' and reflectances')
  int reflGroups = 0, emitterGroups = 0;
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
    const int g = spectraOf(*emission, emitterName, cands, texels, cs.groups);
    if (g >= 0) ++cs.emitterGroups;
    // The white: the candidate's own (untextured), or the brightest texel's level with the
    // luminance-weighted mean colour of the texture (textured: texels at their actual radiance).
    std::vector<fourier::XYZ> xyz(cands.size());
    double maxY = 0;
    fourier::XYZ mean{0, 0, 0};
    std::vector<double> meanGrid(fourier::kGridCount, 0.0);
    for (size_t i = 0; i < cands.size(); ++i) {
      xyz[i] = cm.xyzOfGrid(cands[i].grid.data());
      maxY = std::max(maxY, xyz[i].y);
      mean.x += cands[i].weight * xyz[i].x, mean.y += cands[i].weight * xyz[i].y, mean.z += cands[i].weight * xyz[i].z;
      for (int q = 0; q < fourier::kGridCount; ++q) meanGrid[q] += cands[i].weight * cands[i].grid[q];
    }
    if (!(maxY > 0)) continue;  // black: no colour to preserve
    if (g < 0) {
      for (size_t i = 0; i < cands.size(); ++i) {
        if (!(xyz[i].y > 0)) continue;
        Candidate c = cands[i];
        for (double& v : c.grid) v /= xyz[i].y;
        const fourier::XYZ w{xyz[i].x / xyz[i].y, 1.0, xyz[i].z / xyz[i].y};
        const fourier::CoeffsD co = fourier::projectGrid(c.grid.data(), maxN);
        cs.illuminants.push_back({c.name, c.grid, w, co});
        std::vector<double>().swap(c.grid);  // (the direct check needs the coefficients only)
        cs.direct.push_back({std::move(c), w, w, co});
      }
      continue;
    }
    const fourier::XYZ white{mean.x / mean.y, 1.0, mean.z / mean.y};
    const size_t firstDirect = cs.direct.size();
    cs.direct.resize(firstDirect + cands.size());
    tbb::parallel_for(size_t(0), cands.size(), [&](size_t i) {
      Candidate& c = cands[i];
      for (double& v : c.grid) v /= maxY;
      const fourier::XYZ exact{xyz[i].x / maxY, xyz[i].y / maxY, xyz[i].z / maxY};
      fourier::CoeffsD co = fourier::projectGrid(c.grid.data(), maxN);
      std::vector<double>().swap(c.grid);
      cs.direct[firstDirect + i] = {std::move(c), exact, white, std::move(co)};
    });
    for (double& v : meanGrid) v /= mean.y;
    cs.illuminants.push_back({emitterName + " (luminance-weighted mean of its " + cs.groups[size_t(g)].texture + ")",
                              meanGrid, white, fourier::projectGrid(meanGrid.data(), maxN)});
  }
  // Reflectance-like spectra of the materials (textures: their texel cells), one parameter at a
  // time: its candidates are projected and their pairs' exact colours computed, then their 471-value
  // grids are released (a photograph's thousands of texel colours would otherwise hold 3.7 kB each).
  // The work on a parameter's candidates runs in parallel; each entry is independent, so the result
  // does not depend on the split.
  const size_t L = cs.illuminants.size();
  std::vector<fourier::XYZ> exact;  // reflectance-major: r * L + l
  for (size_t m = 0; m < scene.materials.size(); ++m) {
    auto* cmat = dynamic_cast<const CoefficientMaterial*>(scene.materials[m].get());
    if (!cmat) continue;
    const std::string name = "'" + (m < scene.materialNames.size() ? scene.materialNames[m] : std::to_string(m)) + "'";
    for (const SpectralParam& sp : cmat->spectralParams()) {
      const size_t first = cs.refl.size();
      if (spectraOf(sp, name, cs.refl, texels, cs.groups) >= 0) ++cs.reflGroups;
      cs.reflC.resize(cs.refl.size());
      exact.resize(cs.refl.size() * L);
      tbb::parallel_for(first, cs.refl.size(), [&](size_t r) {
        Candidate& c = cs.refl[r];
        cs.reflC[r] = fourier::projectGrid(c.grid.data(), maxN);
        double prod[fourier::kGridCount];
        for (size_t l = 0; l < L; ++l) {
          for (int q = 0; q < fourier::kGridCount; ++q) prod[q] = cs.illuminants[l].grid[q] * c.grid[q];
          exact[r * L + l] = cm.xyzOfGrid(prod);
        }
        std::vector<double>().swap(c.grid);
      });
    }
  }
  // Pairs (illuminant, reflectance) with their exact colour, illuminant-major.
  const size_t R = cs.refl.size();
  cs.pairs.resize(L * R);
  for (size_t l = 0; l < L; ++l)
    for (size_t r = 0; r < R; ++r) cs.pairs[l * R + r] = {int(l), int(r), exact[r * L + l]};
  return cs;
}

// The check at n: the worst ΔE76 of the untextured candidates, the share of each texture's texels
// at or above target_de (per illuminant for reflectances), of the zeroth colour and (withMese) of
// MESE's colour of the same coefficients. failFast: stop at the first failure (moving a failing pair
// to the front for the next n). *why names the worst candidate that decides.
struct SizeCheck {
  double worst = 0, worstZeroth = 0, worstMese = 0;  // over the untextured candidates and the texels
  double worstTexel = 0;   // the worst texel (inside or outside a texture's allowed share)
  double worstShare = 0;   // the largest share of a texture's texels at or above target_de
  std::string why, whyTexel, whyShare;
  bool fails = false;
};
SizeCheck checkSize(ChoiceSet& cs, int n, double targetDE, bool withMese, bool failFast) {
  const auto& cm = cieMatcher();
  SizeCheck r;
  // Share of texels at or above target per (illuminant or direct, texture group).
  std::map<std::pair<int, int>, double> failing;
  auto note = [&](const fourier::CoeffsD& c, const fourier::XYZ& exact, const fourier::XYZ& white,
                  const std::string& name, int group, int illuminant, double weight) {
    const double ez = deltaERelative(cm.xyzZeroth(c), exact, white);
    // MESE's colour on smooth spectra is biased at some M where the zeroth colour is not
    // (docs/fourier.md, "MESE on smooth spectra"), and the zeroth colour is what MESE falls back to:
    // with color=mese both must meet the target.
    const double em = withMese ? deltaERelative(cm.xyzMese(c), exact, white) : 0.0;
    const double e = std::max(ez, em);
    const std::string label = name + (em > ez ? " (MESE colour)" : "");
    bool failed = e >= targetDE;
    if (group < 0) {
      r.worstZeroth = std::max(r.worstZeroth, ez);
      r.worstMese = std::max(r.worstMese, em);
      if (e > r.worst) r.worst = e, r.why = label;
    } else {
      if (e > r.worstTexel) r.worstTexel = e, r.whyTexel = label;
      if (failed) {
        double& share = failing[{illuminant, group}];
        share += weight;
        if (share > r.worstShare) r.worstShare = share, r.whyShare = cs.groups[size_t(group)].texture;
        failed = share > kTexelShare;
      }
    }
    if (failed) r.fails = true;
    return failed;
  };
  for (const ChoiceSet::Direct& d : cs.direct) {
    if (r.fails && failFast) return r;
    note(firstN(d.coeffs, n), d.exact, d.white, d.c.name, d.c.group, -1, d.c.weight);
  }
  std::vector<fourier::CoeffsD> cl(cs.illuminants.size());
  for (size_t l = 0; l < cs.illuminants.size(); ++l) cl[l] = firstN(cs.illuminants[l].coeffs, n);
  for (size_t i = 0; i < cs.pairs.size() && !(r.fails && failFast); ++i) {
    const ChoiceSet::Pair& p = cs.pairs[i];
    const Candidate& refl = cs.refl[size_t(p.r)];
    const fourier::CoeffsD prod = fourier::product(cl[size_t(p.l)], firstN(cs.reflC[size_t(p.r)], n));
    const bool failed = note(prod, p.exact, cs.illuminants[size_t(p.l)].white,
                             cs.illuminants[size_t(p.l)].name + " x " + refl.name, refl.group, p.l, refl.weight);
    if (failed && failFast) std::rotate(cs.pairs.begin(), cs.pairs.begin() + i, cs.pairs.begin() + i + 1);  // hardest first next time
  }
  return r;
}
}  // namespace

int FourierSetup::chooseSize(const Scene& scene, double* worstDE, std::string* reason) const {
  PhaseScope phase("M choice");
  ChoiceSet cs = buildChoiceSet(scene, maxCoefficients);
  spectraChecked = cs.refl.size();
  lightSpectraChecked = cs.direct.size();
  const bool withMese = method == fourier::ColorMethod::Mese;
  int chosen = cs.maxN;
  SizeCheck last;
  for (int n = 2; n <= cs.maxN; ++n) {
    last = checkSize(cs, n, targetDE, withMese, true);
    if (!last.fails) {
      chosen = n;
      break;
    }
  }
  // The report: every candidate at the chosen n.
  last = checkSize(cs, chosen, targetDE, withMese, false);
  *worstDE = last.worst;
  *reason = last.why;
  texturesChecked = cs.groups.size();
  texelCellsChecked = 0;
  texelCellsLeftOut = 0;
  for (const Group& g : cs.groups) texelCellsChecked += std::min(g.distinct, kMaxTexelCells), texelCellsLeftOut += g.leftOut > 0;
  chosenTexelShare = last.worstShare;
  chosenWorstTexel = last.worstTexel;
  chosenTexelReason = last.whyTexel;
  chosenShareTexture = last.whyShare;
  chosenFails = last.fails;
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
