add_library(mesoscan_decoding threshold.cc single_source.cc codify.cc
  phase_shift_decode.cc)
target_link_libraries(mesoscan_decoding
  PUBLIC mesoscan_illumination mesoscan_util Eigen3::Eigen)

mesoscan_add_test(decoding_test
  SOURCES threshold_test.cc single_source_test.cc codify_test.cc
    phase_shift_decode_test.cc
  LINKS mesoscan_decoding)
