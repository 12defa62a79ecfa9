// .npy arrays (normal maps, height maps).
#include "fuzz_common.h"
#include "mesoscan/util/check.h"
#include "mesoscan/io/npy.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace mesoscan;
  const auto path =
      fuzz::WriteInput("a.npy", {reinterpret_cast<const char*>(data), size});
  fuzz::ExpectOnlyInputErrors([&] {
    const NpyArray a = ReadNpy(path);
    std::size_t n = 1;
    for (std::size_t d : a.shape) n *= d;
    MESO_CHECK(n == a.values.size());
  });
  return 0;
}
