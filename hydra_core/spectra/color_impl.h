#pragma once
// Template bodies for color.h.
namespace hf {
template <class F>
Vec3 spectrumToXYZ(const F& f) {
  const float* X = cieX();
  const float* Y = cieY();
  const float* Z = cieZ();
  double x = 0, y = 0, z = 0;
  for (int i = 0; i < kCieCount; ++i) {
    double w = (i == 0 || i == kCieCount - 1) ? 0.5 : 1.0;
    double v = w * f(kLambdaMin + float(i));
    x += v * X[i];
    y += v * Y[i];
    z += v * Z[i];
  }
  return Vec3(float(x / kCieYIntegral), float(y / kCieYIntegral), float(z / kCieYIntegral));
}
}  // namespace hf
