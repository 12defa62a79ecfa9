// display.json from `mesoscan measure-display`.
#include "fuzz_common.h"
#include "mesoscan/acquisition/display_check.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace mesoscan;
  const auto path = fuzz::WriteInput(
      "display.json", {reinterpret_cast<const char*>(data), size});
  fuzz::ExpectOnlyInputErrors([&] { ReadDisplayProfile(path); });
  return 0;
}
