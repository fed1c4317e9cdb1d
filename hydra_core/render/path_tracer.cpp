#include "hydra_core/render/path_tracer.h"

namespace hf {

PathMode parsePathMode(const ParamSet& params) {
  std::string m = params.getEnum("mode", {"mispt", "naivept", "shadowpt"}, "mispt");
  if (m == "naivept") return PathMode::Naive;
  if (m == "shadowpt") return PathMode::Shadow;
  return PathMode::MIS;
}

const char* pathModeName(PathMode m) {
  switch (m) {
    case PathMode::Naive: return "naivept";
    case PathMode::Shadow: return "shadowpt";
    default: return "mispt";
  }
}

LightSampler::LightSampler(const Scene& scene) {
  double total = 0;
  std::vector<double> p(scene.lights.size());
  for (size_t i = 0; i < scene.lights.size(); ++i) {
    double w = scene.lights[i]->power();
    if (!(w > 0) || !std::isfinite(w)) w = 0;
    p[i] = w;
    total += w;
    if (scene.lights[i]->isEnvironment()) env_ = int(i);
  }
  pmf_.assign(p.size(), 0.0f);
  if (!(total > 0)) return;
  double acc = 0;
  cdf_.resize(p.size());
  for (size_t i = 0; i < p.size(); ++i) {
    pmf_[i] = float(p[i] / total);
    acc += p[i] / total;
    cdf_[i] = float(acc);
  }
  cdf_.back() = 1.0f;
}

int LightSampler::sample(float u, float* pmf) const {
  if (cdf_.empty()) {
    *pmf = 0;
    return -1;
  }
  int i = int(std::upper_bound(cdf_.begin(), cdf_.end(), u) - cdf_.begin());
  i = std::min(i, int(cdf_.size()) - 1);
  while (i > 0 && pmf_[i] == 0) --i;  // guard against a zero-power light at the end
  *pmf = pmf_[i];
  return i;
}

}  // namespace hf
