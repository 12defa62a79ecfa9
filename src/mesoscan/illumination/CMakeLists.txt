add_library(mesoscan_illumination model.cc demultiplex.cc model_io.cc patterns.cc
  phase_shift.cc screen_light.cc)
target_link_libraries(mesoscan_illumination
  PUBLIC mesoscan_geometry mesoscan_util Eigen3::Eigen
  PRIVATE mesoscan_io pugixml::pugixml nlohmann_json::nlohmann_json)

mesoscan_add_test(illumination_test
  SOURCES model_test.cc demultiplex_test.cc model_io_test.cc patterns_test.cc
    phase_shift_test.cc
  LINKS mesoscan_illumination mesoscan_io)
