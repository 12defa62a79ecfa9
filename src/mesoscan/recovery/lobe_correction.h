// Glossy lobes: a Phong lobe is symmetric about the mirror direction on the
// sphere, not on the oblique screen, so the phases of a glossy pixel place
// the centroid of what its lobe saw, degrees off the mirror point when the
// lobe is wide. This fits, per pixel, the mirror point and Phong exponent
// whose lobe, traced to the screens and decoded as the decoder decodes,
// gives the measured position and lobe width.
#pragma once

#include <algorithm>

#include "mesoscan/decoding/phase_shift_decode.h"
#include "mesoscan/geometry/setup.h"
#include "mesoscan/illumination/model.h"
#include "mesoscan/recovery/normals.h"
#include "mesoscan/util/image.h"

namespace mesoscan {

struct LobeCorrectionOptions {
  // Lobes narrower than this (sigma, screen pixels) are left as decoded:
  // at 250 mm that is Phong n ~ 1000, off by < 0.02 degree, and a mirror's
  // footprint on curved relief spreads over up to ~30 pixels.
  double min_blur = 32.0;
  int window = 2;  // ... and so must most decoded pixels within this many
                   // pixels (x and y): gloss is a material's, while a
                   // mirror's footprint across two slopes fades alone
  int lobe_samples = 12;  // Phong-distributed directions per axis
  int iterations = 8;     // fixed-point steps at most
  // The display's emission falloff cos^k, which weighs the lobe's
  // directions; -1: fitted to the white levels of lobes inside the screens
  // (one material over the sample), and used when it explains at least
  // min_falloff_share of their variance, else 0.
  double lcd_falloff = -1;
  double min_falloff_share = 0.2;
  // A pixel whose fit still misses its measured position by more than this
  // (screen pixels) after the last step is no Phong lobe on the screens
  // (mixed footprints, a lobe cut by an edge): rejected.
  double max_residual = 1.0;
  // The fitted lobe must also explain the narrower axis's measured width
  // within this share; else it is not a Phong lobe (a mirror's footprint
  // across a slope, an anisotropic surface) and the pixel stays as decoded.
  double max_width_error = 0.25;
  void Check() const;  // throws InputError
};

// Moves `map`'s positions of pixels with lobes of at least min_blur to the
// fitted mirror points (NaN where the fit fails) and returns the fitted Phong
// exponent per pixel (NaN where none was fitted; an empty plane when no
// pixel has such a lobe). `points`: the surface
// point of each pixel. `lcd_falloff` (optional) gets the k used.
Plane<float> CorrectLobeCentres(const Model& model, const Setup& setup,
                                const SurfacePoints& points,
                                const LobeCorrectionOptions& options,
                                PhaseMap* map, double* lcd_falloff = nullptr);

// The Phong exponents the lobe fit and the gloss map report: from 1 (a
// cosine lobe, the widest a Phong lobe gets) to 1e6 (a lobe of 1 mrad, below
// what a camera pixel resolves at desk distances).
constexpr double kMinPhongExponent = 1, kMaxPhongExponent = 1e6;
inline double ClampPhongExponent(double n) {
  return std::clamp(n, kMinPhongExponent, kMaxPhongExponent);
}

// Phong exponent of a lobe of `sigma_px` pixels of `pitch_mm` seen square-on
// from `distance_mm` away: cos^n a ~ exp(-n a^2 / 2), so n = (distance /
// sigma in mm)^2; in double, or in float for a whole image.
template <typename T>
inline T PhongExponentOfWidth(T distance_mm, T sigma_px, T pitch_mm) {
  const T sigma_rad = sigma_px * pitch_mm / distance_mm;
  return 1 / (sigma_rad * sigma_rad);
}
// The same on `screen`, from surface point p through screen point q.
double PhongExponentOfWidth(const Screen& screen, const Eigen::Vector3d& q,
                            const Eigen::Vector3d& p, double sigma_px);

// k of white ~ cos^k of the emission angle at the decoded screen point, over
// pixels decoded well inside a screen; `explained` gets the share of the
// white levels' variance it explains.
double EstimateLcdFalloff(const Setup& setup, const SurfacePoints& points,
                          const PhaseMap& map, double* explained);

}  // namespace mesoscan
