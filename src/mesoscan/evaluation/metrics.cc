#include "mesoscan/evaluation/metrics.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "mesoscan/recovery/normals.h"
#include "mesoscan/util/check.h"
#include "mesoscan/util/error.h"

namespace mesoscan {
namespace {

void RequireSameSize(const NormalMap& recovered, const NormalMap& truth) {
  Require(recovered.width() == truth.width() &&
              recovered.height() == truth.height(),
          "evaluate",
          "recovered normals are " + std::to_string(recovered.width()) + "x" +
              std::to_string(recovered.height()) + ", ground truth is " +
              std::to_string(truth.width()) + "x" +
              std::to_string(truth.height()));
}

}  // namespace

double AngleBetweenDeg(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  const Eigen::Vector3d u = a.cast<double>(), v = b.cast<double>();
  return std::atan2(u.cross(v).norm(), u.dot(v)) * 180.0 / M_PI;
}

Metrics Evaluate(const NormalMap& recovered, const NormalMap& truth,
                 const Plane<uint8_t>& sees_screen, double wrong_deg) {
  RequireSameSize(recovered, truth);
  const bool have_mask = !sees_screen.empty();
  if (have_mask)
    Require(sees_screen.width() == truth.width() &&
                sees_screen.height() == truth.height(),
            "evaluate", "sees-screen mask has another size than the normals");
  Metrics m;
  m.wrong_deg = wrong_deg;
  m.pixels = static_cast<long>(recovered.size());
  std::vector<double> degrees;
  double distance_sum = 0, on_screen_sum = 0;
  long on_screen_count = 0;
  for (std::size_t i = 0; i < recovered.size(); ++i) {
    const Eigen::Vector3f& r = recovered.data()[i];
    const Eigen::Vector3f& t = truth.data()[i];
    const bool has = HasNormal(r);
    m.recovered += has;
    if (have_mask && sees_screen.data()[i]) {
      ++m.sees_screen;
      m.recovered_on_screen += has;
    }
    if (!has || !HasNormal(t)) continue;
    ++m.scored;
    const double d = (r - t).cast<double>().norm();
    distance_sum += d;
    m.max_distance = std::max(m.max_distance, d);
    const double deg = AngleBetweenDeg(r, t);
    degrees.push_back(deg);
    m.wrong += deg > wrong_deg;
    if (have_mask && sees_screen.data()[i]) {
      on_screen_sum += deg;
      ++on_screen_count;
    } else if (have_mask) {
      ++m.off_screen;
    }
  }
  m.black_percent = m.pixels ? 100.0 * (m.pixels - m.recovered) / m.pixels : 0;
  if (!degrees.empty()) {
    m.mean_distance = distance_sum / degrees.size();
    double sum = 0;
    long within1 = 0, within5 = 0;
    for (double d : degrees) {
      sum += d;
      within1 += d <= 1.0;
      within5 += d <= 5.0;
      m.max_deg = std::max(m.max_deg, d);
    }
    m.mean_deg = sum / degrees.size();
    std::nth_element(degrees.begin(), degrees.begin() + degrees.size() / 2,
                     degrees.end());
    m.median_deg = degrees[degrees.size() / 2];
    m.within_1deg_percent = 100.0 * within1 / degrees.size();
    m.within_5deg_percent = 100.0 * within5 / degrees.size();
  }
  m.mean_deg_on_screen = on_screen_count ? on_screen_sum / on_screen_count : 0;
  m.coverage_percent =
      m.sees_screen ? 100.0 * m.recovered_on_screen / m.sees_screen : 0;
  return m;
}

NormalMap LightGridFloor(const Setup& setup, const LightGrid& grid,
                         const NormalMap& truth) {
  const SurfacePoints points(setup);
  MESO_CHECK(points.width() == truth.width() &&
             points.height() == truth.height());
  Plane<int32_t> light(truth.width(), truth.height(), -1);
  for (int y = 0; y < truth.height(); ++y)
    for (int x = 0; x < truth.width(); ++x) {
      const Eigen::Vector3f& n = truth(x, y);
      const Eigen::Vector3f p = points(x, y);
      if (!HasNormal(n) || !p.allFinite()) continue;
      const Eigen::Vector3d nd = n.cast<double>(),
                            v = -p.cast<double>().normalized();
      const auto hit =
          setup.TraceToScreens(p.cast<double>(), 2 * nd.dot(v) * nd - v);
      if (hit)
        light(x, y) = grid.LightAtPixel(hit->screen, static_cast<int>(hit->sx),
                                        static_cast<int>(hit->sy));
    }
  return NormalsFromLights(grid, points, light.View());
}

std::string MetricsHeader() {
  return "| | black px % | avg dist (6.1) | max dist | mean deg | median deg | "
         "max deg | "
         "<=1 deg % | <=5 deg % | coverage % | wrong (>5 deg) |\n"
         "|---|---|---|---|---|---|---|---|---|---|---|\n";
}

std::string MetricsRow(const std::string& label, const Metrics& m) {
  char row[512];
  std::snprintf(row, sizeof(row),
                "| %s | %.2f | %.4f | %.4f | %.3f | %.3f | %.2f | %.1f | %.1f "
                "| %.1f | %ld |\n",
                label.c_str(), m.black_percent, m.mean_distance, m.max_distance,
                m.mean_deg, m.median_deg, m.max_deg, m.within_1deg_percent,
                m.within_5deg_percent, m.coverage_percent, m.wrong);
  return row;
}

std::vector<ConfidenceBin> ErrorsByConfidence(
    const NormalMap& recovered, const NormalMap& truth,
    const Plane<uint8_t>& confidence, const std::vector<int>& thresholds) {
  RequireSameSize(recovered, truth);
  Require(confidence.width() == truth.width() &&
              confidence.height() == truth.height(),
          "evaluate",
          "the confidence is " + std::to_string(confidence.width()) + "x" +
              std::to_string(confidence.height()) + ", the normals " +
              std::to_string(truth.width()) + "x" +
              std::to_string(truth.height()));
  std::vector<ConfidenceBin> bins(thresholds.size());
  std::vector<long> within(thresholds.size(), 0);
  std::vector<double> sums(thresholds.size(), 0), stated(thresholds.size(), 0);
  for (std::size_t b = 0; b < thresholds.size(); ++b)
    bins[b].threshold = thresholds[b];
  for (std::size_t i = 0; i < recovered.size(); ++i) {
    const Eigen::Vector3f& r = recovered.data()[i];
    const Eigen::Vector3f& t = truth.data()[i];
    if (!HasNormal(r) || !HasNormal(t)) continue;
    const double deg = AngleBetweenDeg(r, t);
    for (std::size_t b = 0; b < bins.size(); ++b)
      if (confidence.data()[i] >= bins[b].threshold) {
        ++bins[b].pixels;
        within[b] += deg <= 1.0;
        sums[b] += deg;
        stated[b] += confidence.data()[i] / 255.0;
      }
  }
  for (std::size_t b = 0; b < bins.size(); ++b) {
    const double n = static_cast<double>(bins[b].pixels);
    bins[b].within_1deg_percent = n > 0 ? 100.0 * within[b] / n : NAN;
    bins[b].stated_percent = n > 0 ? 100.0 * stated[b] / n : NAN;
    bins[b].mean_deg = n > 0 ? sums[b] / n : NAN;
  }
  return bins;
}

std::string ConfidenceTable(const std::vector<ConfidenceBin>& bins) {
  std::string out =
      "| confidence at least | pixels | mean confidence | within 1 deg | "
      "mean error |\n"
      "|---|---|---|---|---|\n";
  char row[160];
  for (const ConfidenceBin& b : bins) {
    std::snprintf(row, sizeof(row),
                  "| %d | %ld | %.1f %% | %.1f %% | %.3f deg |\n", b.threshold,
                  b.pixels, b.stated_percent, b.within_1deg_percent,
                  b.mean_deg);
    out += row;
  }
  return out;
}

}  // namespace mesoscan
