// Branch-free float atan2, log and exp for row loops that must vectorise
// (libm's calls do not): each within a few float ulps of the exact value
// over the range the decoders use (util/fast_math_test.cc measures it).
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

namespace mesoscan {

// atan2 to within 6e-7 radian (a degree-13 odd minimax polynomial on [0, 1]
// with octant folding).
inline float FastAtan2(float y, float x) {
  const float ax = std::abs(x), ay = std::abs(y);
  const float hi = std::max(ax, ay), lo = std::min(ax, ay);
  const float a = lo / std::max(hi, 1e-30f);  // 0 / tiny: 0
  const float q = a * a;
  float t = 6.811776485e-03f;
  t = t * q - 3.360417548e-02f;
  t = t * q + 7.962363082e-02f;
  t = t * q - 1.323334076e-01f;
  t = t * q + 1.980781565e-01f;
  t = t * q - 3.331736816e-01f;
  t = t * q + 9.999961117e-01f;
  t *= a;
  t = ay > ax ? static_cast<float>(M_PI / 2) - t : t;
  t = x < 0 ? static_cast<float>(M_PI) - t : t;
  return y < 0 ? -t : t;
}

// Natural log of a positive normal float, relative error below 3e-7 (the
// mantissa folded into [sqrt(1/2), sqrt(2)) and the atanh series to s^9).
// Zero, denormals, infinities and NaN are not handled.
inline float FastLog(float v) {
  const int32_t bits = std::bit_cast<int32_t>(v);
  // Exponent and mantissa with the mantissa in [0.75, 1.5): subtracting the
  // bits of 0.75 moves mantissas from 1.5 up into the next exponent.
  const int32_t shifted = bits - 0x3f400000;
  const int32_t e = shifted >> 23;
  const float m = std::bit_cast<float>(bits - (e << 23));
  const float s = (m - 1) / (m + 1);
  const float s2 = s * s;
  float t = 1.f / 9;
  t = t * s2 + 1.f / 7;
  t = t * s2 + 1.f / 5;
  t = t * s2 + 1.f / 3;
  t = t * s2 + 1;
  return 2 * s * t + static_cast<float>(e) * 0.69314718056f;
}

// e^v for v in [-87, 88], relative error below 3e-7 (2^k times a degree-7
// Taylor polynomial on |r| <= ln 2 / 2); clamped outside that range.
inline float FastExp(float v) {
  v = std::min(88.f, std::max(-87.f, v));
  const float k_real = v * 1.44269504089f;
  const int32_t k = static_cast<int32_t>(k_real + (k_real >= 0 ? 0.5f : -0.5f));
  const float kf = static_cast<float>(k);
  const float r = (v - kf * 0.693145751953125f) - kf * 1.428606765330187e-06f;
  float t = 1.f / 5040;
  t = t * r + 1.f / 720;
  t = t * r + 1.f / 120;
  t = t * r + 1.f / 24;
  t = t * r + 1.f / 6;
  t = t * r + 0.5f;
  t = t * r + 1;
  t = t * r + 1;
  return t * std::bit_cast<float>((k + 127) << 23);
}

}  // namespace mesoscan
