add_library(mesoscan_cli
  command.cc options.cc run_demo.cc run_model.cc run_patterns.cc run_simulate.cc
  run_recover.cc run_merge.cc run_filter.cc run_evaluate.cc run_experiments.cc run_setup.cc
  run_calibrate.cc run_integrate.cc run_capture.cc run_display.cc run_import.cc
  run_sample.cc)
target_link_libraries(mesoscan_cli
  PUBLIC mesoscan_interop mesoscan_acquisition mesoscan_calibration mesoscan_evaluation mesoscan_surface mesoscan_recovery mesoscan_simulation mesoscan_illumination
         mesoscan_geometry mesoscan_io mesoscan_util
  PRIVATE CLI11::CLI11)

add_executable(mesoscan main.cc)
target_link_libraries(mesoscan PRIVATE mesoscan_cli)
install(TARGETS mesoscan RUNTIME DESTINATION bin)

find_package(X11 REQUIRED)
mesoscan_add_test(cli_test
  SOURCES cli_test.cc ../acquisition/xvfb_test_util.cc
  LINKS mesoscan_cli X11::X11)
if(MESOSCAN_BUILD_TESTS)
  target_compile_definitions(cli_test PRIVATE
    MESOSCAN_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
endif()
