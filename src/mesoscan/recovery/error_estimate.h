// A per-pixel estimate of each normal's angular error: an expected (RMS)
// error and the probability that the error is below a stated angle. It is
// built from what the normals themselves show and what the decoding cannot
// resolve:
// * each normal's deviation from what its 8 neighbours predict (exact for a
//   quadratic field of normals), pooled over a window into the local
//   per-axis spread sigma; the pixel's own error given its deviation d is
//   then Gaussian about d / (1 + c) with variance sigma^2 c / (1 + c), c the
//   predictor's variance in units of one normal's (1.25 for the 8-neighbour
//   stencil), so its magnitude follows a Rice law; a deviation far beyond
//   the prediction's spread is taken as the pixel's own;
// * a floor per pixel that neighbours cannot see: the light grid's
//   quantisation (a light block's angular size / (2 sqrt 12) per axis).
#pragma once

#include "mesoscan/geometry/light_grid.h"
#include "mesoscan/geometry/setup.h"
#include "mesoscan/io/normal_map_io.h"
#include "mesoscan/recovery/normals.h"
#include "mesoscan/util/image.h"

namespace mesoscan {

struct ErrorEstimateOptions {
  double within_deg = 1.0;  // the probability stated is of an error below this
  int window = 3;           // deviations pooled over the (2 window + 1)^2
                            // pixels around (not the pixel's own: its error
                            // would lower its stated spread)
  // How many independent draws the window's deviations are worth (they
  // share normals): the stated values allow for the spread's own error.
  double draws = 10;
  int min_pooled = 8;  // fewer deviations in the window: the capture's
                       // pooled spread is used instead
  void Check() const;  // throws InputError
};

struct ErrorEstimate {
  // Expected RMS angular error (degrees); NaN: no normal, or no normal of
  // the capture has neighbours to predict it (nothing to judge by).
  Plane<float> rms_deg;
  Plane<float> within;  // probability of an error below within_deg; 0: as NaN
  double pooled_sigma_deg = 0;  // the capture's per-axis spread
};

// `floor_deg` (per-axis standard deviation, degrees, per pixel) may be empty:
// no floor.
ErrorEstimate EstimateNormalErrors(const NormalMap& normals,
                                   const Plane<float>& floor_deg,
                                   const ErrorEstimateOptions& options);

// The light grid's quantisation floor per pixel with a normal: the light
// block the pixel's screen point lies in, seen from its base-plane point,
// as a per-axis standard deviation of the normal (degrees).
Plane<float> QuantisationFloor(const LightGrid& grid, const Setup& setup,
                               const SurfacePoints& points,
                               const ScreenPointMap& screen_points);

// P(|e| < r) for a 2-D error e ~ N(mu, s^2 I) with |mu| = nu (the Rice law's
// CDF), from a table good to about 1e-3.
double RiceWithin(double nu, double s, double r);

}  // namespace mesoscan
