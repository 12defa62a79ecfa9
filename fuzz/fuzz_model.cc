// A model XML file with its multiplex and demultiplex matrix files
// (s.txt, t.txt): coded, SINGLE and PHASESHIFT models.
#include "fuzz_common.h"
#include "mesoscan/illumination/model_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace mesoscan;
  const auto parts = fuzz::SplitInput(data, size, 3);
  fuzz::WriteInput("s.txt", parts[1]);
  fuzz::WriteInput("t.txt", parts[2]);
  const auto path = fuzz::WriteInput("model.xml", parts[0]);
  fuzz::ExpectOnlyInputErrors([&] {
    const Model model = ReadModel(path);
    model.Check();  // what was read is a model the rest of mesoscan accepts
  });
  return 0;
}
