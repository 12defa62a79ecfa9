// setup.json: camera, screens (flat or with a measured shape), the display
// response, the sample plane.
#include "fuzz_common.h"
#include "mesoscan/geometry/setup.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace mesoscan;
  const auto path = fuzz::WriteInput(
      "setup.json", {reinterpret_cast<const char*>(data), size});
  fuzz::ExpectOnlyInputErrors([&] {
    const Setup setup = ReadSetup(path);
    setup.Check();
  });
  return 0;
}
