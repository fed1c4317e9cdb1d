// Tabulated spectra. The file readers (.spd, .csv) are scene_io/hydra/spectrum_files.cpp. See spectrum.h.
#include "hydra_core/spectra/spectrum.h"
#include "hydra_core/base/math.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace hf {

TabulatedSpectrum::TabulatedSpectrum(std::vector<float> lambda, std::vector<float> value, const SourceLoc& loc)
    : lambda_(std::move(lambda)), value_(std::move(value)) {
  if (lambda_.size() != value_.size())
    fail(loc, "spectrum has " + std::to_string(lambda_.size()) + " wavelengths but " +
                  std::to_string(value_.size()) + " values");
  if (lambda_.empty()) fail(loc, "spectrum has no samples");
  for (size_t i = 0; i < lambda_.size(); ++i) {
    if (!std::isfinite(lambda_[i]) || !std::isfinite(value_[i]))
      fail(loc, "spectrum sample " + std::to_string(i) + " is not finite (NaN or Inf)");
    if (i > 0 && !(lambda_[i] > lambda_[i - 1]))
      fail(loc, "spectrum wavelengths must be strictly ascending (" + std::to_string(lambda_[i - 1]) +
                    " then " + std::to_string(lambda_[i]) + " nm)");
  }
  buildBuckets();
}

void TabulatedSpectrum::buildBuckets() {
  bucket_.clear();
  grid_.clear();
  uniform_ = false;
  uniformValues_.clear();
  if (lambda_.size() >= 2) {
    double d0 = double(lambda_[1]) - lambda_[0];
    bool uni = d0 > 0;
    for (size_t i = 1; uni && i < lambda_.size(); ++i) {
      double expect = double(lambda_[0]) + d0 * double(i);
      uni = std::abs(double(lambda_[i]) - expect) <= 1e-5 * std::max(1.0, std::abs(expect));
    }
    bool integral = !uni && double(lambda_.back()) - lambda_.front() <= 20000;
    for (size_t i = 0; integral && i < lambda_.size(); ++i) integral = lambda_[i] == std::round(lambda_[i]);
    if (uni) {
      uniform_ = true;
      step_ = float((double(lambda_.back()) - lambda_[0]) / double(lambda_.size() - 1));
      invStep_ = 1.0f / step_;
      uniformValues_ = value_;
    } else if (integral) {
      uniform_ = true;
      step_ = invStep_ = 1.0f;
      size_t count = size_t(lambda_.back() - lambda_.front()) + 1;
      uniformValues_.resize(count);
      size_t seg = 0;
      for (size_t j = 0; j < count; ++j) {
        float x = lambda_.front() + float(j);
        while (seg + 2 < lambda_.size() && lambda_[seg + 1] <= x) ++seg;
        float t = (x - lambda_[seg]) / (lambda_[seg + 1] - lambda_[seg]);
        uniformValues_[j] = value_[seg] + t * (value_[seg + 1] - value_[seg]);
      }
    }
  }
  double span = double(lambda_.back()) - double(lambda_.front());
  if (lambda_.size() < 2 || !(span > 0) || span > 1e6) return;  // binary search fallback
  slope_.resize(lambda_.size() - 1);
  for (size_t i = 0; i + 1 < lambda_.size(); ++i)
    slope_[i] = (value_[i + 1] - value_[i]) / (lambda_[i + 1] - lambda_[i]);
  size_t nb = size_t(std::ceil(span)) + 1;
  bucket_.resize(nb);
  size_t i = 0;
  for (size_t b = 0; b < nb; ++b) {
    float edge = float(double(lambda_.front()) + double(b));
    while (i < lambda_.size() && !(lambda_[i] > edge)) ++i;
    bucket_[b] = uint32_t(i);
  }
  bool integral = true;
  for (float l : lambda_) integral = integral && l == std::round(l);
  if (integral) {
    grid_.resize(471);
    for (int j = 0; j < 471; ++j) grid_[j] = eval(kLambdaMin + float(j));
  }
}

// Piecewise-linear; the outermost value is held outside [lambda.front(), lambda.back()].
float TabulatedSpectrum::eval(float lambda) const {
  const size_t n = lambda_.size();
  if (n == 0) return 0.0f;
  if (!(lambda > lambda_.front())) return value_.front();  // also catches NaN input
  if (lambda >= lambda_.back()) return value_.back();
  // First sample strictly greater than lambda; i >= 1 and i <= n-1 here.
  size_t i;
  if (!bucket_.empty()) {
    // one bucket back: float rounding of (lambda - front) may land on the next integer
    size_t b = std::min(bucket_.size() - 1, size_t(lambda - lambda_.front()));
    i = std::max<size_t>(1, bucket_[b > 0 ? b - 1 : 0]);
    while (i < n - 1 && !(lambda_[i] > lambda)) ++i;
  } else {
    i = size_t(std::upper_bound(lambda_.begin(), lambda_.end(), lambda) - lambda_.begin());
  }
  if (!slope_.empty()) return value_[i - 1] + (lambda - lambda_[i - 1]) * slope_[i - 1];
  float l0 = lambda_[i - 1], l1 = lambda_[i];
  float t = (lambda - l0) / (l1 - l0);
  return lerp(t, value_[i - 1], value_[i]);
}

void TabulatedSpectrum::evalMany(const float* lambda, int n, float* out) const {
  if (!uniform_) {
    if (bucket_.empty()) {
      for (int i = 0; i < n; ++i) out[i] = eval(lambda[i]);
      return;
    }
    // Same result as eval(): bucket start, short forward walk, slope form of the lerp.
    const float* L = lambda_.data();
    const float* V = value_.data();
    const float* S = slope_.data();
    const float lo = L[0], hi = lambda_.back();
    const size_t last = lambda_.size() - 1, nb = bucket_.size();
    for (int j = 0; j < n; ++j) {
      float x = lambda[j];
      if (!(x > lo)) {
        out[j] = V[0];
        continue;
      }
      if (x >= hi) {
        out[j] = V[last];
        continue;
      }
      size_t b = std::min(nb - 1, size_t(x - lo));
      size_t i = std::max<size_t>(1, bucket_[b > 0 ? b - 1 : 0]);
      while (i < last && !(L[i] > x)) ++i;
      out[j] = V[i - 1] + (x - L[i - 1]) * S[i - 1];
    }
    return;
  }
  const float l0 = lambda_.front();
  const int last = int(uniformValues_.size()) - 1;
  const float* v = uniformValues_.data();
  for (int i = 0; i < n; ++i) {
    float t = (lambda[i] - l0) * invStep_;
    t = t > 0 ? (t < float(last) ? t : float(last)) : 0.0f;  // hold the outermost values (NaN -> 0)
    int k = std::min(int(t), last - 1);
    float f = t - float(k);
    out[i] = v[k] + f * (v[k + 1] - v[k]);
  }
}

float TabulatedSpectrum::maxValue() const {
  return value_.empty() ? 0.0f : *std::max_element(value_.begin(), value_.end());
}

}  // namespace hf
