#include "mesoscan/acquisition/faults.h"

#include <sstream>

#include "mesoscan/util/error.h"
#include "mesoscan/util/parse.h"

namespace mesoscan {
namespace {

struct KindName {
  const char* name;
  FaultKind kind;
};
constexpr KindName kKinds[] = {{"timeout", FaultKind::kTimeout},
                               {"disconnect", FaultKind::kDisconnect},
                               {"wrong-size", FaultKind::kWrongSize},
                               {"black", FaultKind::kBlack},
                               {"saturated", FaultKind::kSaturated},
                               {"display-lost", FaultKind::kDisplayLost}};

// A positive integer of at most 6 digits, or -1.
int PositiveOf(const std::string& s) {
  const int v = ParseCount(s, 999999);
  return v > 0 ? v : -1;
}

}  // namespace

std::vector<Fault> ParseFaults(const std::string& spec) {
  std::vector<Fault> faults;
  std::stringstream in(spec);
  std::string item;
  while (std::getline(in, item, ',')) {
    const std::size_t at = item.find('@');
    auto bad = [&](const std::string& why) {
      throw InputError("--sim-faults: '" + item + "': " + why +
                       " (use KIND@N or KIND@NxK, e.g. disconnect@5x2)");
    };
    if (at == std::string::npos) bad("no @N");
    const std::string name = item.substr(0, at);
    Fault f;
    bool known = false;
    for (const KindName& k : kKinds)
      if (name == k.name) {
        f.kind = k.kind;
        known = true;
      }
    if (!known)
      bad("unknown fault; use timeout, disconnect, wrong-size, black, "
          "saturated or display-lost");
    const std::string when = item.substr(at + 1);
    const std::size_t x = when.find('x');
    f.first = PositiveOf(when.substr(0, x));
    f.count = x == std::string::npos ? 1 : PositiveOf(when.substr(x + 1));
    if (f.first < 0 || f.count < 0) bad("N and K must be positive integers");
    faults.push_back(f);
  }
  return faults;
}

const Fault* FaultAt(const std::vector<Fault>& faults, int call, bool display) {
  for (const Fault& f : faults)
    if ((f.kind == FaultKind::kDisplayLost) == display && call >= f.first &&
        call < f.first + f.count)
      return &f;
  return nullptr;
}

Plane<uint16_t> FaultyCamera::Grab() {
  const Fault* f = FaultAt(faults_, ++calls_, false);
  if (!f) return inner_->Grab();
  switch (f->kind) {
    case FaultKind::kTimeout:
      throw InputError("camera: no photo within its timeout (simulated)");
    case FaultKind::kDisconnect:
      throw InputError("camera: disconnected (simulated)");
    default:
      break;
  }
  Plane<uint16_t> photo = inner_->Grab();
  switch (f->kind) {
    case FaultKind::kWrongSize:
      return Plane<uint16_t>(photo.width() / 2, photo.height() / 2, 1000);
    case FaultKind::kBlack:
      return Plane<uint16_t>(photo.width(), photo.height(), 0);
    default:  // kSaturated
      return Plane<uint16_t>(photo.width(), photo.height(), 65535);
  }
}

std::string FaultyCamera::Describe() const {
  return inner_->Describe() + " with simulated faults";
}

void FaultyDisplay::Show(const std::vector<Plane<uint8_t>>& per_screen) {
  if (FaultAt(faults_, ++calls_, true))
    throw InputError(
        "display: the monitor was disconnected (simulated); reconnect it");
  inner_->Show(per_screen);
}

}  // namespace mesoscan
