// The library's Options structs as Python classes: same field names, same
// defaults (a default-constructed struct), check() calling Check(). The
// pure-Python layer turns keyword arguments into these (mesoscan/__init__.py).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <chrono>
#include <optional>

#include "mesoscan/acquisition/capture.h"
#include "mesoscan/acquisition/rig.h"
#include "mesoscan/calibration/camera_calibration.h"
#include "mesoscan/geometry/default_setups.h"
#include "mesoscan/interop/sofast_import.h"
#include "mesoscan/python/bindings.h"
#include "mesoscan/recovery/capture_recovery.h"
#include "mesoscan/simulation/simulated_capture.h"
#include "mesoscan/surface/integrate.h"
#include "mesoscan/surface/relight.h"
#include "mesoscan/util/error.h"

namespace mesoscan::python {
namespace py = pybind11;

namespace {

// A class for Options struct O, constructible with its defaults, with
// check() and a repr listing its fields.
template <typename O>
py::class_<O> OptionsClass(py::module_& m, const char* name, const char* doc) {
  py::class_<O> c(m, name, doc);
  c.def(py::init<>());
  c.def(
      "check", [](const O& o) { o.Check(); },
      "Raises InputError for a value out of range.");
  return c;
}

// A millisecond duration field as a number of ms.
template <typename O>
void Milliseconds(py::class_<O>& c, const char* name,
                  std::chrono::milliseconds O::*field) {
  c.def_property(
      name, [field](const O& o) { return (o.*field).count(); },
      [field](O& o, long ms) { o.*field = std::chrono::milliseconds(ms); });
}

}  // namespace

void BindOptions(py::module_& m) {
#define FIELD(c, O, f) c.def_readwrite(#f, &O::f)

  auto threshold = OptionsClass<ThresholdOptions>(
      m, "ThresholdOptions", "Thresholds of single and decode (thesis 5.8).");
  FIELD(threshold, ThresholdOptions, threshold);
  FIELD(threshold, ThresholdOptions, range);

  auto codify = OptionsClass<CodifyOptions>(
      m, "CodifyOptions", "One-pass pixel codification (thesis 5.9).");
  codify.def_property(
      "rule",
      [](const CodifyOptions& o) {
        return o.rule == CodifyOptions::Rule::kThesis ? "thesis" : "half";
      },
      [](CodifyOptions& o, const std::string& rule) {
        Require(rule == "half" || rule == "thesis", "rule",
                "'" + rule + "': use half or thesis");
        o.rule = rule == "thesis" ? CodifyOptions::Rule::kThesis
                                  : CodifyOptions::Rule::kHalfOfAllOn;
      },
      "'half' (default) or 'thesis'");
  FIELD(codify, CodifyOptions, threshold);
  FIELD(codify, CodifyOptions, range);
  FIELD(codify, CodifyOptions, min_bit_contrast);
  FIELD(codify, CodifyOptions, ambiguous_contrast);
  FIELD(codify, CodifyOptions, max_ambiguous_bits);
  FIELD(codify, CodifyOptions, min_strong_share);
  FIELD(codify, CodifyOptions, strong_contrast);
  FIELD(codify, CodifyOptions, max_candidate_spread);

  auto phase = OptionsClass<PhaseDecodeOptions>(
      m, "PhaseDecodeOptions", "Phase-shift decoding to screen positions.");
  FIELD(phase, PhaseDecodeOptions, min_white);
  FIELD(phase, PhaseDecodeOptions, min_modulation);
  FIELD(phase, PhaseDecodeOptions, noise_factor);
  FIELD(phase, PhaseDecodeOptions, min_coarse_contrast);
  FIELD(phase, PhaseDecodeOptions, trusted_modulation);
  FIELD(phase, PhaseDecodeOptions, max_disagreement);
  FIELD(phase, PhaseDecodeOptions, search_disagreement);
  FIELD(phase, PhaseDecodeOptions, lobe_tolerance);
  FIELD(phase, PhaseDecodeOptions, lobe_mixtures);
  FIELD(phase, PhaseDecodeOptions, edge_margin);
  FIELD(phase, PhaseDecodeOptions, edge_white_ratio);
  FIELD(phase, PhaseDecodeOptions, edge_window);
  FIELD(phase, PhaseDecodeOptions, min_white_share);
  FIELD(phase, PhaseDecodeOptions, white_reference_quantile);
  FIELD(phase, PhaseDecodeOptions, linearise);

  auto lobe = OptionsClass<LobeCorrectionOptions>(
      m, "LobeCorrectionOptions", "Glossy lobes' mirror points (phase).");
  FIELD(lobe, LobeCorrectionOptions, min_blur);
  FIELD(lobe, LobeCorrectionOptions, window);
  FIELD(lobe, LobeCorrectionOptions, lobe_samples);
  FIELD(lobe, LobeCorrectionOptions, iterations);
  FIELD(lobe, LobeCorrectionOptions, lcd_falloff);
  FIELD(lobe, LobeCorrectionOptions, min_falloff_share);
  FIELD(lobe, LobeCorrectionOptions, max_residual);
  FIELD(lobe, LobeCorrectionOptions, max_width_error);

  auto neighbours = OptionsClass<NeighbourOptions>(
      m, "NeighbourOptions",
      "Isolated normals of models without a coarse "
      "period.");
  FIELD(neighbours, NeighbourOptions, min_neighbours);
  FIELD(neighbours, NeighbourOptions, max_degrees);

  auto spill =
      OptionsClass<SpillOptions>(m, "SpillOptions", "Glossy-spill rejection.");
  FIELD(spill, SpillOptions, min_lobe_fraction);
  FIELD(spill, SpillOptions, edge_margin);
  FIELD(spill, SpillOptions, min_reference_pixels);
  FIELD(spill, SpillOptions, max_reference_spread);

  auto diffuse = OptionsClass<DiffuseFallbackOptions>(
      m, "DiffuseFallbackOptions", "Photometric stereo where no highlight.");
  FIELD(diffuse, DiffuseFallbackOptions, min_level);
  FIELD(diffuse, DiffuseFallbackOptions, max_misfit);
  FIELD(diffuse, DiffuseFallbackOptions, cell_px);
  FIELD(diffuse, DiffuseFallbackOptions, step);
  FIELD(diffuse, DiffuseFallbackOptions, lcd_falloff);

  auto bilateral = OptionsClass<BilateralOptions>(
      m, "BilateralOptions", "The bilateral filter of the normal map.");
  FIELD(bilateral, BilateralOptions, sigma_spatial);
  FIELD(bilateral, BilateralOptions, sigma_range);
  FIELD(bilateral, BilateralOptions, radius);
  FIELD(bilateral, BilateralOptions, fill_holes);
  FIELD(bilateral, BilateralOptions, min_neighbours);

  auto recover = OptionsClass<RecoverOptions>(
      m, "RecoverOptions", "Everything `mesoscan recover` can be told.");
  recover.def_property(
      "method",
      [](const RecoverOptions& o) { return RecoveryMethodName(o.method); },
      [](RecoverOptions& o, const std::string& s) {
        o.method = ParseRecoveryMethod(s);
      },
      "auto, single, decode, codify or phase");
  recover.def_property(
      "mask", [](const RecoverOptions& o) { return MaskModeName(o.mask); },
      [](RecoverOptions& o, const std::string& s) {
        o.mask = ParseMaskMode(s);
      },
      "lit, largest or all");
  FIELD(recover, RecoverOptions, threshold);
  FIELD(recover, RecoverOptions, codify);
  FIELD(recover, RecoverOptions, phase);
  FIELD(recover, RecoverOptions, correct_lobes);
  FIELD(recover, RecoverOptions, lobe);
  FIELD(recover, RecoverOptions, neighbours);
  FIELD(recover, RecoverOptions, subtract_black);
  FIELD(recover, RecoverOptions, spill);
  FIELD(recover, RecoverOptions, refine_height);
  FIELD(recover, RecoverOptions, diffuse_fallback);
  FIELD(recover, RecoverOptions, diffuse);
  FIELD(recover, RecoverOptions, filter);
  FIELD(recover, RecoverOptions, bilateral);
  FIELD(recover, RecoverOptions, estimate_errors);
  recover.def_property(
      "mask_image",
      [](const RecoverOptions& o) -> py::object {
        if (o.mask_image.empty()) return py::none();
        return py::cast(o.mask_image);
      },
      [](RecoverOptions& o, const std::optional<std::filesystem::path>& p) {
        o.mask_image = p.value_or(std::filesystem::path());
      },
      "a mask image (nonzero: may get a normal), or None");
  FIELD(recover, RecoverOptions, mask_polygon);

  auto render = OptionsClass<RenderOptions>(m, "RenderOptions",
                                            "The simulator's rendering.");
  FIELD(render, RenderOptions, phong_exponent);
  FIELD(render, RenderOptions, specular);
  FIELD(render, RenderOptions, diffuse_albedo);
  FIELD(render, RenderOptions, ambient);
  FIELD(render, RenderOptions, black_level);
  FIELD(render, RenderOptions, display_gamma);
  FIELD(render, RenderOptions, lcd_falloff);
  FIELD(render, RenderOptions, inverse_distance);
  FIELD(render, RenderOptions, exposure);
  FIELD(render, RenderOptions, noise_sigma);
  FIELD(render, RenderOptions, bit_depth);
  FIELD(render, RenderOptions, seed);
  FIELD(render, RenderOptions, cutoff);
  FIELD(render, RenderOptions, diffuse_step);
  FIELD(render, RenderOptions, footprint_samples);
  FIELD(render, RenderOptions, lobe_samples);
  FIELD(render, RenderOptions, perfect_mirror);
  FIELD(render, RenderOptions, diffuse_cell_px);
  FIELD(render, RenderOptions, relief_heights);

  auto simulate = OptionsClass<SimulateOptions>(
      m, "SimulateOptions", "What `mesoscan simulate` renders.");
  FIELD(simulate, SimulateOptions, render);
  FIELD(simulate, SimulateOptions, single_sources);
  FIELD(simulate, SimulateOptions, black_white);
  FIELD(simulate, SimulateOptions, screen_images);

  auto integrate = OptionsClass<IntegrateOptions>(
      m, "IntegrateOptions", "Normal integration to a height map.");
  integrate.def_property(
      "method",
      [](const IntegrateOptions& o) { return IntegrationMethodName(o.method); },
      [](IntegrateOptions& o, const std::string& s) {
        o.method = ParseIntegrationMethod(s);
      },
      "fc, dct, poisson or robust");
  FIELD(integrate, IntegrateOptions, max_iterations);
  FIELD(integrate, IntegrateOptions, tolerance);
  FIELD(integrate, IntegrateOptions, reweight_passes);
  FIELD(integrate, IntegrateOptions, discontinuity_mm);

  auto relight = OptionsClass<RelightOptions>(
      m, "RelightOptions", "The relit picture of a normal map.");
  FIELD(relight, RelightOptions, light);
  FIELD(relight, RelightOptions, ambient);
  FIELD(relight, RelightOptions, diffuse);
  FIELD(relight, RelightOptions, specular);
  FIELD(relight, RelightOptions, shininess);
  relight.def_property(
      "lobe", [](const RelightOptions& o) { return RelightLobeName(o.lobe); },
      [](RelightOptions& o, const std::string& s) {
        o.lobe = ParseRelightLobe(s, "lobe");
      },
      "blinn-phong or phong (thesis eq. 5.8)");

  auto target = OptionsClass<TargetOptions>(m, "TargetOptions",
                                            "A planar calibration target.");
  target.def_property(
      "type", [](const TargetOptions& o) { return TargetTypeName(o.type); },
      [](TargetOptions& o, const std::string& s) {
        o.type = ParseTargetType(s);
      },
      "chessboard, circles, asymmetric-circles or charuco");
  FIELD(target, TargetOptions, columns);
  FIELD(target, TargetOptions, rows);
  FIELD(target, TargetOptions, spacing_mm);
  FIELD(target, TargetOptions, marker_ratio);
  FIELD(target, TargetOptions, first_marker_id);

  auto calibration = OptionsClass<CameraCalibrationOptions>(
      m, "CameraCalibrationOptions", "Camera calibration from target photos.");
  FIELD(calibration, CameraCalibrationOptions, target);
  FIELD(calibration, CameraCalibrationOptions, fix_k3);
  FIELD(calibration, CameraCalibrationOptions, min_images);

  auto sofast = OptionsClass<SofastImportOptions>(m, "SofastImportOptions",
                                                  "The SOFAST import.");
  FIELD(sofast, SofastImportOptions, pixel_pitch_mm);
  FIELD(sofast, SofastImportOptions, shape_refine);
  FIELD(sofast, SofastImportOptions, value_min);
  FIELD(sofast, SofastImportOptions, min_response_slope);
  FIELD(sofast, SofastImportOptions, fit_facet);

  auto two = OptionsClass<TwoScreenOptions>(
      m, "TwoScreenOptions", "The thesis's two-screen setup (fig. 5.1b-c).");
  FIELD(two, TwoScreenOptions, camera_width);
  FIELD(two, TwoScreenOptions, camera_height);
  FIELD(two, TwoScreenOptions, field_of_view_mm);
  FIELD(two, TwoScreenOptions, distance_mm);
  FIELD(two, TwoScreenOptions, gap_mm);
  FIELD(two, TwoScreenOptions, screen_width_px);
  FIELD(two, TwoScreenOptions, screen_height_px);
  FIELD(two, TwoScreenOptions, pixel_pitch_mm);
  FIELD(two, TwoScreenOptions, screen_offset_mm);
  FIELD(two, TwoScreenOptions, sample_tilt_deg);
  FIELD(two, TwoScreenOptions, camera_pitch_deg);

  auto above = OptionsClass<CameraAboveScreenOptions>(
      m, "CameraAboveScreenOptions",
      "A webcam on top of one screen (thesis fig. 5.1a).");
  FIELD(above, CameraAboveScreenOptions, camera_width);
  FIELD(above, CameraAboveScreenOptions, camera_height);
  FIELD(above, CameraAboveScreenOptions, field_of_view_mm);
  FIELD(above, CameraAboveScreenOptions, distance_mm);
  FIELD(above, CameraAboveScreenOptions, sample_below_mm);
  FIELD(above, CameraAboveScreenOptions, screen_gap_mm);
  FIELD(above, CameraAboveScreenOptions, screen_width_px);
  FIELD(above, CameraAboveScreenOptions, screen_height_px);
  FIELD(above, CameraAboveScreenOptions, pixel_pitch_mm);
  FIELD(above, CameraAboveScreenOptions, screen_offset_mm);
  FIELD(above, CameraAboveScreenOptions, sample_tilt_deg);
  FIELD(above, CameraAboveScreenOptions, camera_pitch_deg);

  auto exposure = OptionsClass<AutoExposureOptions>(
      m, "AutoExposureOptions", "Auto exposure on the white frame.");
  FIELD(exposure, AutoExposureOptions, percentile);
  FIELD(exposure, AutoExposureOptions, target);
  FIELD(exposure, AutoExposureOptions, low);
  FIELD(exposure, AutoExposureOptions, high);
  FIELD(exposure, AutoExposureOptions, max_steps);

  auto capture = OptionsClass<CaptureOptions>(
      m, "CaptureOptions", "What `mesoscan capture` does per frame.");
  FIELD(capture, CaptureOptions, average);
  Milliseconds(capture, "settle_ms", &CaptureOptions::settle);
  FIELD(capture, CaptureOptions, auto_exposure);
  capture.def_readwrite("auto_exposure_options",
                        &CaptureOptions::auto_exposure_options);
  FIELD(capture, CaptureOptions, retries);
  Milliseconds(capture, "retry_wait_ms", &CaptureOptions::retry_wait);
  FIELD(capture, CaptureOptions, bracket);
  FIELD(capture, CaptureOptions, bracket_stops);

  auto rig = OptionsClass<RigOptions>(m, "RigOptions",
                                      "The camera and display of a capture.");
  FIELD(rig, RigOptions, camera);
  FIELD(rig, RigOptions, display);
  rig.def_property(
      "monitors", [](const RigOptions& o) { return o.sdl.monitors; },
      [](RigOptions& o, const std::vector<int>& v) { o.sdl.monitors = v; },
      "SDL monitor per setup screen (empty: screen i on monitor i)");
  FIELD(rig, RigOptions, sample);
  FIELD(rig, RigOptions, render);
  rig.def_property(
      "webcam_exposure", [](const RigOptions& o) { return o.video.exposure; },
      [](RigOptions& o, double v) { o.video.exposure = v; },
      "webcam: driver units; < 0 keeps auto exposure's value");
  rig.def_property(
      "webcam_gain", [](const RigOptions& o) { return o.video.gain; },
      [](RigOptions& o, double v) { o.video.gain = v; },
      "webcam: driver units; < 0 keeps the current gain");
  rig.def_property(
      "drop_frames", [](const RigOptions& o) { return o.video.drop_frames; },
      [](RigOptions& o, int v) { o.video.drop_frames = v; },
      "webcam: stale frames discarded before each photo");
  Milliseconds(rig, "folder_timeout_ms", &RigOptions::folder_timeout);
  FIELD(rig, RigOptions, keep_on_card);
  FIELD(rig, RigOptions, sim_faults);
  FIELD(rig, RigOptions, sim_cache_mb);
#undef FIELD
}

}  // namespace mesoscan::python
