#include "mesoscan/cli/options.h"

#include <cmath>
#include <sstream>

#include "mesoscan/util/error.h"

namespace mesoscan {

void AddRenderOptions(CLI::App* app, RenderOptions* o) {
  app->add_option("--phong", o->phong_exponent,
                  "Phong exponent n of (V.R)^n (eq. 5.9)")
      ->capture_default_str();
  app->add_option("--specular", o->specular, "k_s, a highlight's peak radiance")
      ->capture_default_str();
  app->add_option("--albedo", o->diffuse_albedo, "diffuse albedo")
      ->capture_default_str();
  app->add_option("--ambient", o->ambient, "ambient radiance")
      ->capture_default_str();
  app->add_option("--black-level", o->black_level, "screen black level, 0..1")
      ->capture_default_str();
  app->add_option("--gamma", o->display_gamma, "display gamma")
      ->capture_default_str();
  app->add_option("--lcd-falloff", o->lcd_falloff,
                  "LCD angular falloff exponent (cos^k)")
      ->capture_default_str();
  app->add_flag("--inverse-distance", o->inverse_distance,
                "the I_p/d factor of eq. 5.8");
  app->add_option("--exposure", o->exposure, "radiance to full scale; 0 = auto")
      ->capture_default_str();
  app->add_option("--noise", o->noise_sigma,
                  "sensor noise sigma, fraction of full scale")
      ->capture_default_str();
  app->add_option("--bits", o->bit_depth, "8 or 16")->capture_default_str();
  app->add_option("--seed", o->seed, "noise seed")->capture_default_str();
  app->add_option("--footprint-samples", o->footprint_samples,
                  "screen images: sub-pixel rays per axis of a camera pixel")
      ->capture_default_str();
  app->add_option("--lobe-samples", o->lobe_samples,
                  "screen images: lobe directions per axis and sub-pixel ray")
      ->capture_default_str();
  app->add_flag("--relief-heights", o->relief_heights,
                "surface points at the relief's height, not on the base "
                "plane (built-in and height-map samples)");
  app->add_flag("--perfect-mirror", o->perfect_mirror,
                "screen images: a lobe of width 0 (ignores --phong)");
  app->add_option_function<double>(
         "--ggx-roughness", [o](const double& r) { o->ggx_alpha = r * r; },
         "screen images: a GGX lobe of this roughness r (alpha = r^2, "
         "Blender's convention) instead of the Phong lobe")
      ->check(CLI::Range(0.0, 1.0));
}

double ParseDegrees(const std::string& text, const std::string& option) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw InputError(option + ": '" + text + "' is neither auto nor degrees");
}

void AddRecoverOptions(CLI::App* app, RecoverOptions* o, RecoverFlags* f) {
  app->add_option("--method", f->method,
                  "auto, single, decode, codify or phase")
      ->capture_default_str();
  app->add_option("--threshold", o->threshold.threshold,
                  "t for single/decode: lowest highlight intensity, fraction "
                  "of full scale")
      ->capture_default_str();
  app->add_option("--range", o->threshold.range,
                  "r for single/decode (1 = off)")
      ->capture_default_str();
  app->add_option("--rule", f->rule,
                  "codify bit rule: half (default) or thesis (t and r of 5.9)")
      ->capture_default_str();
  app->add_option("--code-threshold", o->codify.threshold,
                  "codify: a highlight needs all-on minus black >= this")
      ->capture_default_str();
  app->add_option("--code-range", o->codify.range, "codify, thesis rule: r")
      ->capture_default_str();
  app->add_option("--min-bit-contrast", o->codify.min_bit_contrast,
                  "complements: reject pixels with a weaker bit")
      ->capture_default_str();
  app->add_option("--min-strong-share", o->codify.min_strong_share,
                  "share of a pixel's bits that must be clearly on or off (a "
                  "highlight, not diffuse light); 0 = off")
      ->capture_default_str();
  app->add_option("--strong-contrast", o->codify.strong_contrast,
                  "what clearly on or off means: contrast over on - black")
      ->capture_default_str();
  app->add_option("--ambiguous-contrast", o->codify.ambiguous_contrast,
                  "bits weaker than this are resolved to the centroid of their "
                  "lights; 0 = off")
      ->capture_default_str();
  app->add_flag("--no-spill-rejection", f->no_spill_rejection,
                "keep glossy spill off the screens");
  app->add_flag("--no-black", f->no_black,
                "do not subtract the capture's black frame");
  app->add_option("--mask", f->mask,
                  "pixels that may get a normal: lit (white frame above the "
                  "dark background), largest (the largest lit region: one "
                  "facet), all, or a mask image (nonzero: may); a capture's "
                  "own mask.png always applies")
      ->capture_default_str();
  app->add_option("--mask-polygon", f->mask_polygon,
                  "x0,y0,x1,y1,...: only pixels inside this polygon (image "
                  "pixels) may get a normal")
      ->delimiter(',');
  app->add_flag("--filter", o->filter, "bilateral-filter the normal map");
  app->add_option("--refine-height", o->refine_height,
                  "phase: integrate, move surface points to that height and "
                  "solve again, this many times")
      ->capture_default_str();
  app->add_flag("--diffuse-fallback", o->diffuse_fallback,
                "photometric-stereo normals for pixels without a highlight "
                "(mask.png 128)");
  app->add_flag("--no-diffuse-removal{false}", o->diffuse_removal.enabled,
                "decode the photos as recorded, without subtracting the lit "
                "screens' predicted diffuse reflection (Gray or coded "
                "complements, phase)");
  app->add_flag("--no-diffuse-normal-fit{false}", o->diffuse_removal.fit_normal,
                "predict the diffuse light from the base plane's normal "
                "instead of fitting each pixel's own");
  app->add_flag("--no-diffuse-unwrap-test{false}",
                o->diffuse_removal.unwrap_test,
                "phase: fit a pixel's own diffuse light only where the base "
                "plane's prediction leaves another highlight level, not also "
                "where it leaves periods that disagree");
  app->add_flag("--no-error-estimate{false}", o->estimate_errors,
                "skip each normal's expected error and probability of lying "
                "within 1 degree (error_deg.npy, within_1deg.png: about 1 s "
                "at 13.5 MP on 2 cores)");
  app->add_option("--min-coarse-contrast", o->phase.min_coarse_contrast,
                  "phase: contrast a period of half the desktop or more needs "
                  "(less: diffuse light shifted it; 0: off)")
      ->capture_default_str();
  app->add_option("--noise-factor", o->phase.noise_factor,
                  "phase: ... and at least this many times the amplitude "
                  "noise estimated from the capture (0: off)")
      ->capture_default_str();
  app->add_option("--min-modulation", o->phase.min_modulation,
                  "phase: a period counts when its contrast is at least this "
                  "share of the best period's")
      ->capture_default_str();
  app->add_option("--trusted-modulation", o->phase.trusted_modulation,
                  "phase: a period this contrasty that disagrees rejects the "
                  "pixel; a fainter one is left out")
      ->capture_default_str();
  app->add_option("--max-disagreement", o->phase.max_disagreement,
                  "phase: largest disagreement between periods, in periods")
      ->capture_default_str();
  app->add_option("--search-disagreement", o->phase.search_disagreement,
                  "phase: ... in a candidate search (micro periods), unless "
                  "the pixel's phase noise needs more")
      ->capture_default_str();
  app->add_option("--lobe-tolerance", o->phase.lobe_tolerance,
                  "phase: largest contrast deviation from one lobe's "
                  "prediction (a crease fits none)")
      ->capture_default_str();
  app->add_option("--edge-margin", o->phase.edge_margin,
                  "phase: positions within 1/2 px + this many lobe sigmas of "
                  "a screen edge must pass the white-level test")
      ->capture_default_str();
  app->add_option("--edge-white-ratio", o->phase.edge_white_ratio,
                  "phase: ... their white level must be at least this share "
                  "of the brightest interior neighbour's (> 1: reject all)")
      ->capture_default_str();
  app->add_option("--min-white-share", o->phase.min_white_share,
                  "phase: every position's white level must be at least this "
                  "share of the brightest around it (3x3 blocks of 1/16 of the "
                  "image side; 0: off)")
      ->capture_default_str();
  app->add_option("--white-reference-quantile",
                  o->phase.white_reference_quantile,
                  "phase: ... the brightest being this quantile of each "
                  "block's whites (robust to camera noise; 1: the brightest)")
      ->capture_default_str();
  app->add_flag("--no-lobe-correction", f->no_lobe_correction,
                "phase: report glossy lobes' decoded centroids instead of the "
                "fitted mirror points");
  app->add_option("--lobe-min-blur", o->lobe.min_blur,
                  "phase: lobes narrower than this (sigma, screen pixels) are "
                  "not corrected")
      ->capture_default_str();
  app->add_option("--lobe-max-residual", o->lobe.max_residual,
                  "phase: reject lobes whose fit misses the decoded position "
                  "by more (screen pixels)")
      ->capture_default_str();
  app->add_option("--lobe-width-error", o->lobe.max_width_error,
                  "phase: the fitted lobe must explain the narrower axis's "
                  "width within this share, else the pixel stays as decoded")
      ->capture_default_str();
  app->add_option("--lobe-falloff", o->lobe.lcd_falloff,
                  "phase: the display's emission falloff cos^k for the lobe "
                  "fit; -1: fitted to the white levels")
      ->capture_default_str();
  app->add_option("--min-neighbours", o->neighbours.min_neighbours,
                  "phase, models without a screen-wide period: a normal needs "
                  "this many normals among its 8 neighbours (0: off) ...")
      ->capture_default_str();
  app->add_option("--neighbour-degrees", o->neighbours.max_degrees,
                  "phase: ... and one of them within this many degrees")
      ->capture_default_str();
  app->add_option("--sigma-spatial", o->bilateral.sigma_spatial,
                  "filter: pixels")
      ->capture_default_str();
  app->add_option("--sigma-range", o->bilateral.sigma_range,
                  "filter: normal distance")
      ->capture_default_str();
  app->add_flag("--fill-holes", o->bilateral.fill_holes,
                "filter: fill pixels without a normal");
}

void FinishRecoverOptions(const RecoverFlags& f, RecoverOptions* o) {
  o->method = ParseRecoveryMethod(f.method);
  if (f.rule == "half")
    o->codify.rule = CodifyOptions::Rule::kHalfOfAllOn;
  else if (f.rule == "thesis")
    o->codify.rule = CodifyOptions::Rule::kThesis;
  else
    throw InputError("--rule '" + f.rule + "': use half or thesis");
  if (f.no_spill_rejection) o->spill.min_lobe_fraction = 0;
  o->subtract_black = !f.no_black;
  o->correct_lobes = !f.no_lobe_correction;
  if (f.mask == "lit" || f.mask == "largest" || f.mask == "all") {
    o->mask = ParseMaskMode(f.mask);
  } else {
    Require(std::filesystem::exists(f.mask), "--mask",
            "'" + f.mask + "' is neither lit, largest, all nor an image file");
    o->mask_image = f.mask;
  }
  Require(f.mask_polygon.size() % 2 == 0, "--mask-polygon", "needs x,y pairs");
  o->mask_polygon.clear();
  for (std::size_t i = 0; i + 1 < f.mask_polygon.size(); i += 2)
    o->mask_polygon.emplace_back(f.mask_polygon[i], f.mask_polygon[i + 1]);
  o->Check();
}

void AddRigOptions(CLI::App* app, RigOptions* o, RigFlags* f,
                   bool with_camera) {
  app->add_option("--monitors", f->monitors,
                  "SDL monitor per setup screen, e.g. 1,0 (default: screen i "
                  "on monitor i; mesoscan display --list)");
  if (!with_camera) return;  // `mesoscan display` always shows full screen
  app->add_option("--display", o->display,
                  "sdl (full screen on the setup's monitors), none, or auto "
                  "(sdl unless the camera is sim or video)")
      ->capture_default_str();
  app->add_option("--camera", o->camera,
                  "sim | webcam:N | video:PATH | gphoto2 | gphoto2:MODEL@PORT "
                  "| folder:DIR")
      ->capture_default_str();
  app->add_option("--sample", o->sample, "sim: built-in sample")
      ->capture_default_str();
  app->add_option("--webcam-exposure", o->video.exposure,
                  "webcam: exposure in driver units (V4L2: 100 us); default "
                  "keeps what auto exposure settled on");
  app->add_option("--webcam-gain", o->video.gain,
                  "webcam: gain in driver units; default keeps the current");
  app->add_option("--drop-frames", o->video.drop_frames,
                  "webcam: stale frames discarded before each photo")
      ->capture_default_str();
  app->add_option("--timeout-s", f->timeout_s,
                  "folder: seconds to wait for each photo")
      ->capture_default_str();
  app->add_flag("--keep-on-card", o->keep_on_card,
                "gphoto2: leave the photos on the memory card too");
  app->add_option("--sim-cache-mb", o->sim_cache_mb,
                  "sim: memory for the screen samples traced once per "
                  "capture (about 9 KB per sample pixel at the default "
                  "footprint and lobe); above it every photo is traced again")
      ->capture_default_str();
  AddRenderOptions(app, &o->render);
}

void FinishRigOptions(const RigFlags& f, RigOptions* o) {
  o->sdl.monitors.clear();
  std::stringstream ss(f.monitors);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      o->sdl.monitors.push_back(std::stoi(item, &used));
      Require(used == item.size(), "--monitors", "'" + f.monitors + "'");
    } catch (const std::logic_error&) {
      throw InputError("--monitors: '" + f.monitors +
                       "' is not a list of monitor indices like 1,0");
    }
  }
  Require(f.timeout_s > 0, "--timeout-s", "must be > 0");
  o->folder_timeout =
      std::chrono::milliseconds(static_cast<long>(f.timeout_s * 1000));
}

}  // namespace mesoscan
