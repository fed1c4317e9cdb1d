#include "materials/belcour.h"

#include <algorithm>

#include "materials/fresnel.h"

namespace hf::belcour {

void basis(float mu, float b[4]) {
  float t = std::clamp(mu, 0.0f, 1.0f) * float(kNodes - 1);
  int i = std::clamp(int(t), 0, kNodes - 2);
  float w = std::clamp(t - float(i), 0.0f, 1.0f);
  b[0] = 1.0f;
  for (int q = 0; q < 3; ++q) b[q + 1] = kBasis[i][q] + w * (kBasis[i + 1][q] - kBasis[i][q]);
}

float peakMu(int i) { return float(kPeakNode[i]) / float(kNodes - 1); }

void conductorCoeffs(float n, float k, double c[4]) {
  const int ja = kPeakNode[0], jb = kPeakNode[1];
  // Basis values at the two nodes (exact node values: no interpolation).
  const double a00 = kBasis[ja][1], a01 = kBasis[ja][2];
  const double a10 = kBasis[jb][1], a11 = kBasis[jb][2];
  const double det = a00 * a11 - a01 * a10;  // ≈ 0.56 for the shipped fit: well conditioned
  double f0 = fresnelConductor(1.0f, n, k);
  double ra = double(fresnelConductor(peakMu(0), n, k)) - f0 - (1.0 - f0) * kBasis[ja][0];
  double rb = double(fresnelConductor(peakMu(1), n, k)) - f0 - (1.0 - f0) * kBasis[jb][0];
  c[0] = f0;
  c[1] = 1.0 - f0;
  c[2] = (a11 * ra - a01 * rb) / det;
  c[3] = (a00 * rb - a10 * ra) / det;
}

float evalModel(float mu, const double c[4]) {
  float b[4];
  basis(mu, b);
  return float(c[0] + c[1] * b[1] + c[2] * b[2] + c[3] * b[3]);
}

}  // namespace hf::belcour
