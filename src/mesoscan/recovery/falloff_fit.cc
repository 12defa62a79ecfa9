#include "mesoscan/recovery/falloff_fit.h"

#include <algorithm>
#include <cmath>

namespace mesoscan {

double FitCosineExponent(const std::vector<double>& log_cos,
                         const std::vector<double>& log_level,
                         double* explained) {
  const double n = static_cast<double>(log_cos.size());
  if (explained) *explained = 0;
  if (n < 2) return 0;
  double mc = 0, ml = 0;
  for (std::size_t i = 0; i < log_cos.size(); ++i) {
    mc += log_cos[i] / n;
    ml += log_level[i] / n;
  }
  double cov = 0, var = 0, var_level = 0;
  for (std::size_t i = 0; i < log_cos.size(); ++i) {
    cov += (log_cos[i] - mc) * (log_level[i] - ml);
    var += (log_cos[i] - mc) * (log_cos[i] - mc);
    var_level += (log_level[i] - ml) * (log_level[i] - ml);
  }
  if (!(var > 1e-4 * n)) return 0;
  const double k = std::clamp(cov / var, 0.0, 20.0);
  if (explained && var_level > 0)
    *explained = std::min(1.0, k * k * var / var_level);
  return k;
}

int FalloffLatticeStep(int width, int height) {
  const long pixels = static_cast<long>(width) * height;
  return std::max(1, static_cast<int>(std::sqrt(pixels / kFalloffSamples)));
}

}  // namespace mesoscan
