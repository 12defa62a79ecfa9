#include "mesoscan/acquisition/xvfb_test_util.h"

#include <X11/Xlib.h>
#include <X11/Xutil.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>

extern char** environ;

namespace mesoscan {

Xvfb::Xvfb(const std::vector<std::string>& screens) {
  if (!Found()) return;
  int fds[2];
  if (pipe(fds) != 0) return;
  // -noreset: by default the server resets when its last client leaves,
  // and a command connecting during the reset finds no display.
  std::vector<std::string> args = {
      "Xvfb",      "-displayfd", std::to_string(fds[1]),
      "-nolisten", "tcp",        "-noreset"};
  for (std::size_t i = 0; i < screens.size(); ++i) {
    args.push_back("-screen");
    args.push_back(std::to_string(i));
    args.push_back(screens[i] + "x24");
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  const int rc =
      posix_spawnp(&pid_, "Xvfb", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);
  if (rc != 0) {
    close(fds[0]);
    pid_ = -1;
    return;
  }
  std::string number;  // -displayfd writes it once the server is ready
  char c;
  while (read(fds[0], &c, 1) == 1 && c != '\n') number += c;
  close(fds[0]);
  if (number.empty()) return;
  display_ = ":" + number;
  if (const char* old = std::getenv("DISPLAY")) old_display_ = old;
  setenv("DISPLAY", display_.c_str(), 1);
  setenv("SDL_VIDEODRIVER", "x11", 1);  // never another driver's monitors
}

Xvfb::~Xvfb() {
  if (pid_ > 0) {
    kill(pid_, SIGTERM);
    waitpid(pid_, nullptr, 0);
  }
  unsetenv("SDL_VIDEODRIVER");
  if (old_display_.empty())
    unsetenv("DISPLAY");
  else
    setenv("DISPLAY", old_display_.c_str(), 1);
}

bool Xvfb::Found() { return std::system("command -v Xvfb >/dev/null") == 0; }

Plane<uint8_t> Xvfb::Screenshot(int screen, int x, int y, int w, int h,
                                bool* grey) const {
  Plane<uint8_t> out(w, h, 0);
  *grey = false;
  ::Display* dpy = XOpenDisplay(display_.c_str());
  if (!dpy) return out;
  XImage* img =
      XGetImage(dpy, RootWindow(dpy, screen), x, y, w, h, AllPlanes, ZPixmap);
  if (img) {
    *grey = true;
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < w; ++c) {
        const unsigned long p = XGetPixel(img, c, r);
        const unsigned long red = (p >> 16) & 255, green = (p >> 8) & 255,
                            blue = p & 255;
        out(c, r) = static_cast<uint8_t>(red);
        if (red != green || green != blue) *grey = false;
      }
    XDestroyImage(img);
  }
  XCloseDisplay(dpy);
  return out;
}

}  // namespace mesoscan
