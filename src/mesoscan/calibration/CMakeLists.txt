add_library(mesoscan_calibration
  target.cc cv_helpers.cc camera_calibration.cc synthetic_photos.cc tclcalib.cc
  least_squares.cc mirror_calibration.cc screen_code.cc ball_calibration.cc
  opencv_storage.cc)
target_link_libraries(mesoscan_calibration
  PUBLIC mesoscan_geometry mesoscan_util Eigen3::Eigen opencv_core
  PRIVATE mesoscan_io nlohmann_json::nlohmann_json pugixml::pugixml opencv_imgproc
          opencv_imgcodecs opencv_calib3d opencv_aruco)

mesoscan_add_test(calibration_test
  SOURCES camera_calibration_test.cc opencv_storage_test.cc
  LINKS mesoscan_calibration mesoscan_io opencv_core opencv_imgcodecs)
target_compile_definitions(calibration_test PRIVATE
  MESOSCAN_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")

mesoscan_add_test(tclcalib_test SOURCES tclcalib_test.cc LINKS mesoscan_calibration)

mesoscan_add_test(mirror_calibration_test
  SOURCES mirror_calibration_test.cc
  LINKS mesoscan_calibration mesoscan_io opencv_imgproc)

mesoscan_add_test(ball_calibration_test
  SOURCES ball_calibration_test.cc
  LINKS mesoscan_calibration)
