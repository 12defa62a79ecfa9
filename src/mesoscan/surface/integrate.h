// Normal integration: a normal map and its mask -> a height map in
// mm over the base plane. Frankot-Chellappa (FFT, whole grid), a masked
// least-squares (Poisson) solver that copes with holes and any domain, and a
// discontinuity-preserving variant whose edge weights are re-estimated from
// the residuals (iteratively reweighted, in the spirit of Cao et al. 2022).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "mesoscan/geometry/setup.h"
#include "mesoscan/io/normal_map_io.h"
#include "mesoscan/util/image.h"

namespace mesoscan {

// Height gradients per pixel step, in the sample frame: image x runs along
// the sample's u, image y (down) along -v. NaN where there is no normal or it
// is too steep (n_z < min_nz).
struct Gradients {
  Plane<float> dx, dy;  // mm of height per pixel step
  double mm_per_pixel = 0;
};
// The base plane's mm per pixel step at the image centre. Throws InputError
// when the camera does not see the plane there.
double BasePlaneMmPerPixel(const Setup& setup);

// Normals in the camera frame; mm per pixel is the base plane's at the image
// centre (the camera looks at the sample from far compared with its relief).
Gradients GradientsFromNormals(const NormalMap& normals, const Setup& setup,
                               double min_nz = 0.1);

struct IntegrateOptions {
  enum class Method {
    kFrankotChellappa,  // FFT, missing gradients as 0, whole image
    kDct,               // discrete Poisson, whole image, cosine transforms
                        // (missing gradients as 0): the fast one
    kPoisson,           // masked least squares, conjugate gradients
                        // preconditioned by the full-grid (DCT) solve
    kRobust,            // kPoisson with discontinuity-preserving weights
  };
  Method method = Method::kPoisson;
  int max_iterations = 2000;       // conjugate-gradient iterations per solve
  double tolerance = 1e-5;         // relative residual
  int reweight_passes = 4;         // kRobust: solves with re-estimated weights
  double discontinuity_mm = 0.02;  // kRobust: residual (mm) at which an
                                   // edge's weight has halved
  void Check() const;
};
std::string IntegrationMethodName(IntegrateOptions::Method method);
// "fc", "dct", "poisson" or "robust"; throws InputError.
IntegrateOptions::Method ParseIntegrationMethod(const std::string& name);

// Height (mm, toward the camera), NaN outside the mask; each connected
// region has mean height 0.
Plane<float> IntegrateGradients(const Gradients& g,
                                const IntegrateOptions& options);

// Each 4-connected region of finite values, as pixel indices (y * w + x).
std::vector<std::vector<int>> ConnectedRegions(const Plane<float>& z);

// Gradients, integration and relighting of a recovered normal map.
struct SurfaceResult;
struct RelightOptions;
SurfaceResult ReconstructSurface(const NormalMap& normals_in_camera,
                                 const Setup& setup,
                                 const IntegrateOptions& integrate,
                                 const RelightOptions& relight);

}  // namespace mesoscan
