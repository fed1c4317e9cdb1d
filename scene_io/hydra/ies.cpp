#include "ies.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "hydra_core/base/math.h"

namespace hf {

namespace {

struct Tok {
  std::string s;
  int line;
};

// Linear interpolation position of x in ascending a: index i and fraction t (a.size() >= 1).
void locate(const std::vector<float>& a, float x, int& i, float& t) {
  if (a.size() == 1 || x <= a.front()) { i = 0; t = 0; return; }
  if (x >= a.back()) { i = int(a.size()) - 2; t = 1; return; }
  i = int(std::upper_bound(a.begin(), a.end(), x) - a.begin()) - 1;
  float d = a[i + 1] - a[i];
  t = d > 0 ? (x - a[i]) / d : 0;
}

}  // namespace

IesProfile parseIes(const std::string& text, const std::string& file) {
  std::istringstream in(text);
  std::string line;
  int lineNo = 0;
  bool tiltFound = false;
  std::string tilt;
  while (std::getline(in, line)) {
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    size_t p = line.find("TILT");
    if (p != std::string::npos && line.find('=', p) != std::string::npos) {
      tilt = line.substr(line.find('=', p) + 1);
      tilt.erase(0, tilt.find_first_not_of(" \t"));
      tilt.erase(tilt.find_last_not_of(" \t") + 1);
      tiltFound = true;
      break;
    }
  }
  if (!tiltFound) fail(SourceLoc{file, lineNo}, "not an IES LM-63 file: no TILT= line");
  std::vector<Tok> toks;
  while (std::getline(in, line)) {
    ++lineNo;
    std::istringstream ls(line);
    std::string w;
    while (ls >> w) toks.push_back({w, lineNo});
  }
  size_t k = 0;
  auto num = [&](const char* what) -> double {
    if (k >= toks.size()) fail(SourceLoc{file, lineNo}, std::string("unexpected end of IES data (expected ") + what + ")");
    const Tok& t = toks[k++];
    char* end = nullptr;
    double v = std::strtod(t.s.c_str(), &end);
    if (end == t.s.c_str() || *end != '\0' || !std::isfinite(v))
      fail(SourceLoc{file, t.line}, "bad number '" + t.s + "' for " + what);
    if (std::abs(v) > 3.0e38) fail(SourceLoc{file, t.line}, "number '" + t.s + "' for " + what + " is out of range");
    return v;
  };
  // A count or code: a whole number in [0, 1e6] (converted to int only then).
  auto count = [&](const char* what) -> int {
    double v = num(what);
    if (!(v >= 0 && v <= 1e6 && v == std::floor(v)))
      fail(SourceLoc{file, toks[k - 1].line}, "bad " + std::string(what) + " '" + toks[k - 1].s + "' (a whole number expected)");
    return int(v);
  };
  if (tilt == "INCLUDE") {  // lamp-to-luminaire geometry, N, N angles, N factors: read and ignored
    num("tilt geometry");
    int n = count("tilt angle count");
    for (int i = 0; i < 2 * n; ++i) num("tilt data");
  }
  IesProfile p;
  num("number of lamps");
  p.lumens = float(num("lumens per lamp"));
  const double mult = num("candela multiplier");
  const int nV = count("number of vertical angles");
  const int nH = count("number of horizontal angles");
  const int type = count("photometric type");
  SourceLoc typeLoc{file, toks[k - 1].line};
  num("units type");
  num("width");
  num("length");
  num("height");
  num("ballast factor");
  num("ballast-lamp photometric factor");
  num("input watts");
  if (nV < 1 || nH < 1 || nV > 100000 || nH > 100000)
    fail(typeLoc, "bad IES angle counts " + std::to_string(nV) + " x " + std::to_string(nH));
  if (type != 1) fail(typeLoc, "only photometric type C (1) is supported, got " + std::to_string(type));
  // Type C: vertical angles 0..180 (from the nadir), horizontal 0..360.
  auto angle = [&](const char* what, double hi) {
    double a = num(what);
    if (!(a >= -1e-3 && a <= hi + 1e-3))
      fail(SourceLoc{file, toks[k - 1].line}, std::string(what) + " " + toks[k - 1].s + " is outside 0.." +
                                                  std::to_string(int(hi)) + " degrees (photometric type C)");
    return float(a);
  };
  for (int i = 0; i < nV; ++i) p.vertical.push_back(angle("vertical angle", 180));
  for (int i = 0; i < nH; ++i) p.horizontal.push_back(angle("horizontal angle", 360));
  for (size_t i = 1; i < p.vertical.size(); ++i)
    if (!(p.vertical[i] > p.vertical[i - 1])) fail(SourceLoc{file, 0}, "IES vertical angles are not ascending");
  for (size_t i = 1; i < p.horizontal.size(); ++i)
    if (!(p.horizontal[i] > p.horizontal[i - 1])) fail(SourceLoc{file, 0}, "IES horizontal angles are not ascending");
  // The candela table must be in the file before it is allocated (nV x nH may be absurd).
  if (toks.size() - k < size_t(nV) * size_t(nH))
    fail(SourceLoc{file, lineNo}, "IES file ends after " + std::to_string(toks.size() - k) + " of its " +
                                      std::to_string(size_t(nV) * size_t(nH)) + " candela values (" + std::to_string(nV) +
                                      " x " + std::to_string(nH) + " angles)");
  p.values.resize(size_t(nV) * nH);
  for (auto& v : p.values) {
    const double c = std::max(0.0, num("candela value") * mult);
    if (!(c <= 3.0e38))
      fail(SourceLoc{file, toks[k - 1].line}, "candela value " + toks[k - 1].s + " x multiplier " + std::to_string(mult) +
                                                  " is out of range");
    v = float(c);
  }
  p.maxCandela = *std::max_element(p.values.begin(), p.values.end());
  if (!(p.maxCandela > 0)) fail(SourceLoc{file, 0}, "IES candela values are all zero");
  for (auto& v : p.values) v /= p.maxCandela;
  return p;
}

float IesProfile::eval(float theta, float phi) const {
  if (vertical.empty()) return 0;
  if (theta < vertical.front() - 1e-4f || theta > vertical.back() + 1e-4f) return 0;
  const int nV = int(vertical.size());
  int iv;
  float tv;
  locate(vertical, theta, iv, tv);
  auto column = [&](int h) {
    const float* c = &values[size_t(h) * nV];
    return nV == 1 ? c[0] : c[iv] * (1 - tv) + c[iv + 1] * tv;
  };
  if (horizontal.size() == 1) return column(0);
  phi = std::fmod(phi, 360.0f);
  if (phi < 0) phi += 360.0f;
  const float last = horizontal.back(), first = horizontal.front();
  if (first == 0 && std::abs(last - 90) < 1e-3f) {  // quadrant symmetry
    if (phi > 180) phi = 360 - phi;
    if (phi > 90) phi = 180 - phi;
  } else if (first == 0 && std::abs(last - 180) < 1e-3f) {  // bilateral symmetry about 0-180
    if (phi > 180) phi = 360 - phi;
  }
  int ih;
  float th;
  locate(horizontal, phi, ih, th);
  return column(ih) * (1 - th) + column(ih + 1) * th;
}

float IesProfile::integral() const {
  const int NT = 360, NP = 180;
  double sum = 0;
  for (int i = 0; i < NT; ++i) {
    float th = (i + 0.5f) * 180.0f / NT;
    double w = std::sin(th * kPi / 180) * (kPi / NT) * (2 * kPi / NP);
    for (int j = 0; j < NP; ++j) sum += eval(th, (j + 0.5f) * 360.0f / NP) * w;
  }
  return float(sum);
}

}  // namespace hf
