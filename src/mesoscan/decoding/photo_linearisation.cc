#include "mesoscan/decoding/photo_linearisation.h"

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

// One sample: linear between the table's steps, clamped to black .. white.
inline float LineariseSample(const float* table, int steps, uint16_t value,
                             float offset, float scale) {
  float t = (value - offset) * scale;
  t = t < 0.f ? 0.f : (t > float(steps) ? float(steps) : t);
  int k = static_cast<int>(t);
  k = k < steps - 1 ? k : steps - 1;
  const float a = t - k;
  const float lo = table[k], hi = table[k + 1];
  return lo + a * (hi - lo);
}

// The row loop, cloned for AVX2 where the CPU has it (8 lanes of the
// arithmetic around the table loads).
__attribute__((target_clones("avx2", "default"))) void LineariseRowKernel(
    const float* __restrict table, int steps, const uint16_t* __restrict row,
    const float* __restrict offset, const float* __restrict scale, int n,
    float* __restrict out) {
  for (int x = 0; x < n; ++x)
    out[x] = LineariseSample(table, steps, row[x], offset[x], scale[x]);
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
