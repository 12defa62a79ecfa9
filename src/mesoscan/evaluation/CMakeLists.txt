add_library(mesoscan_evaluation metrics.cc experiments.cc visualize.cc
  setup_figure.cc result_folder.cc
  model_comparison.cc
  calibration_experiments.cc)
target_link_libraries(mesoscan_evaluation
  PUBLIC mesoscan_surface mesoscan_recovery mesoscan_simulation mesoscan_decoding mesoscan_geometry mesoscan_io mesoscan_util
  PRIVATE mesoscan_calibration opencv_core opencv_imgproc)

mesoscan_add_test(evaluation_test
  SOURCES metrics_test.cc result_folder_test.cc experiments_test.cc calibration_experiments_test.cc
  LINKS mesoscan_evaluation)
