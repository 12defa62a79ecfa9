add_library(mesoscan_decoding threshold.cc single_source.cc codify.cc
  phase_axis.cc phase_shift_decode.cc photo_linearisation.cc)
# The phase fits' row loops vectorise only when sqrt need not set errno and
# selects may evaluate both sides (nothing here reads errno or FP traps).
set_source_files_properties(phase_axis.cc phase_shift_decode.cc
  photo_linearisation.cc
  PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
target_link_libraries(mesoscan_decoding
  PUBLIC mesoscan_illumination mesoscan_util Eigen3::Eigen)

mesoscan_add_test(decoding_test
  SOURCES threshold_test.cc single_source_test.cc codify_test.cc
    phase_axis_test.cc phase_shift_decode_test.cc photo_linearisation_test.cc
  LINKS mesoscan_decoding)
