add_library(mesoscan_recovery normals.cc bilateral_filter.cc spill_rejection.cc capture_recovery.cc
  diffuse_fallback.cc lobe_correction.cc pixel_mask.cc falloff_fit.cc
  merge_views.cc diffuse_removal.cc error_estimate.cc)
target_link_libraries(mesoscan_recovery
  PUBLIC mesoscan_surface mesoscan_decoding mesoscan_illumination mesoscan_geometry mesoscan_io mesoscan_util Eigen3::Eigen
  PRIVATE opencv_core opencv_imgproc)

mesoscan_add_test(recovery_test
  SOURCES normals_test.cc bilateral_filter_test.cc capture_recovery_test.cc
    falloff_fit_test.cc pixel_mask_test.cc merge_views_test.cc
    reference_render_test.cc diffuse_removal_test.cc error_estimate_test.cc
  LINKS mesoscan_recovery mesoscan_simulation)
if(TARGET recovery_test)
  target_compile_definitions(recovery_test PRIVATE
    MESOSCAN_TESTDATA="${PROJECT_SOURCE_DIR}/testdata")
endif()
