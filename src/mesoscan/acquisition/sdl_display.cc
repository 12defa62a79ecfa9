#include "mesoscan/acquisition/sdl_display.h"

#include <SDL.h>

#include <cstdint>

#include "mesoscan/util/check.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/sanitizer.h"

namespace mesoscan {
namespace {

// SDL's video subsystem, initialised once per object that needs it.
// With no X11 or Wayland session SDL falls back to drivers that show
// nothing (offscreen, dummy); a scan through them would photograph a dark
// screen, so they count as no display.
void InitVideo() {
  const auto fail = [](const std::string& why) {
    return InputError("display: no screen to show patterns on (" + why +
                      "); run inside a desktop session or set DISPLAY, or "
                      "use --display none with a simulated or recorded "
                      "camera");
  };
  int rc = 0;
  {
    const ThirdPartyInit third_party;  // SDL's drivers keep what they load
    rc = SDL_InitSubSystem(SDL_INIT_VIDEO);
  }
  if (rc != 0) throw fail(std::string("SDL: ") + SDL_GetError());
  const std::string driver =
      SDL_GetCurrentVideoDriver() ? SDL_GetCurrentVideoDriver() : "";
  if (driver == "offscreen" || driver == "dummy" || driver == "evdev") {
    SDL_QuitSubSystem(SDL_INIT_VIDEO);
    throw fail("SDL found only its '" + driver + "' driver");
  }
}

std::string Size(int w, int h) {
  return std::to_string(w) + "x" + std::to_string(h);
}

}  // namespace

struct SdlDisplay::Window {
  SDL_Window* window = nullptr;
  SDL_Renderer* renderer = nullptr;
  SDL_Texture* texture = nullptr;
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // the grey pattern as RGB24 rows
};

std::vector<MonitorInfo> ListMonitors() {
  InitVideo();
  std::vector<MonitorInfo> out;
  const int n = SDL_GetNumVideoDisplays();
  for (int i = 0; i < n; ++i) {
    SDL_Rect r;
    if (SDL_GetDisplayBounds(i, &r) != 0) continue;
    const char* name = SDL_GetDisplayName(i);
    out.push_back({i, name ? name : "", r.x, r.y, r.w, r.h});
  }
  SDL_QuitSubSystem(SDL_INIT_VIDEO);
  return out;
}

void SdlDisplayOptions::Check() const {
  for (int m : monitors) Require(m >= 0, "--monitors", "indices must be >= 0");
}

SdlDisplay::SdlDisplay(const Setup& setup, const SdlDisplayOptions& options) {
  options.Check();
  const int screens = static_cast<int>(setup.screens.size());
  Require(
      options.monitors.empty() ||
          static_cast<int>(options.monitors.size()) == screens,
      "--monitors",
      "give one monitor per setup screen (" + std::to_string(screens) + ")");
  // SDL's drivers (X11, GL, D-Bus) keep what windows and renderers load.
  const ThirdPartyInit third_party;
  InitVideo();
  video_ = true;
  SDL_SetHint(SDL_HINT_RENDER_SCALE_QUALITY, "0");  // nearest, never blur
  SDL_SetHint(SDL_HINT_VIDEO_MINIMIZE_ON_FOCUS_LOSS, "0");
  SDL_ShowCursor(SDL_DISABLE);
  const int monitors = SDL_GetNumVideoDisplays();
  windows_.resize(screens);
  try {
    for (int s = 0; s < screens; ++s) {
      const Screen& screen = setup.screens[s];
      const int m = options.monitors.empty() ? s : options.monitors[s];
      Require(m < monitors, "display",
              "setup screen " + std::to_string(s) + " ('" + screen.name +
                  "') needs monitor " + std::to_string(m) + " but SDL sees " +
                  std::to_string(monitors) +
                  " (mesoscan display --list shows them)");
      SDL_Rect r;
      MESO_CHECK(SDL_GetDisplayBounds(m, &r) == 0);
      Require(r.w == screen.width_px && r.h == screen.height_px, "display",
              "monitor " + std::to_string(m) + " is " + Size(r.w, r.h) +
                  " but setup screen " + std::to_string(s) + " ('" +
                  screen.name + "') is " +
                  Size(screen.width_px, screen.height_px) +
                  "; set the monitor to its native resolution at 100 % "
                  "scaling, or pick another with --monitors");
      Window& w = windows_[s];
      w.width = r.w;
      w.height = r.h;
      w.rgb.assign(static_cast<std::size_t>(r.w) * r.h * 3, 0);
      w.window = SDL_CreateWindow("mesoscan", SDL_WINDOWPOS_CENTERED_DISPLAY(m),
                                  SDL_WINDOWPOS_CENTERED_DISPLAY(m), r.w, r.h,
                                  SDL_WINDOW_BORDERLESS |
                                      SDL_WINDOW_FULLSCREEN_DESKTOP |
                                      SDL_WINDOW_ALWAYS_ON_TOP);
      Require(w.window != nullptr, "display",
              std::string("cannot open a window: ") + SDL_GetError());
      const Uint32 vsync = options.vsync ? SDL_RENDERER_PRESENTVSYNC : 0;
      w.renderer =
          SDL_CreateRenderer(w.window, -1, SDL_RENDERER_ACCELERATED | vsync);
      if (!w.renderer)  // no GPU (remote desktops, Xvfb): draw on the CPU
        w.renderer = SDL_CreateRenderer(w.window, -1, SDL_RENDERER_SOFTWARE);
      Require(w.renderer != nullptr, "display",
              std::string("cannot draw in a window: ") + SDL_GetError());
      int ow = 0, oh = 0;
      SDL_GetRendererOutputSize(w.renderer, &ow, &oh);
      Require(ow == r.w && oh == r.h, "display",
              "monitor " + std::to_string(m) + " draws " + Size(ow, oh) +
                  " pixels for a " + Size(r.w, r.h) +
                  " desktop (high-DPI scaling); set the desktop scale to 100 "
                  "%");
      w.texture = SDL_CreateTexture(w.renderer, SDL_PIXELFORMAT_RGB24,
                                    SDL_TEXTUREACCESS_STREAMING, r.w, r.h);
      Require(w.texture != nullptr, "display",
              std::string("cannot create a texture: ") + SDL_GetError());
      SDL_RendererInfo info;
      SDL_GetRendererInfo(w.renderer, &info);
      const char* name = SDL_GetDisplayName(m);
      description_ +=
          (s ? "; " : "") + std::string("screen ") + std::to_string(s) +
          " on monitor " + std::to_string(m) + " '" + (name ? name : "") +
          "' " + Size(r.w, r.h) + " at (" + std::to_string(r.x) + "," +
          std::to_string(r.y) + "), renderer " + info.name +
          ((info.flags & SDL_RENDERER_PRESENTVSYNC) ? ", vsync" : ", no vsync");
    }
  } catch (...) {
    Close();
    throw;
  }
}

SdlDisplay::~SdlDisplay() { Close(); }

void SdlDisplay::Close() {
  const ThirdPartyInit third_party;  // the drivers unload here
  for (Window& w : windows_) {
    if (w.texture) SDL_DestroyTexture(w.texture);
    if (w.renderer) SDL_DestroyRenderer(w.renderer);
    if (w.window) SDL_DestroyWindow(w.window);
    w = Window();
  }
  windows_.clear();
  if (video_) {
    SDL_ShowCursor(SDL_ENABLE);
    SDL_QuitSubSystem(SDL_INIT_VIDEO);
    video_ = false;
  }
}

void SdlDisplay::Show(const std::vector<Plane<uint8_t>>& per_screen) {
  MESO_CHECK(per_screen.size() == windows_.size());
  StopRequested();  // reads the events, a lost monitor among them
  Require(!lost_, "display",
          "a monitor was disconnected during the scan; reconnect it and run "
          "the same command again to resume");
  const ThirdPartyInit third_party;  // GL drivers allocate on first use
  for (std::size_t s = 0; s < windows_.size(); ++s) {
    Window& w = windows_[s];
    const Plane<uint8_t>& p = per_screen[s];
    MESO_CHECK(p.width() == w.width && p.height() == w.height);
    for (std::size_t i = 0; i < p.size(); ++i)
      w.rgb[3 * i] = w.rgb[3 * i + 1] = w.rgb[3 * i + 2] = p.data()[i];
    SDL_UpdateTexture(w.texture, nullptr, w.rgb.data(), 3 * w.width);
  }
  // Two presents: with vsync the second returns once the first is on screen.
  for (int pass = 0; pass < 2; ++pass)
    for (Window& w : windows_) {
      SDL_RenderCopy(w.renderer, w.texture, nullptr, nullptr);
      SDL_RenderPresent(w.renderer);
    }
  StopRequested();  // keep the windows responsive
}

bool SdlDisplay::StopRequested() {
  SDL_Event e;
  while (SDL_PollEvent(&e)) {
    if (e.type == SDL_QUIT) stop_ = true;
    // Any monitor: SDL renumbers the rest, and windows may move with them.
    if (e.type == SDL_DISPLAYEVENT &&
        e.display.event == SDL_DISPLAYEVENT_DISCONNECTED)
      lost_ = true;
    if (e.type == SDL_WINDOWEVENT && e.window.event == SDL_WINDOWEVENT_CLOSE)
      stop_ = true;
    if (e.type == SDL_KEYDOWN &&
        (e.key.keysym.sym == SDLK_ESCAPE || e.key.keysym.sym == SDLK_q))
      stop_ = true;
  }
  return stop_;
}

std::string SdlDisplay::Describe() const { return "SDL2: " + description_; }

}  // namespace mesoscan
