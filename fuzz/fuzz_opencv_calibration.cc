// OpenCV FileStorage calibration files (calibrate import-opencv), XML or
// YAML (the first bytes decide).
#include "fuzz_common.h"
#include "mesoscan/calibration/camera_calibration.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace mesoscan;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const bool xml = bytes.substr(0, 5) == "<?xml";
  const auto path = fuzz::WriteInput(xml ? "camera.xml" : "camera.yml", bytes);
  fuzz::ExpectOnlyInputErrors([&] { ReadOpenCvCalibration(path); });
  return 0;
}
