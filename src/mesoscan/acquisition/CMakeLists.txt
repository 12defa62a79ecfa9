find_package(SDL2 REQUIRED)
find_package(X11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(GPHOTO2 REQUIRED IMPORTED_TARGET libgphoto2)

add_library(mesoscan_acquisition devices.cc capture.cc exposure.cc display_check.cc
  sdl_display.cc video_camera.cc gphoto2_camera.cc rig.cc faults.cc)
target_link_libraries(mesoscan_acquisition
  PUBLIC mesoscan_simulation mesoscan_illumination mesoscan_geometry mesoscan_io mesoscan_util
  PRIVATE nlohmann_json::nlohmann_json SDL2::SDL2 PkgConfig::GPHOTO2 opencv_core
    opencv_imgproc opencv_videoio)

mesoscan_add_test(acquisition_test
  SOURCES capture_test.cc sdl_display_test.cc xvfb_test_util.cc
    camera_test.cc exposure_test.cc faults_test.cc
  LINKS mesoscan_acquisition mesoscan_recovery X11::X11 opencv_core
    opencv_imgcodecs opencv_videoio)
