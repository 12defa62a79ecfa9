#include "mesoscan/acquisition/sdl_display.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <random>

#include "mesoscan/acquisition/xvfb_test_util.h"
#include "mesoscan/geometry/default_setups.h"
#include "mesoscan/util/error.h"

namespace mesoscan {
namespace {

// Screens of the given sizes (the geometry does not matter to the display).
mesoscan::Setup SetupWithScreens(const std::vector<std::pair<int, int>>& px) {
  TwoScreenOptions o;
  o.camera_width = 32;
  o.camera_height = 24;
  mesoscan::Setup setup = MakeTwoScreenSetup(o);
  setup.screens.resize(px.size(), setup.screens[0]);
  for (std::size_t i = 0; i < px.size(); ++i) {
    setup.screens[i].width_px = px[i].first;
    setup.screens[i].height_px = px[i].second;
  }
  return setup;
}

Plane<uint8_t> RandomPattern(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  Plane<uint8_t> p(w, h);
  for (std::size_t i = 0; i < p.size(); ++i) p.data()[i] = rng() & 255;
  return p;
}

long Differences(const Plane<uint8_t>& a, const Plane<uint8_t>& b) {
  long n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) n += a.data()[i] != b.data()[i];
  return n;
}

#define REQUIRE_XVFB(x)                                            \
  if (!Xvfb::Found()) GTEST_SKIP() << "Xvfb not installed (xvfb)"; \
  ASSERT_TRUE((x).running()) << "Xvfb did not start"

// Random grey noise is the hardest pattern for 1:1 mapping: any scaling,
// filtering, offset or colour conversion changes pixels.
TEST(SdlDisplayTest, ShowsEveryPatternPixelUnchanged) {
  Xvfb x({"320x200"});
  REQUIRE_XVFB(x);
  SdlDisplay display(SetupWithScreens({{320, 200}}), SdlDisplayOptions{});
  EXPECT_NE(display.Describe().find("320x200"), std::string::npos);
  for (unsigned seed : {1u, 2u}) {
    std::vector<Plane<uint8_t>> shown;
    shown.push_back(RandomPattern(320, 200, seed));
    display.Show(shown);
    bool grey = false;
    const Plane<uint8_t> shot = x.Screenshot(0, 0, 0, 320, 200, &grey);
    EXPECT_TRUE(grey);
    EXPECT_EQ(Differences(shot, shown[0]), 0) << "seed " << seed;
  }
  EXPECT_FALSE(display.StopRequested());
}

// Xvfb cannot emulate two monitors of one desktop for SDL 2.26 (its RandR
// has one output; separate X screens share coordinates), so the mapping of
// several screens is tested through its errors and ListMonitors only.
TEST(SdlDisplayTest, ListsTheMonitor) {
  Xvfb x({"320x200"});
  REQUIRE_XVFB(x);
  const std::vector<MonitorInfo> monitors = ListMonitors();
  ASSERT_EQ(monitors.size(), 1u);
  EXPECT_EQ(monitors[0].width, 320);
  EXPECT_EQ(monitors[0].height, 200);
}

TEST(SdlDisplayTest, RefusesAMonitorOfAnotherSize) {
  Xvfb x({"320x200"});
  REQUIRE_XVFB(x);
  try {
    SdlDisplay display(SetupWithScreens({{300, 200}}), SdlDisplayOptions{});
    FAIL() << "a 300x200 screen was shown on a 320x200 monitor";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("monitor 0 is 320x200"),
              std::string::npos)
        << e.what();
  }
  // A second screen with no monitor for it.
  EXPECT_THROW(SdlDisplay(SetupWithScreens({{320, 200}, {320, 200}}),
                          SdlDisplayOptions{}),
               InputError);
  SdlDisplayOptions wrong_count;
  wrong_count.monitors = {0, 1};
  EXPECT_THROW(SdlDisplay(SetupWithScreens({{320, 200}}), wrong_count),
               InputError);
}

// With no X11 or Wayland session SDL picks its offscreen driver (a fake
// 1024x768 monitor): that must count as no display, not as a monitor.
TEST(SdlDisplayTest, NoDisplayIsAClearError) {
  std::vector<std::pair<std::string, std::string>> saved;
  for (const char* name : {"DISPLAY", "WAYLAND_DISPLAY", "SDL_VIDEODRIVER"}) {
    if (const char* v = std::getenv(name)) saved.push_back({name, v});
    unsetenv(name);
  }
  for (const std::pair<int, int>& size :
       {std::pair<int, int>{320, 200}, std::pair<int, int>{1024, 768}}) {
    try {
      SdlDisplay display(SetupWithScreens({size}), SdlDisplayOptions{});
      ADD_FAILURE() << "opened a display with no X or Wayland server";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("no screen to show patterns on"),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_THROW(ListMonitors(), InputError);
  for (const auto& [name, value] : saved)
    setenv(name.c_str(), value.c_str(), 1);
}

}  // namespace
}  // namespace mesoscan
