#include "mesoscan/decoding/photo_linearisation.h"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace mesoscan {

PhotoLinearisation::PhotoLinearisation(const DisplayResponse& response)
    : table_(kSteps + 1) {
  for (int k = 0; k <= kSteps; ++k)
    table_[k] =
        static_cast<float>(response.ValueOfShare(double(k) / kSteps) / 255);
}

void PhotoLinearisation::PixelConstants(uint16_t black, uint16_t white,
                                        float* offset, float* scale) {
  const float range = float(white) - float(black);
  *scale = range > 0 ? kSteps / range : 0.f;
  *offset = black;
}

namespace {

// One sample: the nearest table step, clamped to black .. white.
inline float LineariseSample(const float* table, int steps, uint16_t value,
                             float offset, float scale) {
  float t = (value - offset) * scale;
  t = t < 0.f ? 0.f : (t > float(steps) ? float(steps) : t);
  return table[static_cast<int>(t + 0.5f)];
}

// The row loop without vector table loads.
void LineariseRowScalar(const float* __restrict table, int steps,
                        const uint16_t* __restrict row,
                        const float* __restrict offset,
                        const float* __restrict scale, int n,
                        float* __restrict out) {
  for (int x = 0; x < n; ++x)
    out[x] = LineariseSample(table, steps, row[x], offset[x], scale[x]);
}

#if defined(__x86_64__)
// The same, 8 samples at a time with an AVX2 gather of the table; the lanes
// compute exactly what LineariseSample does.
__attribute__((target("avx2"))) void LineariseRowAvx2(
    const float* __restrict table, int steps, const uint16_t* __restrict row,
    const float* __restrict offset, const float* __restrict scale, int n,
    float* __restrict out) {
  const __m256 zero = _mm256_setzero_ps();
  const __m256 top = _mm256_set1_ps(float(steps));
  const __m256 half = _mm256_set1_ps(0.5f);
  int x = 0;
  for (; x + 8 <= n; x += 8) {
    const __m128i raw =
        _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + x));
    const __m256 v = _mm256_cvtepi32_ps(_mm256_cvtepu16_epi32(raw));
    __m256 t = _mm256_mul_ps(_mm256_sub_ps(v, _mm256_loadu_ps(offset + x)),
                             _mm256_loadu_ps(scale + x));
    t = _mm256_min_ps(_mm256_max_ps(t, zero), top);
    const __m256i k = _mm256_cvttps_epi32(_mm256_add_ps(t, half));
    _mm256_storeu_ps(out + x, _mm256_i32gather_ps(table, k, 4));
  }
  LineariseRowScalar(table, steps, row + x, offset + x, scale + x, n - x,
                     out + x);
}
#endif

void LineariseRowKernel(const float* table, int steps, const uint16_t* row,
                        const float* offset, const float* scale, int n,
                        float* out) {
#if defined(__x86_64__)
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2) return LineariseRowAvx2(table, steps, row, offset, scale, n, out);
#endif
  LineariseRowScalar(table, steps, row, offset, scale, n, out);
}

}  // namespace

void PhotoLinearisation::RowConstants(const uint16_t* black,
                                      const uint16_t* white, int n,
                                      float* offset, float* scale) {
  for (int x = 0; x < n; ++x)
    PixelConstants(black[x], white[x], &offset[x], &scale[x]);
}

float PhotoLinearisation::Linearise(uint16_t value, float offset,
                                    float scale) const {
  return LineariseSample(table_.data(), kSteps, value, offset, scale);
}

void PhotoLinearisation::LineariseRow(const uint16_t* row, const float* offset,
                                      const float* scale, int n,
                                      float* out) const {
  LineariseRowKernel(table_.data(), kSteps, row, offset, scale, n, out);
}

}  // namespace mesoscan
