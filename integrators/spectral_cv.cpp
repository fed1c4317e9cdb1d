// "spectral_cv": wavelength sampling with the path's Fourier estimate as a control variate
// (docs/math.md §7, integrators/spectral_cv.h). Each path carries C sampled wavelengths AND the M+1
// Fourier coefficients of its throughput; per camera sample the film receives
//   F + α (G − G̃)        (XYZ, then linear sRGB)
// F the wavelength estimate, G̃ the Fourier radiance at the same wavelengths, G its exact integral.
//
// Parameters (XML <integrator type="spectral_cv"> children or -D):
//   wavelength_sampler = uniform | stratified | hero   (default stratified)
//   wavelength_count   = C, 1..32                      (default 8: the paper's 8 wavelengths + 4 coefficients)
//   coefficients       = M+1, 1..64, 0 = automatic as in "fourier"   (default 4)
//   target_de, max_coefficients: the automatic choice, as in "fourier"
//   cv_emission        = exact | projected   (default exact). exact: the coefficients carry only the
//                        throughput; each untextured emission spectrum E enters the control variate
//                        exactly, G̃ = (1/C) Σ_j b̃(λ_j) E(λ_j) x̄/p and G = ∫ b̃ E x̄ (cv::EmitterWeights),
//                        so that a lamp's peaks are in G̃ as they are in F. projected: the paper's form,
//                        E projected to M+1 coefficients like every other spectrum (its peaks are lost
//                        and G̃ barely correlates with F under line spectra: docs/spectral-cv.md).
//   alpha              = fixed α (default 1; 0 = plain wavelength sampling)
//   alpha_estimate     = none | tile   (default none). tile: α* = Cov(F, G̃−G)/Var(G̃−G) per XYZ channel,
//                        pooled over alpha_tile × alpha_tile pixels, clamped to [alpha_min, alpha_max],
//                        from EARLIER samples only: sample s ∈ [2^b, 2^(b+1)) uses the samples < 2^b
//                        (samples 0 use `alpha`). Never from the sample itself, so it stays unbiased.
//   alpha_tile (16), alpha_min (0), alpha_max (2)
//   mode, max_depth, max_diffuse_depth as for every path integrator.
//
// Why the path has a separate direction wavelength λ_d (lane C): the control variate is zero-mean
// only if L̃ is independent of the estimation wavelengths λ_0..λ_{C-1}. Materials may choose lobes
// or (dispersion) directions with the hero wavelength, and Russian roulette looks at the throughput;
// so every decision here uses λ_d (drawn independently) and the Fourier throughput, never λ_j.
//
// Dispersion (a sample with wavelengthDependentDirection, chosen with λ_d): the coefficient vector
// cannot follow (FourierRep collapses). Here the C estimation lanes and the coefficients stop; the
// path continues with λ_d alone. What stays unbiased (docs/spectral-cv.md):
//   F = (1/C) Σ_j L_pre(λ_j) x̄/p  +  L_post(λ_d) x̄(λ_d)/p(λ_d)        (docs/math.md (7.7))
// (paths without a dispersive vertex estimated at the λ_j, paths through one at λ_d: each part is
// unbiased given the other's wavelengths, since λ_d and the λ_j are independent), and the control
// variate uses only the radiance gathered BEFORE the event, L̃_pre, which is fixed by the path
// prefix (independent of the λ_j), so E[G̃_pre] = G_pre still holds.
#include <chrono>
#include <cmath>

#include "hydra_core/render/scene.h"
#include "hydra_core/render/wavelength_integrator.h"
#include "integrators/fourier_common.h"
#include "integrators/fourier_rep.h"
#include "integrators/spectral_cv.h"

namespace hf {
namespace {

constexpr int kLanes = cv::kMaxWavelengths + 1;
constexpr int kMaxClasses = 8;  // emitter classes with exact colour weights (+ class 0: projected)

struct CVRep {
  struct Spec {
    float v[kLanes];  // lanes 0..C-1: estimation wavelengths, lane C: the direction wavelength λ_d
    fourier::Coeffs c;
  };
  struct Path {
    float lambda[kLanes];
    int cell[kLanes];
    float frac[kLanes];
    bool collapsed = false;      // after a dispersive event: only lane C lives
    FourierRep::Path fourier;    // never collapsed by FourierRep (the collapse is handled here)
    // Exact emission: the emitter class of the last emission() (the path tracer always adds an
    // emission right after evaluating it) and the radiance coefficients per class (throughput
    // only; the class's spectrum enters G exactly through its colour weights).
    mutable int emitterClass = 0;
    uint32_t used = 0;
    fourier::Coeffs Lk[kMaxClasses];
  };

  int C = 8;
  cv::WavelengthSet set = cv::WavelengthSet::Stratified;
  FourierRep four;  // coefficient arithmetic, emitters and materials (no film)
  const fourier::ColorMatcher* cm = nullptr;
  mutable RGBFilm* film = nullptr;
  // α per tile and XYZ channel (3 floats per tile), and per-pixel statistics for the estimate.
  const float* alpha = nullptr;
  Vec3 alphaFixed{1, 1, 1};
  int width = 0, tile = 16, tilesX = 1;
  mutable cv::AlphaStats* stats = nullptr;
  // Emitter classes (cv_emission=exact): class k >= 1 is one untextured emission spectrum.
  std::vector<int> lightClass, surfaceClass;            // by light / material index, 0 = projected
  std::vector<const SpectralParam*> classSpectrum;      // by class (entry 0 unused)
  std::vector<cv::EmitterWeights> classWeights;

  int first(const Path& p) const { return p.collapsed ? C : 0; }
  int count(const Path& p) const { return p.collapsed ? 1 : C + 1; }
  SpectralQuery query(const Path& p) const {
    const int f = first(p);
    return SpectralQuery{SpectralQuery::Wavelengths, p.lambda + f, count(p), p.cell + f, p.frac + f};
  }

  void startPath(Sampler& s, Path& p) const {
    p.collapsed = false;
    p.used = 0;
    p.emitterClass = 0;
    cv::sampleWavelengths(set, C, s, p.lambda);
    p.lambda[C] = kLambdaMin + std::min(s.next1D(), 0x1.fffffep-1f) * kLambdaRange;
    for (int j = 0; j <= C; ++j) cv::gridCell(p.lambda[j], p.cell[j], p.frac[j]);
    p.fourier = FourierRep::Path{};
    p.fourier.lambda = p.lambda[C];
  }
  void setOne(Spec& a, const Path& p) const {
    for (int j = 0; j <= C; ++j) a.v[j] = 1;
    four.setOne(a.c, p.fourier);
  }
  void setZero(Spec& a, const Path& p) const {
    for (int j = 0; j <= C; ++j) a.v[j] = 0;
    four.setZero(a.c, p.fourier);
  }
  void emission(int li, const Light& light, Vec2 uv, float w, const Path& p, Spec& out) const {
    const int f = first(p), n = count(p);
    light.emission().eval(uv, query(p), out.v + f);
    for (int j = f; j < f + n; ++j) out.v[j] *= w;
    if (p.collapsed) return;
    p.emitterClass = li < int(lightClass.size()) ? lightClass[li] : 0;
    if (p.emitterClass > 0)
      out.c = fourier::Coeffs::constant(four.n, w);
    else
      four.emission(li, light, uv, w, p.fourier, out.c);
  }
  void surfaceEmission(int mi, const SpectralParam& e, Vec2 uv, const Path& p, Spec& out) const {
    e.eval(uv, query(p), out.v + first(p));
    if (p.collapsed) return;
    p.emitterClass = mi < int(surfaceClass.size()) ? surfaceClass[mi] : 0;
    if (p.emitterClass > 0)
      out.c = fourier::Coeffs::constant(four.n, 1.0f);
    else
      four.surfaceEmission(mi, e, uv, p.fourier, out.c);
  }
  // The coefficient accumulator of the emitter just evaluated.
  fourier::Coeffs& target(Spec& acc, Path& p) const {
    const int k = p.emitterClass;
    if (k == 0) return acc.c;
    if (!(p.used & (1u << k))) {
      p.Lk[k].resize(four.n);
      p.used |= 1u << k;
    }
    return p.Lk[k];
  }
  // Black only when the coefficients AND every lane are black: the decision must not depend on the
  // estimation wavelengths alone (when the coefficients are black, L̃ gains nothing further anyway).
  bool bsdf(int mi, const Material& m, const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample* bs,
            const Path& p, Spec& out) const {
    const int f = first(p), n = count(p);
    m.eval(sc, wo, wi, bs, query(p), out.v + f);
    float sum = 0;
    for (int j = f; j < f + n; ++j) sum += out.v[j];
    if (p.collapsed) return sum > 0;
    const bool coeff = four.bsdf(mi, m, sc, wo, wi, bs, p.fourier, out.c);
    return sum > 0 || coeff;
  }
  void mulScale(Spec& a, const Spec& b, float s, Path& p) const {
    for (int j = first(p); j <= C; ++j) a.v[j] *= b.v[j] * s;
    if (!p.collapsed) four.mulScale(a.c, b.c, s, p.fourier);
  }
  void scale(Spec& a, float s, Path& p) const {
    for (int j = first(p); j <= C; ++j) a.v[j] *= s;
    if (!p.collapsed) four.scale(a.c, s, p.fourier);
  }
  // Radiance: lanes 0..C-1 before a dispersive event, lane C only after it (so that L.v[C] holds
  // exactly the post-event radiance), the coefficients only before it.
  void addProduct(Spec& acc, const Spec& a, const Spec& b, float s, Path& p) const {
    if (p.collapsed) {
      acc.v[C] += a.v[C] * b.v[C] * s;
      return;
    }
    for (int j = 0; j < C; ++j) acc.v[j] += a.v[j] * b.v[j] * s;
    four.addProduct(target(acc, p), a.c, b.c, s, p.fourier);
  }
  void addProduct3(Spec& acc, const Spec& a, const Spec& b, const Spec& c, float s, Path& p) const {
    if (p.collapsed) {
      acc.v[C] += a.v[C] * b.v[C] * c.v[C] * s;
      return;
    }
    for (int j = 0; j < C; ++j) acc.v[j] += a.v[j] * b.v[j] * c.v[j] * s;
    four.addProduct3(target(acc, p), a.c, b.c, c.c, s, p.fourier);
  }
  // Russian roulette from the direction lane and the Fourier mean (independent of the λ_j), with a
  // floor so that a path is never ended with certainty while an estimation lane may carry light.
  float rrValue(const Spec& beta, const Path& p) const {
    float v = beta.v[C];
    if (!p.collapsed) v = std::max(v, beta.c.c[0]);
    return std::max(v, 0.05f);
  }
  float heroLambda(const Path& p) const { return p.lambda[C]; }
  void terminateSecondary(Path& p, Spec& beta) const {
    if (p.collapsed) return;
    for (int j = 0; j < C; ++j) beta.v[j] = 0;
    p.collapsed = true;
  }

  cv::Terms terms(const Spec& L, const Path& p) const {
    cv::Terms t;
    cv::XYZAccumulator a;
    for (int j = 0; j < C; ++j) a.add(cv::cmfAt(p.cell[j], p.frac[j]), double(L.v[j]));
    t.F = a.result(C);
    if (p.collapsed && L.v[C] != 0) {
      cv::XYZAccumulator d;
      d.add(cv::cmfAt(p.cell[C], p.frac[C]), double(L.v[C]));
      Vec3 post = d.result(1);
      t.F = t.F + post;
    }
    cv::fourierTerms(L.c, *cm, C, p.lambda, p.cell, p.frac, t.Gt, t.G);
    for (int k = 1; k < int(classSpectrum.size()); ++k) {
      if (!(p.used & (1u << k))) continue;
      float Ev[kLanes];
      classSpectrum[k]->eval(Vec2(0, 0), SpectralQuery{SpectralQuery::Wavelengths, p.lambda, C, p.cell, p.frac}, Ev);
      cv::emitterTerms(p.Lk[k], classWeights[k], Ev, C, p.lambda, p.cell, p.frac, t.Gt, t.G);
    }
    return t;
  }
  void splat(size_t pixel, const Spec& L, const Path& p, RenderCounters& ctr) const {
    cv::Terms t = terms(L, p);
    const bool cvFinite = std::isfinite(t.G.x) && std::isfinite(t.G.y) && std::isfinite(t.G.z) &&
                          std::isfinite(t.Gt.x) && std::isfinite(t.Gt.y) && std::isfinite(t.Gt.z);
    Vec3 a = alphaFixed;
    if (alpha) {
      const int x = int(pixel % size_t(width)), y = int(pixel / size_t(width));
      const float* ta = alpha + 3 * (size_t(y / tile) * tilesX + x / tile);
      a = Vec3(ta[0], ta[1], ta[2]);
    }
    // A non-finite control variate (never seen; guarded) falls back to the plain estimate.
    Vec3 xyz = cvFinite ? t.estimate(a) : t.F;
    Vec3 rgb = xyzToLinearSRGB(xyz);
    if (!std::isfinite(rgb.x) || !std::isfinite(rgb.y) || !std::isfinite(rgb.z)) {
      ++ctr.rejected;
      film->addRejected(pixel);
      return;
    }
    if (stats && cvFinite && std::isfinite(t.F.x + t.F.y + t.F.z)) stats[pixel].add(t);
    film->add(pixel, rgb.x, rgb.y, rgb.z);
  }
};

// The wavelength integrators' film and progressive passes (hydra_core/render/wavelength_integrator.h),
// with the α statistics and the α blocks of its own.
class SpectralCVIntegrator : public WavelengthIntegrator<CVRep> {
 public:
  explicit SpectralCVIntegrator(const ParamSet& p) : WavelengthIntegrator(p), setup_(fourierParams(p)) {
    rep_.set = cv::parseSet(p.getEnum("wavelength_sampler", {"uniform", "stratified", "hero"}, "stratified"));
    rep_.C = p.getInt("wavelength_count", 8);
    if (rep_.C < 1 || rep_.C > cv::kMaxWavelengths)
      fail(p.where("wavelength_count"), "wavelength_count must be in 1.." + std::to_string(cv::kMaxWavelengths) +
                                            ", got " + std::to_string(rep_.C));
    exactEmission_ = p.getEnum("cv_emission", {"exact", "projected"}, "exact") == "exact";
    alpha_ = p.getFloat("alpha", 1.0f);
    if (!std::isfinite(alpha_)) fail(p.where("alpha"), "alpha must be a finite number");
    estimate_ = p.getEnum("alpha_estimate", {"none", "tile"}, "none") == "tile";
    tile_ = p.getInt("alpha_tile", 16);
    if (tile_ < 1) fail(p.where("alpha_tile"), "alpha_tile must be >= 1");
    alphaMin_ = p.getFloat("alpha_min", 0.0f);
    alphaMax_ = p.getFloat("alpha_max", 2.0f);
    if (!(alphaMin_ <= alphaMax_) || !std::isfinite(alphaMin_) || !std::isfinite(alphaMax_))
      fail(p.where("alpha_max"), "alpha_min <= alpha_max (finite) required");
  }
  std::string typeName() const override { return "spectral_cv"; }
  std::string describe() const override {
    std::string a = estimate_ ? "alpha per " + std::to_string(tile_) + "x" + std::to_string(tile_) +
                                    " tile from earlier samples (start " + fmt(alpha_) + ", clamp " + fmt(alphaMin_) +
                                    ".." + fmt(alphaMax_) + ")"
                              : "alpha " + fmt(alpha_);
    return "spectral_cv: " + std::to_string(rep_.C) + " " + cv::setName(rep_.set) + " wavelengths + M+1 = " +
           std::to_string(rep_.four.n) + " coefficients" + (setup_.autoChosen ? " (auto)" : "") + ", emission " +
           (exactEmission_ ? "exact" : "projected") + ", " + a + ", " + pathModeName(config_.mode);
  }

  void prepare(const Scene& scene, const RenderOptions& opt) override {
    PathIntegratorBase::prepare(scene, opt);
    auto t0 = std::chrono::steady_clock::now();
    setup_.prepareScene(scene, rep_.four);
    rep_.four.width = opt.width;
    rep_.cm = &cieMatcher();
    rep_.width = opt.width;
    rep_.tile = tile_;
    rep_.alphaFixed = Vec3(alpha_, alpha_, alpha_);
    buildEmitterClasses(scene);
    prepareSeconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  void startFilm(const RenderOptions& opt) override {
    WavelengthIntegrator::startFilm(opt);
    rep_.tilesX = (opt.width + tile_ - 1) / tile_;
    tilesY_ = (opt.height + tile_ - 1) / tile_;
    height_ = opt.height;
    if (estimate_) {
      stats_.assign(size_t(opt.width) * opt.height, cv::AlphaStats{});
      alphas_.assign(size_t(rep_.tilesX) * tilesY_ * 3, alpha_);
      rep_.stats = stats_.data();
      rep_.alpha = alphas_.data();
      alphaBlock_ = 0;
    } else {
      rep_.stats = nullptr;
      rep_.alpha = nullptr;
    }
  }
  RenderStats addSamples(const Scene& scene, const RenderOptions& opt, uint32_t s0, uint32_t s1) override {
    PathTracer<CVRep> pt(scene, *accel_, *lights_, rep_, config_);
    RenderStats st;
    // With estimated α the range is cut at the block starts 1, 2, 4, 8, ...: a block's α comes from
    // the statistics of the samples before it (the film is still independent of how the caller cuts).
    uint32_t s = s0;
    while (s < s1) {
      uint32_t e = s1;
      if (estimate_) {
        const uint32_t b = blockStart(s);
        if (b != alphaBlock_) updateAlpha(b);
        e = std::min(s1, b == 0 ? 1u : 2 * b);
      }
      RenderStats r = pt.render(*camera_, opt, s, e);
      st.samples += r.samples;
      st.rays += r.rays;
      st.seconds += r.seconds;
      s = e;
    }
    st.prepareSeconds = prepareSeconds_;
    return st;
  }
  void estimateMemory(const Scene& scene, const RenderOptions& opt, MemoryEstimate& out) const override {
    WavelengthIntegrator::estimateMemory(scene, opt, out);
    if (estimate_)
      out.push_back({"control-variate statistics per pixel (13 doubles)",
                     uint64_t(opt.width) * opt.height * sizeof(cv::AlphaStats)});
  }

 private:
  static std::string fmt(float v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", double(v));
    return b;
  }
  // Only the coefficient-count parameters of "fourier" apply here (no colour method, no film).
  // Each name is asked for whether it is set or not, so that it is listed as a valid parameter.
  static ParamSet fourierParams(const ParamSet& p) {
    ParamSet q;
    for (const char* k : {"target_de", "max_coefficients"}) {
      const std::string v = p.getString(k, "");
      if (p.has(k)) q.set(k, v, p.where(k));
    }
    q.set("coefficients", p.getString("coefficients", "4"),
          p.has("coefficients") ? p.where("coefficients") : SourceLoc{"spectral_cv default", 0});
    return q;
  }
  // One class per distinct untextured emission spectrum (lights and emissive materials), up to
  // kMaxClasses - 1; the others (textured emitters, environment maps, overflow) are projected.
  void buildEmitterClasses(const Scene& scene) {
    rep_.lightClass.assign(scene.lights.size(), 0);
    rep_.surfaceClass.assign(scene.materials.size(), 0);
    rep_.classSpectrum.assign(1, nullptr);
    rep_.classWeights.assign(1, cv::EmitterWeights{});
    if (!exactEmission_) return;
    auto classOf = [&](const SpectralParam& e) {
      if (e.hasTexture()) return 0;
      for (size_t k = 1; k < rep_.classSpectrum.size(); ++k)
        if (rep_.classSpectrum[k] == &e) return int(k);
      if (int(rep_.classSpectrum.size()) >= kMaxClasses) return 0;
      rep_.classSpectrum.push_back(&e);
      rep_.classWeights.emplace_back();
      rep_.classWeights.back().build([&](float l) { return e.evalBase(l); });
      return int(rep_.classSpectrum.size()) - 1;
    };
    for (size_t l = 0; l < scene.lights.size(); ++l) rep_.lightClass[l] = classOf(scene.lights[l]->emission());
    for (size_t m = 0; m < scene.materials.size(); ++m)
      if (const SpectralParam* e = scene.materials[m]->emission()) rep_.surfaceClass[m] = classOf(*e);
  }
  static uint32_t blockStart(uint32_t s) {
    if (s == 0) return 0;
    uint32_t b = 1;
    while (b <= s / 2) b *= 2;
    return b;
  }
  // α of every tile from the per-pixel statistics gathered so far (the samples before `block`).
  void updateAlpha(uint32_t block) {
    alphaBlock_ = block;
    const int W = rep_.width;
    for (int ty = 0; ty < tilesY_; ++ty)
      for (int tx = 0; tx < rep_.tilesX; ++tx) {
        double cov[3] = {0, 0, 0}, var[3] = {0, 0, 0}, n = 0;
        for (int y = ty * tile_; y < std::min(height_, (ty + 1) * tile_); ++y)
          for (int x = tx * tile_; x < std::min(W, (tx + 1) * tile_); ++x) {
            const cv::AlphaStats& s = stats_[size_t(y) * W + x];
            s.centred(cov, var);
            n += s.n;
          }
        Vec3 a = cv::alphaFromMoments(cov, var, n, alphaMin_, alphaMax_, alpha_);
        float* d = &alphas_[3 * (size_t(ty) * rep_.tilesX + tx)];
        d[0] = a.x, d[1] = a.y, d[2] = a.z;
      }
  }

  FourierSetup setup_;
  float alpha_ = 1, alphaMin_ = 0, alphaMax_ = 2;
  bool estimate_ = false, exactEmission_ = true;
  int tile_ = 16, tilesY_ = 1, height_ = 0;
  uint32_t alphaBlock_ = 0;
  std::vector<cv::AlphaStats> stats_;
  std::vector<float> alphas_;
};

}  // namespace
HF_REGISTER_INTEGRATOR(SpectralCVIntegrator, "spectral_cv",
                       "wavelength sampling (uniform/stratified/hero) with the path's Fourier estimate as control variate");
}  // namespace hf
