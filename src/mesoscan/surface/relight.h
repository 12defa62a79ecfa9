// Relighting a recovered normal map under a virtual light (the thesis's
// bump-mapped figures 6.11c, 6.13c): Lambert plus Blinn-Phong, or Phong as
// in thesis eq. 5.8, viewer along the sample's z.
#pragma once

#include <Eigen/Core>
#include <string>

#include "mesoscan/io/normal_map_io.h"
#include "mesoscan/util/image.h"

namespace mesoscan {

struct RelightOptions {
  Eigen::Vector3d light{-1, 1, 1.5};  // direction to the light, sample frame
                                      // (default: from the upper left)
  double ambient = 0.08;
  double diffuse = 0.75;
  double specular = 0.35;
  double shininess = 60;  // exponent of the specular lobe
  // kBlinnPhong: (N.H)^n, H halfway between L and V; kPhong: thesis eq.
  // 5.8, (V.R)^n with R = 2 (N.L) N - L (eq. 5.10).
  enum class Lobe { kBlinnPhong, kPhong };
  Lobe lobe = Lobe::kBlinnPhong;
  void Check() const;  // throws InputError
};

// "blinn-phong", "phong"; ParseRelightLobe throws InputError naming `where`
// for another name.
std::string RelightLobeName(RelightOptions::Lobe lobe);
RelightOptions::Lobe ParseRelightLobe(const std::string& name,
                                      const std::string& where);

// 8-bit grey image; 0 where there is no normal. Normals in the sample frame.
Plane<uint8_t> Relight(const NormalMap& normals_in_sample,
                       const RelightOptions& options);

}  // namespace mesoscan
