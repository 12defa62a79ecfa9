// Fault injection for dry runs and tests: a camera and a display that fail
// on schedule the way hardware does, so that a capture's handling of each
// fault can be shown without the hardware. `capture --camera sim
// --sim-faults SPEC` wraps the simulated camera and its display in these.
//
// SPEC: comma-separated KIND@N or KIND@NxK, N the 1-based count of the
// camera's photos (of the display's images for display-lost), K how many in
// a row (1 unless given). Kinds:
//   timeout       the photo never arrives (Grab throws)
//   disconnect    the camera is gone for K photos, then back (reconnected)
//   wrong-size    a photo of half the camera's size
//   black         an all-black photo (a dropped frame)
//   saturated     a photo with every pixel at full scale
//   display-lost  the monitor disappears (Show throws)
#pragma once

#include <string>
#include <vector>

#include "mesoscan/acquisition/devices.h"

namespace mesoscan {

enum class FaultKind {
  kTimeout,
  kDisconnect,
  kWrongSize,
  kBlack,
  kSaturated,
  kDisplayLost
};

struct Fault {
  FaultKind kind = FaultKind::kTimeout;
  int first = 1;  // 1-based call it starts at
  int count = 1;  // calls in a row
};

// Throws InputError naming `--sim-faults` for a malformed SPEC.
std::vector<Fault> ParseFaults(const std::string& spec);

// The fault of kind `display` (true: display-lost, false: the camera's) at
// 1-based call `call`, or nullptr.
const Fault* FaultAt(const std::vector<Fault>& faults, int call, bool display);

// Passes photos through from `inner`, except where a fault is scheduled.
class FaultyCamera : public Camera16 {
 public:
  FaultyCamera(Camera16* inner, std::vector<Fault> faults)
      : inner_(inner), faults_(std::move(faults)) {}
  Plane<uint16_t> Grab() override;
  std::string Describe() const override;
  double SetExposure(double relative) override {
    return inner_->SetExposure(relative);
  }
  int calls() const { return calls_; }

 private:
  Camera16* inner_;
  std::vector<Fault> faults_;
  int calls_ = 0;
};

// Passes images on to `inner`, except that a display-lost fault throws.
class FaultyDisplay : public Display {
 public:
  FaultyDisplay(Display* inner, std::vector<Fault> faults)
      : inner_(inner), faults_(std::move(faults)) {}
  void Show(const std::vector<Plane<uint8_t>>& per_screen) override;
  bool StopRequested() override { return inner_->StopRequested(); }
  std::string Describe() const override { return inner_->Describe(); }

 private:
  Display* inner_;
  std::vector<Fault> faults_;
  int calls_ = 0;
};

}  // namespace mesoscan
