// A private X server (Xvfb) for display tests: started on a free display
// number (-displayfd), with DISPLAY pointing at it while it lives, and a
// screenshot of what it shows, read back through Xlib. Xlib's macros stay in
// the .cc (its `Success` would break Eigen).
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

#include "mesoscan/util/image.h"

namespace mesoscan {

class Xvfb {
 public:
  // `screens`: one "WxH" per X screen; SDL sees each as a monitor.
  explicit Xvfb(const std::vector<std::string>& screens);
  ~Xvfb();
  Xvfb(const Xvfb&) = delete;
  Xvfb& operator=(const Xvfb&) = delete;

  static bool Found();  // Xvfb is on the PATH
  bool running() const { return !display_.empty(); }

  // The red channel of X screen `screen`'s w x h pixels at (x, y); *grey is
  // false when any pixel's red, green and blue differ.
  Plane<uint8_t> Screenshot(int screen, int x, int y, int w, int h,
                            bool* grey) const;

 private:
  pid_t pid_ = -1;
  std::string display_;
  std::string old_display_;
};

}  // namespace mesoscan
