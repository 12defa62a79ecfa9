cmake_minimum_required(VERSION 3.22)
project(mesoscan VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(MESOSCAN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MESOSCAN_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(MESOSCAN_BUILD_PYTHON "Build the Python module (pybind11)" ON)
option(MESOSCAN_BUILD_GUI "Build mesoscan-gui (Qt 6 Widgets)" ON)
# Debian's python3 is the one with python3-numpy and python3-pytest; a pyenv
# or venv first on PATH usually has neither.
if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
# The module links the static libraries into a shared object.
if(MESOSCAN_BUILD_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()
# AddressSanitizer + UndefinedBehaviorSanitizer for everything built here
# (scripts/sanitize.sh); any report aborts the test that caused it.
option(MESOSCAN_SANITIZE "Build with -fsanitize=address,undefined" OFF)
# libFuzzer targets in fuzz/ (clang only; implies MESOSCAN_SANITIZE): the
# library gets coverage instrumentation, the targets libFuzzer's main.
option(MESOSCAN_BUILD_FUZZERS "Build the libFuzzer targets (clang)" OFF)

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d aruco)
find_package(nlohmann_json 3 REQUIRED)
find_package(pugixml REQUIRED)
find_package(CLI11 REQUIRED)
# Not in sanitizer or fuzzer builds: Qt's own allocations would be reported.
if(MESOSCAN_BUILD_FUZZERS OR MESOSCAN_SANITIZE)
  set(MESOSCAN_BUILD_GUI OFF)
endif()
if(MESOSCAN_BUILD_GUI)
  find_package(Qt6 REQUIRED COMPONENTS Widgets OpenGLWidgets Concurrent Test)
endif()

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# sqrt without errno lets the normal kernels vectorise; nothing reads errno.
add_compile_options(-fno-math-errno)

if(MESOSCAN_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MESOSCAN_BUILD_FUZZERS needs clang (CXX=clang++-14)")
  endif()
  set(MESOSCAN_SANITIZE ON)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(MESOSCAN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

if(MESOSCAN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# mesoscan_add_test(name SOURCES... LINKS...): one test binary per library folder.
function(mesoscan_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LINKS" ${ARGN})
  if(NOT MESOSCAN_BUILD_TESTS)
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LINKS} GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(src/mesoscan)
if(MESOSCAN_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(MESOSCAN_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
# Not in sanitizer builds: the interpreter would need the ASan runtime
# preloaded.
if(MESOSCAN_BUILD_PYTHON AND NOT MESOSCAN_SANITIZE)
  add_subdirectory(src/mesoscan/python)
endif()
