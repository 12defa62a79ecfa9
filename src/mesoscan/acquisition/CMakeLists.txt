add_library(mesoscan_acquisition devices.cc capture.cc)
target_link_libraries(mesoscan_acquisition
  PUBLIC mesoscan_simulation mesoscan_illumination mesoscan_geometry mesoscan_io mesoscan_util
  PRIVATE nlohmann_json::nlohmann_json)

mesoscan_add_test(acquisition_test
  SOURCES capture_test.cc
  LINKS mesoscan_acquisition mesoscan_recovery)
