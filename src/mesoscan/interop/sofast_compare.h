// mesoscan's recovery of an imported SOFAST capture against OpenCSP's own
// processing of the same measurement (its HDF5 results file): coverage of
// its processed pixels, decoded screen positions, and normals with its facet
// pose and with mesoscan's.
#pragma once

#include <filesystem>
#include <string>

#include "mesoscan/recovery/capture_recovery.h"

namespace mesoscan {

struct SofastComparison {
  long reference_pixels = 0;  // OpenCSP's processed pixels
  long covered = 0;           // ... of them with a mesoscan normal
  long extra = 0;             // mesoscan normals outside them
  // |mesoscan's screen point - OpenCSP's| over the covered pixels (mm).
  double screen_median_mm = 0, screen_p95_mm = 0;
  // Normal angle to OpenCSP's (camera frame, mrad): with its facet pose as
  // the sample plane, and with mesoscan's own.
  double normal_mean_mrad = 0, normal_median_mrad = 0, normal_p95_mrad = 0;
  double own_mean_mrad = 0, own_median_mrad = 0, own_p95_mrad = 0;
  // mesoscan's plane against OpenCSP's fitted facet plane: normal angle
  // (mrad) and the distance between their points along OpenCSP's normal
  // (mm).
  double plane_angle_mrad = 0, plane_offset_mm = 0;
  std::string display_model;
};

// Recovers `capture_dir` (as `mesoscan recover` does, with `options`) once
// as imported and once with OpenCSP's fitted facet plane, and compares both
// with `expected_h5` (OpenCSP's DataSofastCalculation). Throws InputError
// naming the file for a results file that lacks a dataset or does not fit
// the capture.
SofastComparison CompareWithSofast(const std::filesystem::path& capture_dir,
                                   const std::filesystem::path& expected_h5,
                                   const RecoverOptions& options);

// The comparison as a Markdown table row (FormatSofastHeader gives the
// header).
std::string FormatSofastHeader();
std::string FormatSofastRow(const SofastComparison& c);

}  // namespace mesoscan
