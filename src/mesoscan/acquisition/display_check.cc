#include "mesoscan/acquisition/display_check.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <thread>

#include "mesoscan/acquisition/exposure.h"
#include "mesoscan/illumination/patterns.h"
#include "mesoscan/io/json_file.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"

namespace mesoscan {
namespace {
using Clock = std::chrono::steady_clock;

Plane<uint16_t> Steady(Display* display, Camera16* camera, const Setup& setup,
                       uint8_t v, std::chrono::milliseconds wait) {
  display->Show(UniformScreenImages(setup, v));
  std::this_thread::sleep_for(wait);
  return camera->Grab();
}

// The pixels whose white and black differ by at least `min_signal`.
std::vector<std::size_t> LitPixels(const Plane<uint16_t>& white,
                                   const Plane<uint16_t>& black,
                                   double min_signal, bool unsaturated) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < white.size(); ++i)
    if (white.data()[i] - black.data()[i] >= min_signal * 65535 &&
        (!unsaturated || white.data()[i] < kSaturatedLevel * 65535))
      out.push_back(i);
  return out;
}

double MeanOver(const Plane<uint16_t>& image,
                const std::vector<std::size_t>& pixels) {
  double sum = 0;
  for (std::size_t i : pixels) sum += image.data()[i];
  return pixels.empty() ? 0 : sum / pixels.size();
}

const char* kNoPixels =
    "no camera pixel sees the screens change; put a mirror (or the sample) "
    "where the camera sees the screens' reflection";

}  // namespace

void DisplayCheckOptions::Check() const {
  Require(levels >= 3 && levels <= 256, "--levels", "must be 3 to 256");
  Require(average >= 1, "--average", "must be >= 1");
  Require(steady.count() >= 0 && timeout.count() > 0, "display check",
          "waits must be positive");
  Require(min_signal > 0 && min_signal < 1, "display check",
          "min_signal must be in (0, 1)");
}

std::chrono::milliseconds MeasureSettle(Display* display, Camera16* camera,
                                        const Setup& setup,
                                        const DisplayCheckOptions& options) {
  options.Check();
  const Plane<uint16_t> white =
      Steady(display, camera, setup, 255, options.steady);
  const Plane<uint16_t> black =
      Steady(display, camera, setup, 0, options.steady);
  const std::vector<std::size_t> lit =
      LitPixels(white, black, options.min_signal, false);
  Require(!lit.empty(), "display check", kNoPixels);
  const double w = MeanOver(white, lit), b = MeanOver(black, lit);
  Clock::duration slowest{0};
  for (const uint8_t to : {uint8_t{255}, uint8_t{0}}) {
    // Black is showing (steady) before the first step, white before the
    // second; each photo's start is when a capture would have exposed.
    display->Show(UniformScreenImages(setup, to));
    const Clock::time_point shown = Clock::now();
    while (true) {
      const Clock::time_point start = Clock::now();
      Require(start - shown < options.timeout, "display check",
              std::string(kNoPixels) + " within " +
                  std::to_string(options.timeout.count()) + " ms");
      const double m = MeanOver(camera->Grab(), lit);
      const double step = (m - b) / (w - b);
      if (to == 255 ? step >= 0.95 : step <= 0.05) {
        slowest = std::max(slowest, start - shown);
        break;
      }
    }
  }
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(slowest * 1.25);
  return ms + std::chrono::milliseconds(1);
}

DisplayProfile MeasureResponse(Display* display, Camera16* camera,
                               const Setup& setup,
                               std::chrono::milliseconds settle,
                               const DisplayCheckOptions& options) {
  options.Check();
  DisplayProfile p;
  std::vector<Plane<uint16_t>> photos;
  for (int k = 0; k < options.levels; ++k) {
    const int v =
        static_cast<int>(std::lround(255.0 * k / (options.levels - 1)));
    p.levels.push_back(v);
    display->Show(UniformScreenImages(setup, static_cast<uint8_t>(v)));
    std::this_thread::sleep_for(settle);
    Plane<uint16_t> mean = GrabMean(camera, options.average, "display check");
    photos.push_back(std::move(mean));
  }
  const std::vector<std::size_t> lit =
      LitPixels(photos.back(), photos.front(), options.min_signal, true);
  Require(!lit.empty(), "display check", kNoPixels);
  p.pixels = static_cast<long>(lit.size());
  const double m0 = MeanOver(photos.front(), lit);
  const double m1 = MeanOver(photos.back(), lit);
  p.black_to_white = m0 / m1;
  double num = 0, den = 0;
  for (std::size_t k = 0; k < photos.size(); ++k) {
    const double r = (MeanOver(photos[k], lit) - m0) / (m1 - m0);
    p.response.push_back(r);
    const double x = p.levels[k] / 255.0;
    if (r > 0.02 && r < 0.98 && x > 0 && x < 1) {  // log-log least squares
      num += std::log(r) * std::log(x);
      den += std::log(x) * std::log(x);
    }
  }
  Require(den > 0, "display check",
          "the response has no level between 2 % and 98 %; is the camera "
          "saturated or the screen off?");
  p.gamma = num / den;
  return p;
}

void WriteDisplayProfile(const std::filesystem::path& path,
                         const DisplayProfile& p) {
  nlohmann::json j = {
      {"levels", p.levels}, {"response", p.response},
      {"gamma", p.gamma},   {"black_to_white", p.black_to_white},
      {"pixels", p.pixels}, {"settle_ms", p.settle_ms}};
  WriteTextFile(path, j.dump(2) + "\n");
}

DisplayProfile ReadDisplayProfile(const std::filesystem::path& path) {
  DisplayProfile p;
  try {
    const nlohmann::json j = ReadJsonFile(path);
    p.levels = j.at("levels").get<std::vector<int>>();
    p.response = j.at("response").get<std::vector<double>>();
    p.gamma = j.at("gamma").get<double>();
    p.black_to_white = j.at("black_to_white").get<double>();
    p.pixels = j.value("pixels", 0L);
    p.settle_ms = j.value("settle_ms", -1);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string() + ": not a display profile (" +
                     std::string(e.what()) + ")");
  }
  Require(p.levels.size() == p.response.size() && p.levels.size() >= 3,
          path.string(), "levels and response differ in length");
  Require(p.gamma > 0.3 && p.gamma < 5, path.string(),
          "gamma " + std::to_string(p.gamma) + " is not a display's");
  return p;
}

}  // namespace mesoscan
