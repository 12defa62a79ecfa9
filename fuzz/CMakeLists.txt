# libFuzzer targets, one per reader of user files; scripts/fuzz.sh runs one.
# Each target's seeds and regression inputs (fuzz/corpus/TARGET) also run
# once as a test of this build, so a fixed finding stays fixed.
function(mesoscan_add_fuzzer name)
  add_executable(${name} ${name}.cc fuzz_common.cc)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  if(MESOSCAN_BUILD_TESTS)
    add_test(NAME ${name}.corpus
      COMMAND ${name} -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    set_tests_properties(${name}.corpus PROPERTIES SKIP_RETURN_CODE 77)
  endif()
endfunction()

mesoscan_add_fuzzer(fuzz_model mesoscan_illumination)
mesoscan_add_fuzzer(fuzz_matrix mesoscan_illumination)
mesoscan_add_fuzzer(fuzz_setup mesoscan_geometry)
mesoscan_add_fuzzer(fuzz_manifest mesoscan_io)
mesoscan_add_fuzzer(fuzz_display_profile mesoscan_acquisition)
mesoscan_add_fuzzer(fuzz_progress mesoscan_acquisition)
mesoscan_add_fuzzer(fuzz_npy mesoscan_io)
mesoscan_add_fuzzer(fuzz_tclcalib mesoscan_calibration)
mesoscan_add_fuzzer(fuzz_opencv_calibration mesoscan_calibration)
mesoscan_add_fuzzer(fuzz_image mesoscan_io)
mesoscan_add_fuzzer(fuzz_sofast mesoscan_interop)
target_compile_definitions(fuzz_sofast PRIVATE ${HDF5_CXX_DEFINITIONS}
  MESOSCAN_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
find_package(HDF5 REQUIRED COMPONENTS CXX)
target_link_libraries(fuzz_sofast PRIVATE ${HDF5_CXX_LIBRARIES})
target_include_directories(fuzz_sofast PRIVATE ${HDF5_INCLUDE_DIRS})
