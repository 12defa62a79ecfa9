// The picture of a setup (setup.png): camera, screens and sample drawn to
// scale along the camera's y axis and along its x axis (top and side views
// when the camera looks level), and the measurable tilt map: each
// screen's outline of surface tilts at the image centre (solid) and corners
// (thin), with the flat base plane's tilt (0, 0) marked.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>

#include "mesoscan/geometry/setup.h"
#include "mesoscan/geometry/tilt_range.h"
#include "mesoscan/util/image.h"

namespace mesoscan {

// RGB8, 1200 x 420.
Plane<Eigen::Matrix<uint8_t, 3, 1>> MakeSetupFigure(const Setup& setup,
                                                    const TiltReport& report);
void WriteSetupFigure(const std::filesystem::path& path, const Setup& setup,
                      const TiltReport& report);

}  // namespace mesoscan
