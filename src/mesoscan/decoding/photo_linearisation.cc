#include "mesoscan/decoding/photo_linearisation.h"

#include <algorithm>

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

float PhotoLinearisation::Linearise(uint16_t value, float offset,
                                    float scale) const {
  const float t = std::clamp((value - offset) * scale, 0.f, float(kSteps));
  const int k = std::min(static_cast<int>(t), kSteps - 1);
  const float a = t - k;
  return table_[k] + a * (table_[k + 1] - table_[k]);
}

namespace {

// The row loop, cloned for AVX2 where the CPU has it (8 lanes of the
// arithmetic around the table loads).
__attribute__((target_clones("avx2", "default"))) void LineariseRowKernel(
    const float* __restrict table, int steps, const uint16_t* __restrict row,
    const float* __restrict offset, const float* __restrict scale, int n,
    float* __restrict out) {
  for (int x = 0; x < n; ++x) {
    float t = (row[x] - offset[x]) * scale[x];
    t = t < 0.f ? 0.f : (t > float(steps) ? float(steps) : t);
    int k = static_cast<int>(t);
    k = k < steps - 1 ? k : steps - 1;
    const float a = t - k;
    const float lo = table[k], hi = table[k + 1];
    out[x] = lo + a * (hi - lo);
  }
}

}  // namespace

void PhotoLinearisation::LineariseRow(const uint16_t* row, const float* offset,
                                      const float* scale, int n,
                                      float* out) const {
  LineariseRowKernel(table_.data(), kSteps, row, offset, scale, n, out);
}

}  // namespace mesoscan
