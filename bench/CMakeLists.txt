find_package(benchmark REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core structured_light)

# Benchmarks link the library like any user; OpenCV's structured_light module
# (Debian's libopencv-contrib-dev) is the baseline decoder.
add_executable(bench_codify bench_codify.cc)
target_include_directories(bench_codify PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(bench_codify PRIVATE mesoscan_recovery mesoscan_decoding
  opencv_core opencv_structured_light benchmark::benchmark)

add_executable(bench_recover bench_recover.cc)
target_include_directories(bench_recover PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(bench_recover PRIVATE mesoscan_recovery mesoscan_io benchmark::benchmark)

add_executable(bench_simulate bench_simulate.cc)
target_link_libraries(bench_simulate PRIVATE mesoscan_simulation benchmark::benchmark)

add_executable(bench_integrate bench_integrate.cc)
target_link_libraries(bench_integrate PRIVATE mesoscan_surface benchmark::benchmark)

add_executable(bench_capture bench_capture.cc)
target_include_directories(bench_capture PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(bench_capture PRIVATE mesoscan_acquisition mesoscan_simulation mesoscan_io benchmark::benchmark)

add_executable(bench_lobe bench_lobe.cc)
target_include_directories(bench_lobe PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(bench_lobe PRIVATE mesoscan_recovery mesoscan_simulation benchmark::benchmark)

if(TARGET mesoscan_gui_pages)
  add_executable(bench_gui bench_gui.cc)
  target_include_directories(bench_gui PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(bench_gui PRIVATE mesoscan_gui_pages benchmark::benchmark)
endif()

add_executable(bench_phase_axis bench_phase_axis.cc)
target_link_libraries(bench_phase_axis PRIVATE mesoscan_decoding benchmark::benchmark)
