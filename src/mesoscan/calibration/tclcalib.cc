#include "mesoscan/calibration/tclcalib.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"

namespace mesoscan {
namespace {

constexpr int kValues = 26;

// The first number of a line, after an optional "NN |" listing prefix and
// before an optional '#' comment; false for a line with none.
bool LineValue(std::string line, double* value, bool* bad) {
  if (const auto hash = line.find('#'); hash != std::string::npos)
    line.resize(hash);
  if (const auto bar = line.find('|'); bar != std::string::npos)
    line = line.substr(bar + 1);
  std::istringstream in(line);
  std::string token;
  if (!(in >> token)) return false;
  try {
    std::size_t used = 0;
    *value = std::stod(token, &used);
    *bad = used != token.size() || !std::isfinite(*value);
  } catch (const std::exception&) {
    *bad = true;
  }
  return true;
}

}  // namespace

Eigen::Matrix3d HeikkilaRotation(double rx, double ry, double rz) {
  return (Eigen::AngleAxisd(rz, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(ry, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rx, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

TclcalibCalibration ReadTclcalib(const std::filesystem::path& path,
                                 const TclcalibOptions& options) {
  const std::string where = path.string();
  const std::string text = ReadTextFile(path);
  std::vector<double> v;
  std::istringstream lines(text);
  std::string line;
  int number = 0;
  while (std::getline(lines, line)) {
    ++number;
    double value = 0;
    bool bad = false;
    if (!LineValue(line, &value, &bad)) continue;
    Require(
        !bad, where,
        "line " + std::to_string(number) + " is not a number: '" + line + "'");
    v.push_back(value);
  }
  Require(static_cast<int>(v.size()) >= kValues, where,
          "a tclcalib result has 26 values, this file has " +
              std::to_string(v.size()));
  const double ndx = v[0], ndy = v[1], sx = v[2], sy = v[3], asp = v[4],
               f = v[5];
  Require(ndx >= 1 && ndy >= 1 && ndx <= (1 << 30) && ndy <= (1 << 30) &&
              ndx == std::floor(ndx) && ndy == std::floor(ndy),
          where, "NDX and NDY (values 1, 2) must be whole pixel counts");
  Require(sx > 0 && sy > 0 && asp > 0 && f > 0, where,
          "Sx, Sy, Asp and the focal length (values 3-6) must be positive");
  TclcalibCalibration c;
  Camera& cam = c.camera;
  cam.width = static_cast<int>(ndx);
  cam.height = static_cast<int>(ndy);
  cam.K << f * asp * ndx / sx, 0, v[6], 0, f * ndy / sy, v[7], 0, 0, 1;
  cam.distortion = {v[8] * f * f, v[9] * f * f * f * f, v[10] * f, v[11] * f,
                    0};
  const double to_rad = options.angles_in_degrees ? M_PI / 180 : 1.0;
  c.camera_from_target.linear() =
      HeikkilaRotation(v[23] * to_rad, v[24] * to_rad, v[25] * to_rad);
  c.camera_from_target.translation() = Eigen::Vector3d(v[20], v[21], v[22]);
  return c;
}

void WriteTclcalib(const std::filesystem::path& path,
                   const TclcalibCalibration& c, double pixel_mm) {
  const Camera& cam = c.camera;
  const double sx = cam.width * pixel_mm, sy = cam.height * pixel_mm;
  const double f = cam.K(1, 1) * pixel_mm;
  const double asp = cam.K(0, 0) / cam.K(1, 1);
  const Eigen::Matrix3d& r = c.camera_from_target.linear();
  const double ry = -std::asin(std::clamp(r(2, 0), -1.0, 1.0));
  const double rx = std::atan2(r(2, 1), r(2, 2));
  const double rz = std::atan2(r(1, 0), r(0, 0));
  const Eigen::Vector3d& t = c.camera_from_target.translation();
  const double values[kValues] = {static_cast<double>(cam.width),
                                  static_cast<double>(cam.height),
                                  sx,
                                  sy,
                                  asp,
                                  f,
                                  cam.K(0, 2),
                                  cam.K(1, 2),
                                  cam.distortion[0] / (f * f),
                                  cam.distortion[1] / (f * f * f * f),
                                  cam.distortion[2] / f,
                                  cam.distortion[3] / f,
                                  0,
                                  0,
                                  0,
                                  0,
                                  0,
                                  0,
                                  0,
                                  0,
                                  t.x(),
                                  t.y(),
                                  t.z(),
                                  rx * 180 / M_PI,
                                  ry * 180 / M_PI,
                                  rz * 180 / M_PI};
  const char* names[kValues] = {
      "NDX - [pix] number of pixels in x direction",
      "NDY",
      "Sx - effective CCD chip size in horizontal direction",
      "Sy -",
      "Asp - aspect ratio",
      "Effective focal length",
      "Cx - [pix] principal point",
      "Cy",
      "Rad1 - lens distortion parameters",
      "Rad2",
      "Tan1",
      "Tan2",
      "Inverse lens distortion parameters",
      "",
      "",
      "",
      "",
      "",
      "",
      "",
      "Tx - [mm] Extrinsic parameters",
      "Ty",
      "Tz",
      "Rx [deg]",
      "Ry",
      "Rz"};
  std::string text;
  char buffer[160];
  for (int i = 0; i < kValues; ++i) {
    std::snprintf(buffer, sizeof(buffer), "%.9g # %s\n", values[i], names[i]);
    text += buffer;
  }
  WriteTextFile(path, text);
}

}  // namespace mesoscan
