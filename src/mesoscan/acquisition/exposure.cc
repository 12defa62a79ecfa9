#include "mesoscan/acquisition/exposure.h"

#include <algorithm>
#include <cmath>

#include "mesoscan/util/check.h"
#include "mesoscan/util/error.h"

namespace mesoscan {

void AutoExposureOptions::Check() const {
  Require(percentile > 0 && percentile < 1, "auto exposure",
          "percentile must be in (0, 1)");
  Require(0 < low && low < target && target < high && high < 1, "auto exposure",
          "needs 0 < low < target < high < 1");
  Require(max_steps >= 1, "auto exposure", "max_steps must be >= 1");
}

uint16_t Percentile(const Plane<uint16_t>& image, double fraction) {
  std::vector<std::size_t> histogram(65536, 0);
  for (std::size_t i = 0; i < image.size(); ++i) ++histogram[image.data()[i]];
  const std::size_t rank = static_cast<std::size_t>(fraction * image.size());
  std::size_t seen = 0;
  for (int v = 0; v < 65536; ++v) {
    seen += histogram[v];
    if (seen > rank) return static_cast<uint16_t>(v);
  }
  return 65535;
}

AutoExposureResult AutoExpose(Display* display,
                              const std::vector<Plane<uint8_t>>& white,
                              Camera16* camera,
                              const AutoExposureOptions& options) {
  options.Check();
  display->Show(white);
  AutoExposureResult r;
  double want = 1;
  for (r.steps = 1; r.steps <= options.max_steps; ++r.steps) {
    r.relative = camera->SetExposure(want);
    Require(r.relative > 0, "--auto-exposure",
            "this camera's exposure cannot be set from here; set it by hand "
            "so that the white frame's highlights stay below saturation");
    r.level = Percentile(camera->Grab(), options.percentile) / 65535.0;
    if (r.level >= options.low && r.level <= options.high) {
      r.converged = true;
      break;
    }
    // Saturated: the true level is unknown, so step down 4x; otherwise aim
    // at the target (linear sensor), at most 16x per step.
    const double factor =
        r.level >= kSaturatedLevel
            ? 0.25
            : std::clamp(options.target / std::max(r.level, 1e-4), 1.0 / 16,
                         16.0);
    want = r.relative * factor;
  }
  r.steps = std::min(r.steps, options.max_steps);
  return r;
}

Plane<uint16_t> MergeBracket(const std::vector<Plane<uint16_t>>& photos,
                             const std::vector<double>& exposures,
                             uint16_t saturation) {
  MESO_CHECK(!photos.empty() && photos.size() == exposures.size());
  const std::size_t shortest_index =
      std::min_element(exposures.begin(), exposures.end()) - exposures.begin();
  const double shortest = exposures[shortest_index];
  Plane<uint16_t> out(photos[0].width(), photos[0].height());
  for (std::size_t i = 0; i < out.size(); ++i) {
    // Weights proportional to exposure, the maximum-likelihood mean under
    // shot noise: sum_k e_k (v_k / e_k) / sum_k e_k, at the shortest exposure.
    double sum = 0, weight = 0;
    for (std::size_t k = 0; k < photos.size(); ++k) {
      const uint16_t v = photos[k].data()[i];
      if (v >= saturation) continue;
      sum += v;
      weight += exposures[k];
    }
    out.data()[i] =
        weight > 0 ? static_cast<uint16_t>(std::lround(shortest * sum / weight))
                   : photos[shortest_index].data()[i];
  }
  return out;
}

double SaturatedShare(const Plane<uint16_t>& image) {
  long high = 0;
  for (std::size_t i = 0; i < image.size(); ++i)
    high += image.data()[i] >= kSaturatedLevel * 65535;
  return image.size() ? static_cast<double>(high) / image.size() : 0;
}

std::vector<long> LevelHistogram(const Plane<uint16_t>& image, int bins) {
  MESO_CHECK(bins >= 1 && bins <= 65536);
  std::vector<long> counts(bins, 0);
  for (std::size_t i = 0; i < image.size(); ++i)
    ++counts[static_cast<long>(image.data()[i]) * bins / 65536];
  return counts;
}

}  // namespace mesoscan
