#include "mesoscan/acquisition/capture.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "mesoscan/geometry/light_grid.h"
#include "mesoscan/illumination/model_io.h"
#include "mesoscan/illumination/patterns.h"
#include "mesoscan/io/capture_manifest.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"

namespace mesoscan {
namespace fs = std::filesystem;
namespace {

// The frames in capture order: black, white, then the patterns.
struct Frame {
  std::string file;
  int pattern;  // -1: black, -2: white
};

std::vector<Frame> Frames(const Model& model) {
  std::vector<Frame> frames = {{"black.png", -1}, {"white.png", -2}};
  for (int j = 0; j < model.num_patterns(); ++j) {
    char name[32];
    std::snprintf(name, sizeof(name), "pattern_%04d.png", j);
    frames.push_back({name, j});
  }
  return frames;
}

// What the screens show for a frame.
std::vector<Plane<uint8_t>> Shown(const Model& model, const LightGrid* grid,
                                  const Setup& setup, int pattern) {
  if (pattern < 0) return UniformScreenImages(setup, pattern == -1 ? 0 : 255);
  return RenderPatternScreens(model, grid, setup, pattern);
}

}  // namespace

CaptureProgress ReadCaptureProgress(const fs::path& path, const Model& model) {
  CaptureProgress progress;
  if (!fs::exists(path)) return progress;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(ReadTextFile(path));
  } catch (const nlohmann::json::exception&) {
    return progress;  // torn by a crash: start over
  }
  const std::string where = path.string();
  auto bad = [&](const std::string& what) {
    throw InputError(where + ": not a mesoscan progress file (" + what +
                     "); remove it to start the capture over");
  };
  if (!j.is_object()) bad("not a JSON object");
  const auto name = j.find("model");
  const auto patterns = j.find("patterns");
  if (name == j.end() || !name->is_string()) bad("no \"model\" name");
  if (patterns == j.end() || !patterns->is_number_integer())
    bad("no \"patterns\" count");
  if (name->get<std::string>() != model.name ||
      patterns->get<long long>() != model.num_patterns())
    throw InputError(where +
                     ": an unfinished capture of another model is in this "
                     "folder; use another --out or remove it");
  if (const auto done = j.find("done"); done != j.end()) {
    if (!done->is_array()) bad("\"done\" is not a list");
    for (const auto& f : *done) {
      if (!f.is_string()) bad("\"done\" holds a non-name");
      progress.done.push_back(f.get<std::string>());
    }
  }
  if (const auto times = j.find("times"); times != j.end()) {
    if (!times->is_object()) bad("\"times\" is not an object");
    for (const auto& [file, time] : times->items()) {
      if (!time.is_string()) bad("\"times\" holds a non-time");
      progress.times[file] = time.get<std::string>();
    }
  }
  if (const auto e = j.find("exposure"); e != j.end()) {
    if (!e->is_number() || !(e->get<double>() > 0) ||
        !std::isfinite(e->get<double>()))
      bad("\"exposure\" is not a positive number");
    progress.exposure = e->get<double>();
  }
  return progress;
}

void WriteCaptureProgress(const fs::path& path, const Model& model,
                          const CaptureProgress& progress) {
  nlohmann::json j = {{"model", model.name},
                      {"patterns", model.num_patterns()},
                      {"done", progress.done},
                      {"times", progress.times}};
  if (progress.exposure) j["exposure"] = *progress.exposure;
  WriteTextFile(path, j.dump(1) + "\n");
}

void CaptureOptions::Check() const {
  Require(average >= 1 && average <= 64, "--average", "must be 1 to 64");
  Require(settle.count() >= 0, "--settle-ms", "must be >= 0");
  Require(bracket >= 1 && bracket <= 6, "--bracket", "must be 1 to 6");
  Require(retries >= 0 && retries <= 20, "--retries", "must be 0 to 20");
  Require(retry_wait.count() >= 0, "--retry-wait-ms", "must be >= 0");
  Require(bracket_stops > 0 && bracket_stops <= 6, "--bracket-stops",
          "must be in (0, 6]");
  auto_exposure_options.Check();
}

namespace {

std::string Now() {
  const std::time_t t = std::time(nullptr);
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return text;
}

// One frame: `average` photos at each bracketed exposure, averaged, merged.
Plane<uint16_t> TakeFrame(Camera16* camera, const Setup& setup,
                          const CaptureOptions& options, double exposure,
                          const std::string& what) {
  std::vector<Plane<uint16_t>> photos;
  std::vector<double> exposures;
  for (int b = 0; b < options.bracket; ++b) {
    double relative = exposure;
    if (options.bracket > 1) {
      relative = camera->SetExposure(exposure *
                                     std::pow(2.0, -options.bracket_stops * b));
      Require(relative > 0, "--bracket",
              "this camera's exposure cannot be set from here");
    }
    Plane<uint16_t> image = GrabMean(camera, options.average, what);
    RequireCameraSize(setup.camera, image.width(), image.height(),
                      "camera photo " + what);
    photos.push_back(std::move(image));
    exposures.push_back(relative);
  }
  if (options.bracket > 1) camera->SetExposure(exposure);
  return photos.size() == 1 ? std::move(photos[0])
                            : MergeBracket(photos, exposures);
}

}  // namespace

namespace {

// The share of `image`'s pixels at or above kSaturatedLevel.
}  // namespace

std::string FrameProblem(const Plane<uint16_t>& photo,
                         const Plane<uint16_t>& black) {
  if (SaturatedShare(photo) >= 0.99)
    return "every pixel is saturated (a camera glitch or an exposure jump)";
  if (black.empty() || black.width() != photo.width() ||
      black.height() != photo.height())
    return "";
  // Pixels whose black level stands clear of zero (256: 0.4 % of full
  // scale); a lit photo is at least that level there, less its noise.
  long judged = 0, darker = 0;
  for (std::size_t i = 0; i < photo.size(); ++i)
    if (black.data()[i] >= 256) {
      ++judged;
      darker += photo.data()[i] < black.data()[i] / 2;
    }
  if (judged >= 0.01 * photo.size() && darker >= 0.95 * judged)
    return "darker than the black frame (a dropped or black photo)";
  return "";
}

CaptureReport CaptureScan(const fs::path& dir, const Model& model,
                          const Setup& setup, Display* display,
                          Camera16* camera, const CaptureOptions& options,
                          std::FILE* progress) {
  options.Check();
  model.Check();
  setup.Check();
  Require(model.type != ModelType::kSingle, "capture",
          "SINGLE models (one photo per light) are not captured this way; use "
          "a coded or PHASESHIFT model");
  EnsureDirectory(dir);
  RemoveStaleTemporaries(dir);
  const fs::path progress_path = dir / "progress.json";
  CaptureProgress state = ReadCaptureProgress(progress_path, model);
  WriteSetup(dir / "setup.json", setup);
  WriteModel(dir / "model.xml", model);
  const std::optional<LightGrid> grid = LightGridOf(model, setup);
  const std::vector<Frame> frames = Frames(model);
  CaptureReport report;
  auto stop_requested = [&] {
    return (options.stop && options.stop->load()) || display->StopRequested();
  };
  // A resumed capture keeps the exposure its first photos were taken at.
  if (state.exposure) {
    report.exposure = *state.exposure;
    if (report.exposure != 1) camera->SetExposure(report.exposure);
  } else if (options.auto_exposure) {
    const AutoExposureResult ae =
        AutoExpose(display, UniformScreenImages(setup, 255), camera,
                   options.auto_exposure_options);
    report.exposure = ae.relative;
    if (progress)
      std::fprintf(progress,
                   "auto exposure: %.4gx the camera's setting, highlights at "
                   "%.0f %% after %d photos%s\n",
                   ae.relative, 100 * ae.level, ae.steps,
                   ae.converged ? "" : " (not converged: check the light)");
  }
  state.exposure = report.exposure;
  // The black frame, once taken (or read back on resume), judges the rest.
  Plane<uint16_t> black;
  const auto started = std::chrono::steady_clock::now();
  // The pace so far, after `taken` frames taken now.
  auto seconds_per_frame = [&](int taken) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                         started)
               .count() /
           taken;
  };
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const Frame& frame = frames[f];
    const bool done = std::find(state.done.begin(), state.done.end(),
                                frame.file) != state.done.end() &&
                      fs::exists(dir / frame.file);
    if (done) {
      ++report.resumed;
      if (frame.pattern == -1) black = ReadIntensity(dir / frame.file);
      continue;
    }
    if (stop_requested())
      throw InputError("capture: stopped after " +
                       std::to_string(report.resumed + report.taken) + " of " +
                       std::to_string(frames.size()) +
                       " frames; run the same command again to resume");
    try {
      const std::vector<Plane<uint8_t>> shown =
          Shown(model, grid ? &*grid : nullptr, setup, frame.pattern);
      Plane<uint16_t> image;
      for (int attempt = 0;; ++attempt) {
        display->Show(shown);  // a lost display is not retried
        if (options.settle.count() > 0)
          std::this_thread::sleep_for(options.settle);
        std::string problem;
        try {
          image =
              TakeFrame(camera, setup, options, report.exposure, frame.file);
          problem = FrameProblem(image, black);
        } catch (const InputError& e) {
          problem = e.what();
        }
        if (problem.empty()) break;
        if (attempt == options.retries)
          throw InputError(frame.file + ": " + problem + " (" +
                           std::to_string(attempt + 1) + " tries)");
        ++report.retaken;
        if (progress)
          std::fprintf(progress, "retaking %s: %s\n", frame.file.c_str(),
                       problem.c_str());
        if (options.retry_wait.count() > 0)
          std::this_thread::sleep_for(options.retry_wait);
      }
      if (frame.pattern == -2) report.saturated = SaturatedShare(image);
      WriteGray16(dir / frame.file, image);
      state.done.push_back(frame.file);
      state.times[frame.file] = Now();
      WriteCaptureProgress(progress_path, model, state);
      if (options.on_frame) {
        const double per = seconds_per_frame(report.taken + 1);
        options.on_frame(
            CaptureStep{static_cast<int>(f), static_cast<int>(frames.size()),
                        frame.file, &image, per * (frames.size() - f - 1)});
      }
      if (frame.pattern == -1) black = std::move(image);
    } catch (
        const InputError& e) {  // camera, display or disk: say what is kept
      throw InputError(std::string(e.what()) + " (" +
                       std::to_string(report.resumed + report.taken) +
                       " frames kept; run the same command again to resume)");
    }
    ++report.taken;
    if (progress) {
      const double per = seconds_per_frame(report.taken);
      const double left = per * (frames.size() - f - 1);
      const std::size_t done_width = (f + 1) * 20 / frames.size();
      const std::string bar =
          std::string(done_width, '#') + std::string(20 - done_width, '.');
      std::fprintf(
          progress, "[%s] %3zu/%zu %-18s %5.1f s per frame, %4.0f s left\n",
          bar.c_str(), f + 1, frames.size(), frame.file.c_str(), per, left);
      std::fflush(progress);
    }
  }
  if (progress && report.saturated > 0.001)
    std::fprintf(progress,
                 "warning: %.2f %% of the white frame's pixels are saturated; "
                 "lower the exposure, use --auto-exposure or --bracket\n",
                 100 * report.saturated);
  WriteTextFile(dir / "camera.json",
                nlohmann::json{{"camera", camera->Describe()},
                               {"display", display->Describe()},
                               {"average", options.average},
                               {"settle_ms", options.settle.count()},
                               {"exposure", report.exposure},
                               {"bracket", options.bracket},
                               {"bracket_stops", options.bracket_stops},
                               {"times", state.times}}
                        .dump(2) +
                    "\n");
  CaptureManifest manifest;
  manifest.model = dir / "model.xml";
  manifest.setup = dir / "setup.json";
  manifest.black = dir / "black.png";
  manifest.white = dir / "white.png";
  for (std::size_t f = 2; f < frames.size(); ++f)
    manifest.images.push_back(dir / frames[f].file);
  WriteCaptureManifest(dir, manifest);
  return report;
}

}  // namespace mesoscan
