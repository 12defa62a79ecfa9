#include "mesoscan/surface/relight.h"

#include <algorithm>
#include <cmath>

#include "mesoscan/util/error.h"
#include "mesoscan/util/parallel.h"

namespace mesoscan {

void RelightOptions::Check() const {
  const std::string w = "relight options";
  Require(light.allFinite() && light.norm() > 0, w,
          "the light direction must be a non-zero vector");
  Require(ambient >= 0 && diffuse >= 0 && specular >= 0, w,
          "ambient, diffuse and specular must be >= 0");
  Require(shininess >= 1, w, "shininess must be >= 1");
}

std::string RelightLobeName(RelightOptions::Lobe lobe) {
  return lobe == RelightOptions::Lobe::kPhong ? "phong" : "blinn-phong";
}

RelightOptions::Lobe ParseRelightLobe(const std::string& name,
                                      const std::string& where) {
  for (auto lobe :
       {RelightOptions::Lobe::kBlinnPhong, RelightOptions::Lobe::kPhong})
    if (RelightLobeName(lobe) == name) return lobe;
  throw InputError(where + ": lobe '" + name + "': use blinn-phong or phong");
}

Plane<uint8_t> Relight(const NormalMap& normals, const RelightOptions& o) {
  o.Check();
  const Eigen::Vector3f l = o.light.normalized().cast<float>();
  const Eigen::Vector3f h = (l + Eigen::Vector3f::UnitZ()).normalized();
  Plane<uint8_t> out(normals.width(), normals.height(), 0);
  // Single precision throughout (powf, not pow): an 8-bit result.
  const float ambient = static_cast<float>(o.ambient),
              diffuse = static_cast<float>(o.diffuse),
              specular = static_cast<float>(o.specular),
              shininess = static_cast<float>(o.shininess);
  const bool phong = o.lobe == RelightOptions::Lobe::kPhong;
  ParallelFor(0, normals.height(), [&](long y0, long y1) {
    for (long y = y0; y < y1; ++y) {
      const Eigen::Vector3f* row = normals.Row(static_cast<int>(y));
      uint8_t* o_row = out.Row(static_cast<int>(y));
      for (int x = 0; x < normals.width(); ++x) {
        const Eigen::Vector3f& n = row[x];
        if (!HasNormal(n)) continue;
        const float nl = n.dot(l);
        // Blinn-Phong's N.H, or Phong's V.R = 2 (N.L) n_z - L_z (V = z).
        const float c = phong ? 2 * nl * n.z() - l.z() : n.dot(h);
        const float v = ambient + diffuse * std::max(0.f, nl) +
                        (c > 0 ? specular * std::pow(c, shininess) : 0.f);
        o_row[x] = static_cast<uint8_t>(255 * std::clamp(v, 0.f, 1.f) + 0.5f);
      }
    }
  });
  return out;
}

}  // namespace mesoscan
