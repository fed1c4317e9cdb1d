// Shared helpers of the hydra_fourier tests: a tiny CSV reader (the library itself reads no files),
// the CIE 1931 CMFs and reference integrals.
#pragma once
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "hydra_fourier/fourier.h"

namespace hft {

using namespace hf::fourier;

// The bit pattern of a float (bit-for-bit comparisons of kernels).
inline uint32_t floatBits(float x) {
  uint32_t b;
  std::memcpy(&b, &x, 4);
  return b;
}

struct Csv {
  std::vector<std::string> names;          // value columns (header without the first column)
  std::vector<double> lambda;              // first column
  std::vector<std::vector<double>> cols;   // cols[j][i]
  const std::vector<double>& col(const std::string& n) const {
    for (size_t j = 0; j < names.size(); ++j)
      if (names[j] == n) return cols[j];
    throw std::runtime_error("no column " + n);
  }
};

inline std::string dataPath(const std::string& rel) {
  return std::string(HF_SOURCE_DIR) + "/data/spectra/" + rel;
}

inline Csv readCsv(const std::string& rel) {
  std::ifstream in(dataPath(rel));
  if (!in) throw std::runtime_error("cannot open " + dataPath(rel));
  Csv csv;
  std::string line;
  std::getline(in, line);
  {
    std::stringstream ss(line);
    std::string cell;
    std::getline(ss, cell, ',');
    while (std::getline(ss, cell, ',')) {
      if (!cell.empty() && cell.back() == '\r') cell.pop_back();
      csv.names.push_back(cell);
    }
  }
  csv.cols.resize(csv.names.size());
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    std::string cell;
    std::getline(ss, cell, ',');
    csv.lambda.push_back(std::stod(cell));
    for (size_t j = 0; j < csv.names.size(); ++j) {
      std::getline(ss, cell, ',');
      csv.cols[j].push_back(cell.empty() ? 0.0 : std::stod(cell));
    }
  }
  return csv;
}

inline const ColorMatcher& cie() {
  static const ColorMatcher cm = [] {
    Csv c = readCsv("cmf/cie1931_2deg_xyz_1nm.csv");
    if (c.lambda.size() != size_t(kGridCount) || c.lambda[0] != 360 || c.lambda.back() != 830)
      throw std::runtime_error("unexpected CMF table");
    return ColorMatcher(c.cols[0].data(), c.cols[1].data(), c.cols[2].data());
  }();
  return cm;
}

// The piecewise-linear function of tabulated data on the 1 nm grid.
inline std::vector<double> onGrid(const std::vector<double>& l, const std::vector<double>& v) {
  std::vector<double> g(kGridCount);
  for (int i = 0; i < kGridCount; ++i) g[i] = evalTabulated(l.data(), v.data(), int(l.size()), 360.0 + i);
  return g;
}

inline double relErr(const XYZ& a, const XYZ& ref) {
  const double s = std::max({std::abs(ref.x), std::abs(ref.y), std::abs(ref.z), 1e-300});
  return std::max({std::abs(a.x - ref.x), std::abs(a.y - ref.y), std::abs(a.z - ref.z)}) / s;
}

// Naive double reference of the truncated product (two-sided convolution, docs/math.md (3.1)).
inline CoeffsD naiveProduct(const CoeffsD& a, const CoeffsD& b) {
  const int n = a.n, M = n - 1;
  CoeffsD p(n);
  auto at = [&](const CoeffsD& v, int i) { i = std::abs(i); return i <= M ? v.c[i] : 0.0; };
  for (int k = 0; k < n; ++k) {
    double s = 0;
    for (int j = -M; j <= M; ++j) s += at(a, j) * at(b, k - j);
    p.c[k] = s;
  }
  return p;
}

}  // namespace hft
