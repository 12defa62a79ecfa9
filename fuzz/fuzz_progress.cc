// progress.json of an unfinished capture (read when it resumes).
#include "fuzz_common.h"
#include "mesoscan/acquisition/capture.h"
#include "mesoscan/illumination/model.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace mesoscan;
  static const Model model = CreateModel(ModelType::kGray, 8, 8);
  const auto path = fuzz::WriteInput(
      "progress.json", {reinterpret_cast<const char*>(data), size});
  fuzz::ExpectOnlyInputErrors([&] { ReadCaptureProgress(path, model); });
  return 0;
}
