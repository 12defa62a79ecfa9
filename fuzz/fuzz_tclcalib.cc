// tclcalib camera calibration files (the thesis's calibration tool).
#include "fuzz_common.h"
#include "mesoscan/calibration/tclcalib.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace mesoscan;
  const auto path = fuzz::WriteInput(
      "calib.txt", {reinterpret_cast<const char*>(data), size});
  fuzz::ExpectOnlyInputErrors([&] { ReadTclcalib(path); });
  return 0;
}
