// Edge-preserving bilateral filter for normal maps (Tomasi & Manduchi 1998),
// as the thesis uses in 6.3: weights exp(-d^2 / 2 sigma_s^2) in pixels times
// exp(-|n_p - n_q|^2 / 2 sigma_r^2) in normal space; results renormalised.
#pragma once

#include "mesoscan/io/normal_map_io.h"

namespace mesoscan {

struct BilateralOptions {
  double sigma_spatial = 1.5;  // pixels
  double sigma_range =
      0.05;                 // in vector distance between unit normals (~3 deg)
  int radius = 0;           // window half size; 0 = ceil(2 sigma_spatial)
  bool fill_holes = false;  // give pixels without a normal the spatially
                            // weighted mean of their neighbours
  int min_neighbours = 3;   // neighbours with normals a filled pixel needs
  void Check() const;       // throws InputError
};

NormalMap BilateralFilterNormals(const NormalMap& normals,
                                 const BilateralOptions& options);

}  // namespace mesoscan
