// A matrix text file (the thesis's multiplex / demultiplex format).
#include "fuzz_common.h"
#include "mesoscan/illumination/model_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace mesoscan;
  const auto path =
      fuzz::WriteInput("m.txt", {reinterpret_cast<const char*>(data), size});
  fuzz::ExpectOnlyInputErrors([&] { ReadMatrixText(path); });
  return 0;
}
