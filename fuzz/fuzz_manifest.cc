// A capture folder's manifest.json.
#include "fuzz_common.h"
#include "mesoscan/io/capture_manifest.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace mesoscan;
  fuzz::WriteInput("manifest.json",
                   {reinterpret_cast<const char*>(data), size});
  fuzz::ExpectOnlyInputErrors([&] { ReadCaptureManifest(fuzz::ScratchDir()); });
  return 0;
}
