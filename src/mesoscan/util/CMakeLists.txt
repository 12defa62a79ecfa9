add_library(mesoscan_util parallel.cc file.cc image.cc)
target_include_directories(mesoscan_util PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(mesoscan_util PUBLIC Threads::Threads)

mesoscan_add_test(util_test
  SOURCES parallel_test.cc file_test.cc image_test.cc fast_math_test.cc
  LINKS mesoscan_util)
