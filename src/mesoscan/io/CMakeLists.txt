add_library(mesoscan_io npy.cc image_io.cc normal_map_io.cc capture_manifest.cc
  json_file.cc)
target_link_libraries(mesoscan_io
  PUBLIC mesoscan_util Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE opencv_core opencv_imgproc opencv_imgcodecs)

mesoscan_add_test(io_test
  SOURCES npy_test.cc image_io_test.cc normal_map_io_test.cc capture_manifest_test.cc
    json_file_test.cc
  LINKS mesoscan_io opencv_core opencv_imgcodecs)
