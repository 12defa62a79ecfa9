add_library(mesoscan_simulation samples.cc renderer.cc simulated_capture.cc)
target_link_libraries(mesoscan_simulation
  PUBLIC mesoscan_illumination mesoscan_geometry mesoscan_io mesoscan_util Eigen3::Eigen)

mesoscan_add_test(simulation_test
  SOURCES samples_test.cc renderer_test.cc
  LINKS mesoscan_simulation)
