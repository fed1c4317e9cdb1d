// Small vector/matrix types used by the renderer core. Float precision; no SIMD intrinsics here.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>

namespace hf {

constexpr float kPi = 3.14159265358979323846f;
constexpr float kInvPi = 1.0f / kPi;

struct Vec2 {
  float x = 0, y = 0;
  Vec2() = default;
  constexpr Vec2(float a, float b) : x(a), y(b) {}
  Vec2 operator+(Vec2 o) const { return {x + o.x, y + o.y}; }
  Vec2 operator-(Vec2 o) const { return {x - o.x, y - o.y}; }
  Vec2 operator*(float s) const { return {x * s, y * s}; }
};

struct Vec3 {
  float x = 0, y = 0, z = 0;
  Vec3() = default;
  constexpr Vec3(float a, float b, float c) : x(a), y(b), z(c) {}
  constexpr explicit Vec3(float a) : x(a), y(a), z(a) {}
  float operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  float& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
  Vec3 operator+(const Vec3& o) const { return {x + o.x, y + o.y, z + o.z}; }
  Vec3 operator-(const Vec3& o) const { return {x - o.x, y - o.y, z - o.z}; }
  Vec3 operator-() const { return {-x, -y, -z}; }
  Vec3 operator*(const Vec3& o) const { return {x * o.x, y * o.y, z * o.z}; }
  Vec3 operator*(float s) const { return {x * s, y * s, z * s}; }
  Vec3 operator/(float s) const { float r = 1.0f / s; return {x * r, y * r, z * r}; }
  Vec3& operator+=(const Vec3& o) { x += o.x; y += o.y; z += o.z; return *this; }
  Vec3& operator*=(float s) { x *= s; y *= s; z *= s; return *this; }
};
inline Vec3 operator*(float s, const Vec3& v) { return v * s; }
inline float dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline float length(const Vec3& v) { return std::sqrt(dot(v, v)); }
inline Vec3 normalize(const Vec3& v) { float l = length(v); return l > 0 ? v / l : v; }
inline float maxComponent(const Vec3& v) { return std::max(v.x, std::max(v.y, v.z)); }

struct Vec4 {
  float x = 0, y = 0, z = 0, w = 0;
};

// Orthonormal frame; local z is the normal.
struct Frame {
  Vec3 s, t, n;
  Frame() = default;
  static Frame fromNormal(const Vec3& n);  // branchless Duff et al. 2017 basis
  static Frame fromNormalTangent(const Vec3& n, const Vec3& tangent);  // Gram-Schmidt on tangent
  Vec3 toLocal(const Vec3& v) const { return {dot(v, s), dot(v, t), dot(v, n)}; }
  Vec3 toWorld(const Vec3& v) const { return s * v.x + t * v.y + n * v.z; }
};

inline Frame Frame::fromNormal(const Vec3& n) {
  Frame f;
  f.n = n;
  float sign = std::copysign(1.0f, n.z);
  float a = -1.0f / (sign + n.z);
  float b = n.x * n.y * a;
  f.s = {1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x};
  f.t = {b, sign + n.y * n.y * a, -n.y};
  return f;
}
inline Frame Frame::fromNormalTangent(const Vec3& n, const Vec3& tangent) {
  Vec3 s = tangent - n * dot(n, tangent);
  float l = length(s);
  if (!(l > 1e-6f)) return fromNormal(n);
  Frame f;
  f.n = n;
  f.s = s / l;
  f.t = cross(n, f.s);
  return f;
}

// 4x4 row-major affine matrix, as in Hydra XML (translation in elements 3, 7, 11).
struct Mat4 {
  float m[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  static Mat4 identity() { return Mat4{}; }
  Vec3 point(const Vec3& p) const {
    return {m[0] * p.x + m[1] * p.y + m[2] * p.z + m[3], m[4] * p.x + m[5] * p.y + m[6] * p.z + m[7],
            m[8] * p.x + m[9] * p.y + m[10] * p.z + m[11]};
  }
  Vec3 vector(const Vec3& v) const {
    return {m[0] * v.x + m[1] * v.y + m[2] * v.z, m[4] * v.x + m[5] * v.y + m[6] * v.z,
            m[8] * v.x + m[9] * v.y + m[10] * v.z};
  }
  // Normals transform with the inverse transpose of the upper 3x3.
  Vec3 normal(const Vec3& n) const;
  Mat4 operator*(const Mat4& o) const;
  float det3() const {
    return m[0] * (m[5] * m[10] - m[6] * m[9]) - m[1] * (m[4] * m[10] - m[6] * m[8]) +
           m[2] * (m[4] * m[9] - m[5] * m[8]);
  }
};

inline Vec3 Mat4::normal(const Vec3& n) const {
  // cofactor matrix of the 3x3 block = det * inverse transpose; normalisation removes det.
  Vec3 r0{m[5] * m[10] - m[6] * m[9], m[6] * m[8] - m[4] * m[10], m[4] * m[9] - m[5] * m[8]};
  Vec3 r1{m[2] * m[9] - m[1] * m[10], m[0] * m[10] - m[2] * m[8], m[1] * m[8] - m[0] * m[9]};
  Vec3 r2{m[1] * m[6] - m[2] * m[5], m[2] * m[4] - m[0] * m[6], m[0] * m[5] - m[1] * m[4]};
  Vec3 out{dot(r0, n), dot(r1, n), dot(r2, n)};  // r0..r2 are the rows of the cofactor matrix
  if (det3() < 0) out = -out;
  return normalize(out);
}
inline Mat4 Mat4::operator*(const Mat4& o) const {
  Mat4 r;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      float s = 0;
      for (int k = 0; k < 4; ++k) s += m[i * 4 + k] * o.m[k * 4 + j];
      r.m[i * 4 + j] = s;
    }
  return r;
}

// Double-precision 4x4 row-major matrix, for composing transform hierarchies (glTF node trees)
// before the result is rounded once to the renderer's float Mat4.
struct Mat4d {
  double m[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};  // row-major
  Mat4d operator*(const Mat4d& o) const {
    Mat4d r;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        double s = 0;
        for (int k = 0; k < 4; ++k) s += m[i * 4 + k] * o.m[k * 4 + j];
        r.m[i * 4 + j] = s;
      }
    return r;
  }
  Mat4 toFloat() const {
    Mat4 f;
    for (int i = 0; i < 16; ++i) f.m[i] = float(m[i]);
    return f;
  }
};

template <class T>
inline T clampv(T v, T lo, T hi) { return std::min(hi, std::max(lo, v)); }
inline float lerp(float t, float a, float b) { return a + t * (b - a); }
inline float safeSqrt(float x) { return std::sqrt(std::max(0.0f, x)); }

}  // namespace hf
