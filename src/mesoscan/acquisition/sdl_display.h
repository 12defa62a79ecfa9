// The real display: one borderless full-screen SDL2 window per setup screen,
// each on its own monitor, showing pattern pixels 1:1 (no scaling, no
// filtering, no colour management: grey v is sent as RGB (v, v, v)).
#pragma once

#include <string>
#include <vector>

#include "mesoscan/acquisition/devices.h"
#include "mesoscan/geometry/setup.h"

namespace mesoscan {

struct MonitorInfo {
  int index = 0;  // SDL display index (--monitors)
  std::string name;
  int x = 0, y = 0;  // position on the desktop
  int width = 0, height = 0;
};

// The monitors SDL sees; throws InputError when there is no video device
// (no X11/Wayland session, DISPLAY unset).
std::vector<MonitorInfo> ListMonitors();

struct SdlDisplayOptions {
  // SDL monitor index per setup screen; empty: screen i on monitor i.
  std::vector<int> monitors;
  // Present with vsync, twice per pattern, so that when Show returns the
  // pattern has been scanned out at least once (LCD settling is separate).
  bool vsync = true;
  void Check() const;  // throws InputError
};

class SdlDisplay : public Display {
 public:
  // Opens the windows. Throws InputError when there is no display, a screen
  // has no monitor, or a monitor's size differs from its setup screen's
  // (desktop scaling would break the 1:1 pixel mapping).
  SdlDisplay(const Setup& setup, const SdlDisplayOptions& options);
  ~SdlDisplay() override;
  SdlDisplay(const SdlDisplay&) = delete;
  SdlDisplay& operator=(const SdlDisplay&) = delete;

  void Show(const std::vector<Plane<uint8_t>>& per_screen) override;
  // Escape, q or closing a window ask the capture to stop (resumable).
  bool StopRequested() override;
  std::string Describe() const override;

 private:
  struct Window;
  void Close();
  std::vector<Window> windows_;
  bool video_ = false;  // SDL's video subsystem is ours to quit
  bool stop_ = false;
  bool lost_ = false;  // a monitor was disconnected: Show throws
  std::string description_;
};

}  // namespace mesoscan
