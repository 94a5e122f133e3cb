// Careful float arithmetic for the equation's stiff spots (docs/numerics.md has the
// analysis and the measured errors of each).
#pragma once

#include <cfloat>
#include <cmath>

#include "shadecast/vec3.h"

namespace shadecast {

// 1 - cos(angle) between unit vectors a and b, without cancellation:
// |a - b|^2 = 2 - 2 a.b, so 1 - a.b = |a - b|^2 / 2. Near a = b the subtraction a - b
// is exact-ish (Sterbenz) and the result keeps its relative precision, whereas
// 1 - dot(a, b) is lost below float's epsilon (6e-8). Same idea as pbrt-v4's
// AngleBetween and Filament's 1 - (N.H)^2 = |N x H|^2. A length error d in either
// vector changes the result by a factor (1 + d), not by d absolutely.
inline float one_minus_cos(Vec3 a, Vec3 b) {
  const Vec3 d = a - b;
  return 0.5f * dot(d, d);
}

// (1 - x)^n for x in [0, 1], as exp(n log1p(-x)): exact where x is below float's
// epsilon but n x is not (a highlight with ns = 1e6 lives at x ~ 1e-6). n = 0 gives 1
// for every x < 1 (pow(c, 0) = 1, also for c = 0: documented).
inline float pow_one_minus(float x, float n) {
  if (n == 0) return 1.0f;
  if (!(x < 1)) return 0.0f;
  return std::exp(n * std::log1p(-x));
}

// |v| without overflow or underflow: a light 1e20 away (|v|^2 = 1e40 > FLT_MAX) or
// 1e-25 away (|v|^2 below FLT_MIN) still has its true distance and direction.
inline float robust_length(Vec3 v) {
  const float len2 = dot(v, v);
  if (len2 > 1e-30f && len2 < 1e30f) return std::sqrt(len2);
  const float m = std::fmax(std::fabs(v.x), std::fmax(std::fabs(v.y), std::fabs(v.z)));
  if (!(m > 0) || !std::isfinite(m)) return m;
  const Vec3 s{v.x / m, v.y / m, v.z / m};
  return m * std::sqrt(dot(s, s));
}

// Unit vector along v for any finite v, also where |v|^2 over- or underflows; the
// fallback for v = 0.
inline Vec3 robust_normalize(Vec3 v, Vec3 fallback) {
  const float len2 = dot(v, v);
  if (len2 > 1e-30f && len2 < 1e30f) return (1.0f / std::sqrt(len2)) * v;
  const float m = std::fmax(std::fabs(v.x), std::fmax(std::fabs(v.y), std::fabs(v.z)));
  if (!(m > 0) || !std::isfinite(m)) return fallback;
  const Vec3 s{v.x / m, v.y / m, v.z / m};  // divide: 1/m overflows for denormal m
  return (1.0f / std::sqrt(dot(s, s))) * s;
}

// Kahan-Babuska (Neumaier) compensated summation per RGB channel, as pbrt-v4's
// CompensatedSum: the sum of thousands of lights keeps a relative error of a few ulps
// instead of growing with the count. Deterministic: same order, same bits.
struct CompensatedRgb {
  Rgb sum, carry;

  void add(Rgb v) {
    add1(sum.r, carry.r, v.r);
    add1(sum.g, carry.g, v.g);
    add1(sum.b, carry.b, v.b);
  }
  Rgb value() const { return sum + carry; }

 private:
  static void add1(float& s, float& c, float v) {
    const float t = s + v;
    c += std::fabs(s) >= std::fabs(v) ? (s - t) + v : (v - t) + s;
    s = t;
  }
};

// The last guard before a value is stored: every channel finite and >= 0. Only
// overflowing intermediate products (a light colour near FLT_MAX, say) can produce
// inf or NaN here; they saturate to FLT_MAX, and negative zero or rounding below 0
// becomes 0.
inline float finite_non_negative(float v) {
  if (v >= 0 && v <= FLT_MAX) return v;
  return v < 0 ? 0.0f : FLT_MAX;  // NaN compares false: FLT_MAX
}
inline Rgb finite_non_negative(Rgb c) {
  return {finite_non_negative(c.r), finite_non_negative(c.g), finite_non_negative(c.b)};
}

}  // namespace shadecast
