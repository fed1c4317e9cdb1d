// Colour science: CIE tables look-up, XYZ <-> linear sRGB, CIELAB / ΔE76, the sRGB transfer
// function, and RGB -> spectrum upsampling with the embedded sigmoid-polynomial table
// (docs/math.md §9; the table is fitted at build time by tools/rgb2spec_opt.cpp, format documented there
// and in hydra_core/spectra/rgb2spec_table.S).
#include "hydra_core/spectra/color.h"

#include <cstdint>
#include <cstring>

#include "hydra_core/base/error.h"

// The table file, embedded by rgb2spec_table.S.
extern "C" const unsigned char hf_rgb2spec_table[];
extern "C" const uint64_t hf_rgb2spec_table_size;

namespace hf {

namespace {

// Linear interpolation in a 1 nm table starting at kLambdaMin; 0 outside 360..830.
inline float lerpTable(const float* t, float lambda) {
  float x = lambda - kLambdaMin;
  if (!(x >= 0.0f) || x > float(kCieCount - 1)) return 0.0f;
  int i = int(x);
  if (i >= kCieCount - 1) return t[kCieCount - 1];
  float f = x - float(i);
  return t[i] + f * (t[i + 1] - t[i]);
}

// ∫ D65 ȳ dλ with the spectrumToXYZ weights (1 nm, trapezoid ends); about 10567.08.
double d65YIntegral() {
  static const double v = [] {
    const float* D = cieD65();
    const float* Y = cieY();
    double s = 0;
    for (int i = 0; i < kCieCount; ++i) s += ((i == 0 || i == kCieCount - 1) ? 0.5 : 1.0) * double(D[i]) * Y[i];
    return s;
  }();
  return v;
}

// Embedded table: header {char magic[4] = "HFS2"; uint32 version = 1; uint32 res; uint32 0},
// float scale[res] (the z nodes), float coeffs[3][res (z)][res (y)][res (x)][3] (c0, c1, c2 in nm).
struct Table {
  int res = 0;
  const float* scale = nullptr;
  const float* data = nullptr;
};

const Table& table() {
  static const Table t = [] {
    Table t;
    const unsigned char* p = hf_rgb2spec_table;
    uint64_t size = hf_rgb2spec_table_size;
    if (size < 16 || std::memcmp(p, "HFS2", 4) != 0) fail("embedded rgb2spec table: bad header");
    uint32_t version, res;
    std::memcpy(&version, p + 4, 4);
    std::memcpy(&res, p + 8, 4);
    if (version != 1 || res < 2 || res > 1024) fail("embedded rgb2spec table: bad version or resolution");
    uint64_t need = 16 + 4ull * res + 4ull * 3 * res * res * res * 3;
    if (size != need) fail("embedded rgb2spec table: size mismatch");
    // The .S aligns the blob to 16 bytes, so the float arrays are aligned.
    t.res = int(res);
    t.scale = reinterpret_cast<const float*>(p + 16);
    t.data = t.scale + res;
    return t;
  }();
  return t;
}

// Largest index i with scale[i] <= z, limited to [0, res-2].
int findInterval(const float* s, int n, float z) {
  int lo = 0, hi = n - 2;
  while (lo < hi) {
    int mid = (lo + hi + 1) / 2;
    if (s[mid] <= z)
      lo = mid;
    else
      hi = mid - 1;
  }
  return lo;
}

constexpr float kGreyClamp = 1.0e6f;  // |c2| for v = 0 or 1: S(±1e6) is exactly 0 or 1 in float

}  // namespace

Vec3 cieXYZ(float lambda) { return {lerpTable(cieX(), lambda), lerpTable(cieY(), lambda), lerpTable(cieZ(), lambda)}; }
float d65(float lambda) { return lerpTable(cieD65(), lambda); }

// IEC 61966-2-1 matrices (D65 white; docs/math.md (4.6)). With the embedded 1 nm tables, XYZ(D65)/Y = (0.950470,
// 1, 1.088827) maps to (1, 1, 1) within 3e-6.
Vec3 xyzToLinearSRGB(const Vec3& c) {
  return {3.2404542f * c.x - 1.5371385f * c.y - 0.4985314f * c.z,
          -0.9692660f * c.x + 1.8760108f * c.y + 0.0415560f * c.z,
          0.0556434f * c.x - 0.2040259f * c.y + 1.0572252f * c.z};
}
Vec3 linearSRGBToXYZ(const Vec3& c) {
  return {0.4124564f * c.x + 0.3575761f * c.y + 0.1804375f * c.z,
          0.2126729f * c.x + 0.7151522f * c.y + 0.0721750f * c.z,
          0.0193339f * c.x + 0.1191920f * c.y + 0.9503041f * c.z};
}

Vec3 xyzToLab(const Vec3& xyz) {
  constexpr double d = 6.0 / 29.0;
  auto f = [](double t) { return t > d * d * d ? std::cbrt(t) : t / (3 * d * d) + 4.0 / 29.0; };
  double fx = f(xyz.x / 0.95047), fy = f(xyz.y / 1.0), fz = f(xyz.z / 1.08883);
  return {float(116 * fy - 16), float(500 * (fx - fy)), float(200 * (fy - fz))};
}

float deltaE76(const Vec3& a, const Vec3& b) { return length(a - b); }

float srgbEncode(float v) {
  if (!(v > 0.0f)) return 0.0f;
  return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}
float srgbDecode(float v) {
  if (!(v > 0.0f)) return 0.0f;
  return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

// S(x) = ½ + x / (2√(1+x²)) (docs/math.md (9.1)), written so that |x| → ∞ gives exactly 0 or 1 without overflow.
float SigmoidPoly::eval(float lambda) const {
  float x = (c0 * lambda + c1) * lambda + c2;
  if (std::isinf(x)) return x > 0 ? 1.0f : 0.0f;
  if (std::isnan(x)) return 0.0f;
  if (std::fabs(x) > 1.0e6f) return x > 0 ? 1.0f : 0.0f;
  return 0.5f + 0.5f * x / std::sqrt(1.0f + x * x);
}

float RGBSpectrum::eval(float lambda) const {
  float v = scale * poly.eval(lambda);
  if (usage == RGBUsage::Illuminant) {
    static const float k = float(double(kCieYIntegral) / d65YIntegral());
    v *= d65(lambda) * k;
  }
  return v;
}

SigmoidPoly rgbToSigmoid(const Vec3& rgbIn) {
  Vec3 rgb(clampv(rgbIn.x, 0.0f, 1.0f), clampv(rgbIn.y, 0.0f, 1.0f), clampv(rgbIn.z, 0.0f, 1.0f));
  for (int c = 0; c < 3; ++c)
    if (std::isnan(rgb[c])) rgb[c] = 0.0f;
  SigmoidPoly p;
  // Exact grey: docs/math.md (9.7); otherwise the table look-up (9.6).
  if (rgb.x == rgb.y && rgb.y == rgb.z) {  // exact grey: constant spectrum S(c2) = v
    float v = rgb.x;
    if (v <= 0.0f)
      p.c2 = -kGreyClamp;
    else if (v >= 1.0f)
      p.c2 = kGreyClamp;
    else
      p.c2 = clampv(float((double(v) - 0.5) / std::sqrt(double(v) * (1.0 - double(v)))), -kGreyClamp, kGreyClamp);
    return p;
  }
  const Table& t = table();
  const int res = t.res;
  int l = 0;
  if (rgb[1] > rgb[l]) l = 1;
  if (rgb[2] > rgb[l]) l = 2;
  float z = rgb[l];
  float sc = float(res - 1) / z;
  float x = rgb[(l + 1) % 3] * sc, y = rgb[(l + 2) % 3] * sc;
  int xi = std::min(int(x), res - 2), yi = std::min(int(y), res - 2);
  int zi = findInterval(t.scale, res, z);
  float fx = x - float(xi), fy = y - float(yi);
  float fz = (z - t.scale[zi]) / (t.scale[zi + 1] - t.scale[zi]);
  fz = clampv(fz, 0.0f, 1.0f);
  auto at = [&](int zz, int yy, int xx) {
    return t.data + ((((size_t(l) * res + zz) * res + yy) * res + xx) * 3);
  };
  float c[3];
  for (int i = 0; i < 3; ++i) {
    auto lx = [&](int zz, int yy) { return lerp(fx, at(zz, yy, xi)[i], at(zz, yy, xi + 1)[i]); };
    auto ly = [&](int zz) { return lerp(fy, lx(zz, yi), lx(zz, yi + 1)); };
    c[i] = lerp(fz, ly(zi), ly(zi + 1));
  }
  p.c0 = c[0];
  p.c1 = c[1];
  p.c2 = c[2];
  return p;
}

SigmoidTableView sigmoidTable() {
  const Table& t = table();
  return {t.res, t.scale, t.data};
}

// docs/math.md (9.8). Albedo: clamp to [0, 1]. Unbounded / Illuminant: negative components are clamped to 0, then
// m = max(rgb), scale = 2m and the polynomial fits rgb / scale (whose largest component is ½).
// Black gives scale 0 (and c2 = -1e6), i.e. exactly zero.
RGBSpectrum rgbToSpectrum(const Vec3& rgb, RGBUsage usage) {
  RGBSpectrum s;
  s.usage = usage;
  if (usage == RGBUsage::Albedo) {
    s.scale = 1.0f;
    s.poly = rgbToSigmoid(rgb);
    return s;
  }
  Vec3 c(std::max(0.0f, rgb.x), std::max(0.0f, rgb.y), std::max(0.0f, rgb.z));
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(c[i])) c[i] = 0.0f;
  float m = maxComponent(c);
  if (!(m > 0.0f)) {
    s.scale = 0.0f;
    s.poly.c2 = -kGreyClamp;
    return s;
  }
  s.scale = 2.0f * m;
  s.poly = rgbToSigmoid(c / s.scale);
  return s;
}

}  // namespace hf
