// Photos and masks through mesoscan's image IO (OpenCV's decoders): 8- and
// 16-bit, grey, RGB and RGBA, any size, truncated.
#include "fuzz_common.h"
#include "mesoscan/util/check.h"
#include "mesoscan/io/image_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace mesoscan;
  const auto path = fuzz::WriteInput(
      "photo.png", {reinterpret_cast<const char*>(data), size});
  fuzz::ExpectOnlyInputErrors([&] {
    int w = 0, h = 0;
    ReadImageSize(path, &w, &h);
    const Plane<uint16_t> intensity = ReadIntensity(path);
    MESO_CHECK(intensity.width() == w && intensity.height() == h);
  });
  fuzz::ExpectOnlyInputErrors([&] { ReadMask(path); });
  fuzz::ExpectOnlyInputErrors([&] {
    int w = 0, h = 0;
    std::vector<uint16_t> rgb;
    ReadRgb16(path, &w, &h, &rgb);
    MESO_CHECK(rgb.size() == std::size_t(3) * w * h);
  });
  return 0;
}
