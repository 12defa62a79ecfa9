add_library(mesoscan_geometry camera.cc setup.cc light_grid.cc default_setups.cc
  tilt_range.cc polygon.cc)
target_link_libraries(mesoscan_geometry
  PUBLIC mesoscan_util Eigen3::Eigen
  PRIVATE mesoscan_io nlohmann_json::nlohmann_json opencv_core opencv_calib3d)

mesoscan_add_test(geometry_test
  SOURCES camera_test.cc setup_test.cc light_grid_test.cc tilt_range_test.cc
  LINKS mesoscan_geometry mesoscan_io)
