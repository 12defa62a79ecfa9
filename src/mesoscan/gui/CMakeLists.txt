# The desktop program (Qt 6 Widgets): pages over the same library calls as
# the CLI; no algorithm here.
set(CMAKE_AUTOMOC ON)
add_library(mesoscan_gui_pages STATIC
  widgets.cc errors.cc results_page.cc setup_page.cc capture_page.cc
  calibrate_page.cc main_window.cc surface_view.cc
  widgets.h errors.h worker.h results_page.h setup_page.h capture_page.h
  calibrate_page.h main_window.h surface_view.h)
target_link_libraries(mesoscan_gui_pages
  PUBLIC Qt6::Widgets Qt6::OpenGLWidgets Qt6::Concurrent mesoscan_evaluation mesoscan_acquisition
         mesoscan_calibration mesoscan_recovery mesoscan_surface
         mesoscan_simulation mesoscan_illumination mesoscan_geometry
         mesoscan_io mesoscan_util)

add_executable(mesoscan-gui main.cc)
target_link_libraries(mesoscan-gui PRIVATE mesoscan_gui_pages)
install(TARGETS mesoscan-gui RUNTIME DESTINATION bin)

if(MESOSCAN_BUILD_TESTS)
  # Qt Test under a private Xvfb (xvfb-run), as the display tests run.
  add_executable(gui_test gui_test.cc)
  target_link_libraries(gui_test PRIVATE mesoscan_gui_pages Qt6::Test)
  target_compile_definitions(gui_test PRIVATE
    MESOSCAN_CLI="$<TARGET_FILE:mesoscan>"
    MESOSCAN_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
    MESOSCAN_SCREENSHOTS="${PROJECT_SOURCE_DIR}/docs/images")
  find_program(XVFB_RUN xvfb-run REQUIRED)
  add_test(NAME gui_test
    COMMAND ${XVFB_RUN} -a -s "-screen 0 1600x1000x24" $<TARGET_FILE:gui_test>)
  set_tests_properties(gui_test PROPERTIES TIMEOUT 300)
endif()
