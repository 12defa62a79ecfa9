find_package(SDL2 REQUIRED)
find_package(X11 REQUIRED)

add_library(mesoscan_acquisition devices.cc capture.cc sdl_display.cc)
target_link_libraries(mesoscan_acquisition
  PUBLIC mesoscan_simulation mesoscan_illumination mesoscan_geometry mesoscan_io mesoscan_util
  PRIVATE nlohmann_json::nlohmann_json SDL2::SDL2)

mesoscan_add_test(acquisition_test
  SOURCES capture_test.cc sdl_display_test.cc xvfb_test_util.cc
  LINKS mesoscan_acquisition mesoscan_recovery X11::X11)
