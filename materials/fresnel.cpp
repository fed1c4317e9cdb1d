#include "materials/fresnel.h"

#include <algorithm>
#include <cmath>
#include <complex>

namespace hf {

float fresnelDielectric(float cosThetaI, float eta) {
  if (!(eta > 0.0f) || !std::isfinite(eta) || !std::isfinite(cosThetaI)) return 1.0f;
  cosThetaI = std::clamp(cosThetaI, -1.0f, 1.0f);
  if (cosThetaI < 0) {
    eta = 1.0f / eta;
    cosThetaI = -cosThetaI;
  }
  float sin2I = std::max(0.0f, 1.0f - cosThetaI * cosThetaI);
  float sin2T = sin2I / (eta * eta);
  if (sin2T >= 1.0f) return 1.0f;  // total internal reflection
  float cosT = std::sqrt(std::max(0.0f, 1.0f - sin2T));
  float a = eta * cosThetaI, b = eta * cosT;
  float rPar = (a - cosT) / (a + cosT);
  float rPerp = (cosThetaI - b) / (cosThetaI + b);
  if (!(a + cosT > 0) || !(cosThetaI + b > 0)) return 1.0f;  // grazing: both terms -> 1
  return std::clamp(0.5f * (rPar * rPar + rPerp * rPerp), 0.0f, 1.0f);
}

float fresnelConductor(float cosThetaI, float n, float k) {
  if (!std::isfinite(cosThetaI) || !std::isfinite(n) || !std::isfinite(k)) return 1.0f;
  using C = std::complex<double>;
  double c = std::clamp(double(cosThetaI), 0.0, 1.0);
  C eta(std::max(0.0, double(n)), std::max(0.0, double(k)));
  if (std::norm(eta) < 1e-12) return 1.0f;
  double sin2I = 1.0 - c * c;
  C sin2T = sin2I / (eta * eta);
  C cosT = std::sqrt(1.0 - sin2T);  // principal root
  C rPar = (eta * c - cosT) / (eta * c + cosT);
  C rPerp = (c - eta * cosT) / (c + eta * cosT);
  double f = 0.5 * (std::norm(rPar) + std::norm(rPerp));
  if (!std::isfinite(f)) return 1.0f;
  return float(std::clamp(f, 0.0, 1.0));
}

float fresnelConductorReal(float cosThetaI, float n, float k) {
  double c = std::clamp(double(cosThetaI), 0.0, 1.0);
  double nn = std::max(0.0, double(n)), kk = std::max(0.0, double(k));
  double cos2 = c * c, sin2 = 1.0 - cos2;
  double t0 = nn * nn - kk * kk - sin2;
  double a2b2 = std::sqrt(std::max(0.0, t0 * t0 + 4.0 * nn * nn * kk * kk));
  double a = std::sqrt(std::max(0.0, 0.5 * (a2b2 + t0)));
  double t1 = a2b2 + cos2, t2 = 2.0 * a * c;
  if (!(t1 + t2 > 0)) return 1.0f;
  double rs = (t1 - t2) / (t1 + t2);
  double t3 = cos2 * a2b2 + sin2 * sin2, t4 = t2 * sin2;
  double rp = (t3 + t4 > 0) ? rs * (t3 - t4) / (t3 + t4) : rs;
  double f = 0.5 * (rs + rp);
  if (!std::isfinite(f)) return 1.0f;
  return float(std::clamp(f, 0.0, 1.0));
}

float fresnelConductorNormal(float n, float k) {
  float num = (n - 1) * (n - 1) + k * k, den = (n + 1) * (n + 1) + k * k;
  return den > 0 ? num / den : 1.0f;
}

float fresnelSchlick(float f0, float cosTheta) {
  float m = 1.0f - std::clamp(cosTheta, 0.0f, 1.0f);
  float m2 = m * m;
  return f0 + (1.0f - f0) * m2 * m2 * m;
}

float dielectricF0(float eta) {
  float r = (eta - 1.0f) / (eta + 1.0f);
  return r * r;
}

}  // namespace hf
