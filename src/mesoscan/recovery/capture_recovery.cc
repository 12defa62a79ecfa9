#include "mesoscan/recovery/capture_recovery.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>

#include "mesoscan/decoding/photo_linearisation.h"
#include "mesoscan/decoding/single_source.h"
#include "mesoscan/geometry/light_grid.h"
#include "mesoscan/illumination/model_io.h"
#include "mesoscan/illumination/patterns.h"
#include "mesoscan/illumination/phase_shift.h"
#include "mesoscan/io/capture_manifest.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/io/npy.h"
#include "mesoscan/recovery/normals.h"
#include "mesoscan/surface/integrate.h"
#include "mesoscan/util/check.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"
#include "mesoscan/util/parallel.h"

namespace mesoscan {
namespace fs = std::filesystem;
namespace {

// Reads `paths` with all threads; every image must have the camera's size.
std::vector<Plane<uint16_t>> ReadAll(const std::vector<fs::path>& paths,
                                     const Setup& setup) {
  std::vector<Plane<uint16_t>> images(paths.size());
  ParallelFor(0, static_cast<long>(paths.size()), [&](long b, long e) {
    for (long i = b; i < e; ++i) {
      images[i] = ReadIntensity(paths[i]);
      RequireCameraSize(setup.camera, images[i].width(), images[i].height(),
                        paths[i].string());
    }
  });
  return images;
}

// A share in [0, 1] (clamped) as an 8-bit grey level.
uint8_t Gray8OfShare(float share) {
  return static_cast<uint8_t>(std::lround(255 * std::clamp(share, 0.f, 1.f)));
}

void SubtractBlack(Plane<uint16_t>* image, PlaneView<const uint16_t> black) {
  for (int y = 0; y < image->height(); ++y)
    for (int x = 0; x < image->width(); ++x)
      (*image)(x, y) = static_cast<uint16_t>(
          std::max(0, int((*image)(x, y)) - int(black(x, y))));
}

// The confidence (the modulation, in [0, 1]) and gloss (Phong exponent: the
// lobe fit's where it has one, else from the lobe's width on the screen, in
// float) of each pixel with a specular normal.
void ConfidenceAndGloss(const SurfacePoints& points,
                        const Plane<float>& exponent, Recovery* out) {
  Recovery& r = *out;
  const int w = r.setup.camera.width, h = r.setup.camera.height;
  std::vector<float> pitch;  // mm per pixel, per screen + 1 (0: none)
  pitch.push_back(std::numeric_limits<float>::quiet_NaN());
  for (const Screen& screen : r.setup.screens)
    pitch.push_back(static_cast<float>(screen.pixel_pitch_mm.mean()));
  const float nmin = static_cast<float>(kMinPhongExponent),
              nmax = static_cast<float>(kMaxPhongExponent);
  r.confidence = Plane<float>(w, h);
  r.gloss = Plane<float>(w, h);
  ParallelFor(0, h, [&](long y0, long y1) {
    std::vector<float> px(w), py(w), pz(w);
    for (long yl = y0; yl < y1; ++yl) {
      const int y = static_cast<int>(yl);
      points.Row(y, px.data(), py.data(), pz.data());
      const Eigen::Vector3f* normal = r.normals.Row(y);
      const Eigen::Vector3f* q = r.screen_points.point.Row(y);
      const uint8_t* screen = r.screen_points.screen.Row(y);
      const uint8_t* diffuse = r.diffuse.empty() ? nullptr : r.diffuse.Row(y);
      const float* fitted = exponent.empty() ? nullptr : exponent.Row(y);
      const float* blur = r.positions.blur.Row(y);
      const float* modulation = r.positions.modulation.Row(y);
      float* confidence = r.confidence.Row(y);
      float* gloss = r.gloss.Row(y);
      for (int x = 0; x < w; ++x) {
        const bool specular = HasNormal(normal[x]) && !(diffuse && diffuse[x]);
        confidence[x] = specular ? std::clamp(modulation[x], 0.f, 1.f) : 0.f;
        const float dx = q[x].x() - px[x], dy = q[x].y() - py[x],
                    dz = q[x].z() - pz[x];
        const float n = PhongExponentOfWidth(
            std::sqrt(dx * dx + dy * dy + dz * dz), blur[x], pitch[screen[x]]);
        float g = blur[x] > 0 ? std::clamp(n, nmin, nmax)
                              : std::numeric_limits<float>::quiet_NaN();
        if (fitted && std::isfinite(fitted[x])) g = fitted[x];
        gloss[x] = specular ? g : std::numeric_limits<float>::quiet_NaN();
      }
    }
  });
}

// Shifts each 4-connected region of heights so that its lowest 2 % lie on
// the base plane (0): integration leaves the offset free, and a relief sits
// on its plane.
void RestOnBasePlane(Plane<float>* z) {
  for (const std::vector<int>& region : ConnectedRegions(*z)) {
    std::vector<float> values;
    for (int i : region) values.push_back(z->data()[i]);
    const std::size_t k = values.size() / 50;
    std::nth_element(values.begin(), values.begin() + k, values.end());
    for (int i : region) z->data()[i] -= values[k];
  }
}

// True when no period spans the desktop along some axis: positions there
// come from a search over candidates, where a wrong place can agree by
// chance.
bool SearchesCandidates(const Model& model, const Setup& setup) {
  for (int a = 0; a < 2; ++a) {
    const PhaseAxisOnDesktop axis = PhaseAxisOf(model, setup, a);
    if (*std::max_element(axis.periods.begin(), axis.periods.end()) <
        axis.extent)
      return true;
  }
  return false;
}

// 255 where a pixel may get a normal: PixelMask of white - black against
// the black frame's noise (all pixels without a white frame), within the
// capture's and the user's mask images.
Plane<uint8_t> MaskOf(const Setup& setup, const RecoverOptions& options,
                      const Plane<uint8_t>& capture_mask,
                      PlaneView<const uint16_t> white,
                      PlaneView<const uint16_t> black) {
  const int w = setup.camera.width, h = setup.camera.height;
  Plane<uint8_t> mask;  // empty: every pixel
  if (!white.empty() && options.mask != MaskMode::kAll) {
    Plane<float> level(w, h);
    ParallelFor(0, h, [&](long y0, long y1) {
      for (int y = static_cast<int>(y0); y < y1; ++y)
        for (int x = 0; x < w; ++x)
          level(x, y) =
              float(white(x, y)) - (black.empty() ? 0.f : black(x, y));
    });
    mask = PixelMask(level.View(), black.empty() ? 0.0 : FrameNoise(black),
                     options.mask);
  }
  // Narrows the mask to where `allowed` is nonzero.
  auto narrow = [&](const Plane<uint8_t>& allowed) {
    if (mask.empty()) mask = Plane<uint8_t>(w, h, 255);
    for (std::size_t i = 0; i < mask.size(); ++i)
      if (!allowed.data()[i]) mask.data()[i] = 0;
  };
  if (!capture_mask.empty()) {
    MESO_CHECK(capture_mask.width() == w && capture_mask.height() == h);
    narrow(capture_mask);
  }
  if (!options.mask_image.empty())
    narrow(ReadCaptureMask(options.mask_image, setup.camera));
  if (!options.mask_polygon.empty())
    narrow(PolygonMask(options.mask_polygon, w, h));
  return mask;
}

// Decodes PHASESHIFT images into `r` (setup and model set).
void RecoverPhaseShift(const std::vector<PlaneView<const uint16_t>>& images,
                       PlaneView<const uint16_t> black,
                       PlaneView<const uint16_t> white,
                       const RecoverOptions& options,
                       const std::vector<PlaneView<const uint16_t>>& fallback,
                       Recovery* out) {
  Recovery& r = *out;
  r.positions = DecodePhaseShift(r.model, r.setup, images, black, white,
                                 options.phase, r.mask.View());
  const SurfacePoints points(r.setup);
  Plane<float> exponent;
  if (options.correct_lobes)
    exponent = CorrectLobeCentres(r.model, r.setup, points, options.lobe,
                                  &r.positions, &r.lcd_falloff);
  // Each decoded position's screen point, once; the normals, gloss and the
  // written points all use it.
  r.screen_points =
      ScreenPointsFromPositions(r.setup, r.positions, &points, &r.normals);
  if (SearchesCandidates(r.model, r.setup)) {
    RejectIsolatedNormals(options.neighbours, &r.normals);
    for (std::size_t i = 0; i < r.normals.size(); ++i)
      if (!HasNormal(r.normals.data()[i]))
        r.positions.x.data()[i] = r.positions.y.data()[i] =
            std::numeric_limits<float>::quiet_NaN();
    KeepScreenPointsWithNormals(r.normals, &r.screen_points);
  }
  for (int k = 0; k < options.refine_height; ++k) {
    r.height = IntegrateGradients(GradientsFromNormals(r.normals, r.setup),
                                  IntegrateOptions());
    RestOnBasePlane(&r.height);
    r.normals =
        NormalsFromScreenPoints(r.setup, points, r.screen_points, &r.height);
  }
  KeepScreenPointsWithNormals(r.normals, &r.screen_points);
  if (options.diffuse_fallback)
    DiffuseFallback(r.model, r.setup, fallback, black, options.diffuse,
                    &r.normals, &r.diffuse);
  if (options.filter)
    r.normals = BilateralFilterNormals(r.normals, options.bilateral);
  ConfidenceAndGloss(points, exponent, &r);
  if (options.estimate_errors)
    r.errors = EstimateNormalErrors(r.normals, Plane<float>(), options.error);
}

// Spill rejection against the white frame's level (white - black) for the
// methods without a white level of their own; nothing without a white frame.
void RejectSpillByWhiteFrame(const LightGrid& grid, const SurfacePoints& points,
                             PlaneView<const uint16_t> white,
                             PlaneView<const uint16_t> black,
                             const SpillOptions& options, Recovery* r) {
  if (white.empty()) return;
  Plane<float> level(white.width, white.height);
  for (int y = 0; y < white.height; ++y)
    for (int x = 0; x < white.width; ++x)
      level(x, y) =
          (white(x, y) - (black.empty() ? 0.f : black(x, y))) / 65535.f;
  RejectSpill(grid, r->setup, points, level.View(), options, &r->lights);
}

// Leaves no light where `mask` is 0 (an empty mask: every pixel may).
void MaskLights(const Plane<uint8_t>& mask, LightMap* lights) {
  if (mask.empty()) return;
  for (std::size_t i = 0; i < mask.size(); ++i)
    if (!mask.data()[i]) lights->light.data()[i] = -1;
  std::erase_if(lights->refined, [&](const LightMap::Refined& f) {
    return !mask.data()[f.pixel];
  });
}

// The light-grid methods' error estimate (with their quantisation floor),
// when the options ask for one.
void EstimateLightGridErrors(const LightGrid& grid, const SurfacePoints& points,
                             const RecoverOptions& options, Recovery* r) {
  if (!options.estimate_errors) return;
  r->errors = EstimateNormalErrors(
      r->normals, QuantisationFloor(grid, r->setup, points, r->screen_points),
      options.error);
}

// Recovers light-grid images (codify or decode) into `r`: `images` are the
// patterns, black and white optional (empty views). Decoding subtracts black
// from `images` in place.
void RecoverLightGrid(std::vector<Plane<uint16_t>>* images,
                      PlaneView<const uint16_t> black,
                      PlaneView<const uint16_t> white,
                      const RecoverOptions& options,
                      const std::vector<PlaneView<const uint16_t>>& fallback,
                      Recovery* out) {
  Recovery& r = *out;
  const LightGrid grid(r.setup, r.model.horizontal_lights,
                       r.model.vertical_lights);
  if (r.method == RecoveryMethod::kCodify) {
    r.lights = Codify(r.model, ViewsOf(*images), black, options.codify);
  } else {
    if (!black.empty())
      for (auto& image : *images) SubtractBlack(&image, black);
    r.lights = RecoverDecoded(r.model.demultiplex, ViewsOf(*images),
                              options.threshold);
  }
  MaskLights(r.mask, &r.lights);
  const SurfacePoints points(r.setup);
  if (r.method == RecoveryMethod::kCodify) {
    // Codification's strength is the white level (all-on minus black).
    RejectSpill(grid, r.setup, points, r.lights.strength.View(), options.spill,
                &r.lights);
  } else {
    RejectSpillByWhiteFrame(grid, points, white, black, options.spill, &r);
  }
  r.normals = NormalsFromLights(grid, points, r.lights);
  r.screen_points = ScreenPointsFromLights(grid, r.lights, r.normals);
  if (options.diffuse_fallback) {
    // Decoding subtracted black in place; codify read the raw images.
    const bool subtracted = r.method == RecoveryMethod::kDecode;
    DiffuseFallback(r.model, r.setup, fallback,
                    subtracted ? PlaneView<const uint16_t>() : black,
                    options.diffuse, &r.normals, &r.diffuse);
  }
  if (options.filter)
    r.normals = BilateralFilterNormals(r.normals, options.bilateral);
  EstimateLightGridErrors(grid, points, options, &r);
}

// The method `requested` resolves to for `model` (auto: by the model), and
// the checks that it fits; `where` names the capture.
RecoveryMethod ResolveMethod(RecoveryMethod requested, const Model& model,
                             bool single_kind, const std::string& kind,
                             const std::string& where) {
  const bool phase = model.IsPhaseShift();
  RecoveryMethod method = requested;
  if (method == RecoveryMethod::kAuto)
    method = phase
                 ? RecoveryMethod::kPhase
                 : (single_kind ? RecoveryMethod::kSingle
                                : (model.IsCoded() ? RecoveryMethod::kCodify
                                                   : RecoveryMethod::kDecode));
  Require(!phase || method == RecoveryMethod::kPhase, where,
          "method '" + RecoveryMethodName(method) +
              "' does not fit a PHASESHIFT model; use phase");
  Require(single_kind == (method == RecoveryMethod::kSingle), where,
          "method '" + RecoveryMethodName(method) + "' does not fit a '" +
              kind + "' capture");
  Require(method != RecoveryMethod::kCodify || model.IsCoded(), where,
          "codify needs a coded model, not " + ModelTypeName(model.type));
  Require(phase || method != RecoveryMethod::kPhase, where,
          "phase needs a PHASESHIFT model, not " + ModelTypeName(model.type));
  Require(method != RecoveryMethod::kDecode || model.demultiplex.size() > 0,
          where, "the model has no demultiplex matrix");
  return method;
}

// Throws InputError naming `where` when a capture that the display response
// linearises lacks its black or white frame.
void RequireBlackAndWhite(const Plane<uint16_t>& black,
                          const Plane<uint16_t>& white,
                          const std::string& where) {
  Require(!black.empty() && !white.empty(), where,
          "the setup's display response linearises photos between their "
          "black and white frames, and the capture lacks one");
}

// The steps RecoverCapture and RecoverImages share once the pattern images
// are in memory and `r` has its setup, model, method and mask: linearise the
// photos where the model and setup call for it, then decode. `where` names
// the capture in messages.
void RecoverPatterns(std::vector<Plane<uint16_t>>* images,
                     Plane<uint16_t>* black, Plane<uint16_t>* white,
                     const RecoverOptions& options, const std::string& where,
                     Recovery* r) {
  RecoverOptions effective = options;
  // The fallback's photometric stereo needs the diffuse light the removal
  // takes out: it reads a copy made before.
  std::vector<Plane<uint16_t>> unremoved;
  Plane<uint16_t> unremoved_white;
  const bool removes = options.diffuse_removal.enabled &&
                       RemovesDiffuse(r->model) &&
                       (r->method == RecoveryMethod::kCodify ||
                        r->method == RecoveryMethod::kPhase);
  if (removes) {
    if (options.diffuse_fallback) {
      for (const auto& image : *images) unremoved.push_back(image.Clone());
      unremoved_white = white->Clone();
    }
    // Photos of patterns not pre-compensated show light by the measured
    // response.
    std::array<float, 256> emitted = ShownLight(r->model);
    if (LinearisesByResponse(r->model, r->setup))
      for (int v = 0; v < 256; ++v)
        emitted[v] = static_cast<float>(r->setup.response.ShareOfValue(v));
    r->diffuse_removal =
        RemoveDiffuse(r->model, r->setup, emitted, options.diffuse_removal,
                      images, black->View(), white, r->mask.View());
    // What the removal leaves of a dielectric's pixel is its highlight.
    effective.phase.lobe_mixtures = r->diffuse_removal.applied;
  }
  if (LinearisesByResponse(r->model, r->setup)) {
    r->linearised = true;
    if (!unremoved.empty()) {
      Plane<uint16_t> b = black->Clone();
      LinearisePhotos(r->setup.response, where, &unremoved, &b,
                      &unremoved_white);
    }
    // The decoder linearises as it fits (one pass over the photos); the
    // diffuse fallback reads the photos themselves, so they change in place.
    if (options.diffuse_fallback) {
      LinearisePhotos(r->setup.response, where, images, black, white);
    } else {
      RequireBlackAndWhite(*black, *white, where);
      effective.phase.linearise = true;
    }
  }
  // (Views of the images see decoding's in-place black subtraction.)
  const std::vector<PlaneView<const uint16_t>> fallback =
      ViewsOf(unremoved.empty() ? *images : unremoved);
  if (r->model.IsPhaseShift())
    RecoverPhaseShift(ViewsOf(*images), black->View(), white->View(), effective,
                      fallback, r);
  else
    RecoverLightGrid(images, black->View(), white->View(), options, fallback,
                     r);
}

}  // namespace

std::string RecoveryMethodName(RecoveryMethod method) {
  switch (method) {
    case RecoveryMethod::kAuto:
      return "auto";
    case RecoveryMethod::kSingle:
      return "single";
    case RecoveryMethod::kDecode:
      return "decode";
    case RecoveryMethod::kCodify:
      return "codify";
    case RecoveryMethod::kPhase:
      return "phase";
  }
  return "";
}

RecoveryMethod ParseRecoveryMethod(const std::string& name) {
  for (RecoveryMethod m :
       {RecoveryMethod::kAuto, RecoveryMethod::kSingle, RecoveryMethod::kDecode,
        RecoveryMethod::kCodify, RecoveryMethod::kPhase})
    if (RecoveryMethodName(m) == name) return m;
  throw InputError("--method '" + name +
                   "': use auto, single, decode, codify or phase");
}

void RecoverOptions::Check() const {
  Require(mask_polygon.empty() || mask_polygon.size() >= 3, "--mask-polygon",
          "needs at least 3 points");
  for (const Eigen::Vector2d& p : mask_polygon)
    Require(p.allFinite(), "--mask-polygon", "has a non-finite point");
  threshold.Check();
  codify.Check();
  phase.Check();
  lobe.Check();
  neighbours.Check();
  Require(refine_height >= 0 && refine_height <= 10, "--refine-height",
          "must be 0 to 10");
  diffuse.Check();
  diffuse_removal.Check();
  spill.Check();
  bilateral.Check();
  error.Check();
}

Recovery RecoverCapture(const fs::path& dir, const RecoverOptions& options) {
  options.Check();
  const CaptureManifest manifest = ReadCaptureManifest(dir);
  Recovery r;
  r.capture_dir = fs::absolute(dir).lexically_normal();
  r.setup = ReadSetup(manifest.setup);
  r.model = ReadModel(manifest.model);
  const std::string where = (dir / "manifest.json").string();
  const bool phase = r.model.IsPhaseShift();
  // A SINGLE model's patterns are single-source images whatever the kind.
  const bool single_kind = !phase && (manifest.kind == "single" ||
                                      r.model.type == ModelType::kSingle);
  const int expected =
      single_kind ? r.model.num_lights() : r.model.num_patterns();
  Require(static_cast<int>(manifest.images.size()) == expected, where,
          "lists " + std::to_string(manifest.images.size()) +
              " images but model '" + r.model.name + "' needs " +
              std::to_string(expected) +
              (single_kind ? " (one per light)" : " (one per pattern)"));
  r.method =
      ResolveMethod(options.method, r.model, single_kind, manifest.kind, where);
  Require(phase || options.refine_height == 0, where,
          "--refine-height is for PHASESHIFT models (light blocks are "
          "coarser than what it corrects)");
  const bool read_black = options.subtract_black && !manifest.black.empty();
  const bool single = r.method == RecoveryMethod::kSingle;
  // Patterns are read with black and white in one batch over the threads;
  // single-source images stream after them.
  std::vector<fs::path> paths;
  if (!single) paths = manifest.images;
  if (read_black) paths.push_back(manifest.black);
  if (!manifest.white.empty()) paths.push_back(manifest.white);
  std::vector<Plane<uint16_t>> images = ReadAll(paths, r.setup);
  Plane<uint16_t> white, black;
  if (!manifest.white.empty()) {
    white = std::move(images.back());
    images.pop_back();
  }
  if (read_black) {
    black = std::move(images.back());
    images.pop_back();
  }
  r.mask =
      MaskOf(r.setup, options, ReadCaptureMask(manifest.mask, r.setup.camera),
             white.View(), black.View());
  if (single) {
    Require(!options.diffuse_fallback, where,
            "the diffuse fallback needs pattern images, not single lights");
    // Streamed in batches of one image per thread: memory stays flat in N.
    const int w = r.setup.camera.width, h = r.setup.camera.height;
    SingleSourceAccumulator accumulator(w, h, options.threshold);
    const long batch = NumThreads();
    for (long b = 0; b < expected; b += batch) {
      const long e = std::min<long>(expected, b + batch);
      std::vector<Plane<uint16_t>> batch_images =
          ReadAll(std::vector<fs::path>(manifest.images.begin() + b,
                                        manifest.images.begin() + e),
                  r.setup);
      for (long i = b; i < e; ++i) {
        Plane<uint16_t>& image = batch_images[i - b];
        if (!black.empty()) SubtractBlack(&image, black.View());
        accumulator.Add(static_cast<int>(i), image.View());
      }
    }
    r.lights = accumulator.TakeResult();
    MaskLights(r.mask, &r.lights);
    const LightGrid grid(r.setup, r.model.horizontal_lights,
                         r.model.vertical_lights);
    const SurfacePoints points(r.setup);
    RejectSpillByWhiteFrame(grid, points, white.View(), black.View(),
                            options.spill, &r);
    r.normals = NormalsFromLights(grid, points, r.lights);
    r.screen_points = ScreenPointsFromLights(grid, r.lights, r.normals);
    if (options.filter)
      r.normals = BilateralFilterNormals(r.normals, options.bilateral);
    EstimateLightGridErrors(grid, points, options, &r);
    return r;
  }
  RecoverPatterns(&images, &black, &white, options, where, &r);
  return r;
}

Recovery RecoverImages(const Setup& setup, const Model& model,
                       std::vector<Plane<uint16_t>> patterns,
                       Plane<uint16_t> black, Plane<uint16_t> white,
                       const RecoverOptions& options,
                       const Plane<uint8_t>& capture_mask) {
  options.Check();
  MESO_CHECK(static_cast<int>(patterns.size()) == model.num_patterns());
  Recovery r;
  r.setup = setup;
  r.model = model;
  r.method =
      ResolveMethod(options.method, model, false, "patterns", "recover images");
  if (!options.subtract_black) black = Plane<uint16_t>();
  r.mask = MaskOf(setup, options, capture_mask, white.View(), black.View());
  RecoverPatterns(&patterns, &black, &white, options, "recover images", &r);
  return r;
}

std::string DielectricWarning(const Recovery& r) {
  const DiffuseRemovalReport& d = r.diffuse_removal;
  if (!d.applied) return "";
  char share[32];
  std::snprintf(share, sizeof(share), "%.2f", d.diffuse_share);
  const std::string looks = "the capture looks dielectric (diffuse light is " +
                            std::string(share) + " of the white level)";
  if (r.model.IsPhaseShift()) {
    double step = 1;
    for (int a = 0; a < 2; ++a) {
      std::vector<double> p = PhaseAxisOf(r.model, r.setup, a).periods;
      std::sort(p.rbegin(), p.rend());
      for (std::size_t i = 1; i < p.size(); ++i)
        step = std::max(step, p[i - 1] / p[i]);
    }
    if (step > 4.5) {
      char text[64];
      std::snprintf(text, sizeof(text), "%.0fx", step);
      return looks + " and model '" + r.model.name +
             "' steps its periods by up to " + text +
             ": without the diffuse light the coarse period is too imprecise "
             "to place the next; `mesoscan model create --material "
             "dielectric` makes one that suits it";
    }
  }
  if (d.lit > 0 && d.refused * 4 >= d.lit) {
    char text[32];
    std::snprintf(text, sizeof(text), "%.0f %%", 100.0 * d.refused / d.lit);
    return looks + "; " + text +
           " of the lit pixels show a highlight too weak for the uncertainty "
           "of their diffuse light and got no normal (a matte finish, or the "
           "sample tilted so that the screen's reflection misses them)";
  }
  return "";
}

SampleCoverage CoverageOfSample(const Recovery& r, const NormalMap* truth) {
  SampleCoverage c;
  if (truth) {
    MESO_CHECK(truth->width() == r.normals.width() &&
               truth->height() == r.normals.height());
    c.basis = "truth";
  } else {
    c.basis = r.mask.empty() ? "image" : "mask";
  }
  for (std::size_t i = 0; i < r.normals.size(); ++i) {
    const bool sample = truth ? HasNormal(truth->data()[i])
                              : r.mask.empty() || r.mask.data()[i] != 0;
    c.sample_pixels += sample;
    c.with_normal += sample && HasNormal(r.normals.data()[i]);
  }
  return c;
}

Plane<uint8_t> ReadCaptureMask(const fs::path& path, const Camera& camera) {
  if (path.empty()) return Plane<uint8_t>();
  Plane<uint8_t> mask = ReadGray8(path);
  Require(mask.width() == camera.width && mask.height() == camera.height,
          path.string(),
          "mask is " + std::to_string(mask.width()) + "x" +
              std::to_string(mask.height()) + " but the camera is " +
              std::to_string(camera.width) + "x" +
              std::to_string(camera.height));
  return mask;
}

bool LinearisesByResponse(const Model& model, const Setup& setup) {
  return model.IsPhaseShift() && model.phase.gamma == 1 &&
         !setup.response.empty();
}

void LinearisePhotos(const DisplayResponse& response, const std::string& where,
                     std::vector<Plane<uint16_t>>* photos,
                     Plane<uint16_t>* black, Plane<uint16_t>* white) {
  RequireBlackAndWhite(*black, *white, where);
  const PhotoLinearisation linearisation(response);
  const int w = black->width(), h = black->height();
  // Row by row: each pixel's offset and scale once, then each photo's row
  // in one contiguous pass.
  ParallelFor(0, h, [&](long y0, long y1) {
    std::vector<float> offset(w), scale(w), shown(w);
    for (long yl = y0; yl < y1; ++yl) {
      const int y = static_cast<int>(yl);
      PhotoLinearisation::RowConstants(black->Row(y), white->Row(y), w,
                                       offset.data(), scale.data());
      for (Plane<uint16_t>& photo : *photos) {
        uint16_t* row = photo.Row(y);
        linearisation.LineariseRow(row, offset.data(), scale.data(), w,
                                   shown.data());
        for (int x = 0; x < w; ++x)
          row[x] = static_cast<uint16_t>(65535 * shown[x] + 0.5f);
      }
    }
  });
  for (std::size_t i = 0; i < black->size(); ++i) {
    white->data()[i] = (white->data()[i] > black->data()[i]) ? 65535 : 0;
    black->data()[i] = 0;
  }
}

void WriteRecovery(const fs::path& dir, const Recovery& r) {
  WriteFolderAtomically(
      dir, [&](const fs::path& stage) { WriteRecoveryFiles(stage, r); });
}

void WriteRecoveryFiles(const fs::path& out_dir, const Recovery& r) {
  WriteNormalsNpy(out_dir / "normals.npy", r.normals);
  WriteNormalsPng(out_dir / "normals.png", r.normals,
                  r.setup.SampleFromCamera().cast<float>());
  if (r.diffuse.empty()) {
    WriteMaskPng(out_dir / "mask.png", r.normals);
  } else {
    Plane<uint8_t> mask(r.normals.width(), r.normals.height(), 0);
    for (std::size_t i = 0; i < mask.size(); ++i)
      if (HasNormal(r.normals.data()[i]))
        mask.data()[i] = r.diffuse.data()[i] ? 128 : 255;
    WriteGray8(out_dir / "mask.png", mask);
  }
  Plane<uint8_t> c(r.normals.width(), r.normals.height());
  for (std::size_t i = 0; i < c.size(); ++i)
    c.data()[i] = r.confidence.empty()
                      ? (HasNormal(r.normals.data()[i]) ? 255 : 0)
                      : Gray8OfShare(r.confidence.data()[i]);
  WriteGray8(out_dir / "confidence.png", c);
  if (!r.errors.rms_deg.empty()) {
    WriteNpy(out_dir / "error_deg.npy",
             {std::size_t(r.normals.height()), std::size_t(r.normals.width())},
             r.errors.rms_deg.data());
    Plane<uint8_t> p(r.normals.width(), r.normals.height());
    for (std::size_t i = 0; i < p.size(); ++i)
      p.data()[i] = Gray8OfShare(r.errors.within.data()[i]);
    WriteGray8(out_dir / "within_1deg.png", p);
  }
  if (!r.gloss.empty())
    WriteNpy(out_dir / "gloss.npy",
             {std::size_t(r.gloss.height()), std::size_t(r.gloss.width())},
             r.gloss.data());
  const std::size_t h = r.normals.height(), w = r.normals.width();
  const std::vector<float> slopes = SlopesInSampleFrame(r.setup, r.normals);
  WriteNpy(out_dir / "slopes.npy", {h, w, 2}, slopes.data());
  if (!r.screen_points.point.empty()) {
    WriteNpy(out_dir / "screen_points.npy", {h, w, 3},
             r.screen_points.point.data()->data());
    WriteGray8(out_dir / "screen_index.png", r.screen_points.screen);
  }
  WriteSetup(out_dir / "setup.json", r.setup);
  nlohmann::json about = {{"method", RecoveryMethodName(r.method)},
                          {"capture", nullptr}};
  if (!r.capture_dir.empty()) about["capture"] = r.capture_dir.string();
  WriteTextFile(out_dir / "recovery.json", about.dump(2) + "\n");
}

}  // namespace mesoscan
