# Readers of other systems' measurements (HDF5: Debian libhdf5-dev).
find_package(HDF5 REQUIRED COMPONENTS CXX)
add_library(mesoscan_interop hdf5_file.cc sofast_import.cc sofast_compare.cc)
target_link_libraries(mesoscan_interop
  PUBLIC mesoscan_recovery mesoscan_illumination mesoscan_geometry mesoscan_io mesoscan_util Eigen3::Eigen
  PRIVATE ${HDF5_CXX_LIBRARIES} nlohmann_json::nlohmann_json opencv_core opencv_imgproc opencv_calib3d)
target_include_directories(mesoscan_interop PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(mesoscan_interop PRIVATE ${HDF5_CXX_DEFINITIONS})

mesoscan_add_test(interop_test
  SOURCES sofast_import_test.cc
  LINKS mesoscan_interop mesoscan_recovery mesoscan_io)
if(MESOSCAN_BUILD_TESTS)
  target_compile_definitions(interop_test PRIVATE
    MESOSCAN_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data" ${HDF5_CXX_DEFINITIONS})
  # The bad-input tests edit copies of the real files with HDF5's API.
  target_include_directories(interop_test PRIVATE ${HDF5_INCLUDE_DIRS})
  target_link_libraries(interop_test PRIVATE ${HDF5_CXX_LIBRARIES})
endif()
