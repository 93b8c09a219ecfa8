cmake_minimum_required(VERSION 3.18)
project(mien VERSION 0.1.0 LANGUAGES CXX)

option(MIEN_BUILD_TESTS "Build the GoogleTest suites" ON)
option(MIEN_BUILD_BENCHMARKS "Build the Google Benchmark programs under bench/" OFF)
option(MIEN_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(MIEN_BUILD_TOOLS "Build the command-line tools" ON)
# The libFuzzer harnesses of tests/fuzz (clang only; scripts/fuzz.sh builds them in build-asan/).
option(MIEN_FUZZ "Build the libraries for fuzzing and the harnesses of tests/fuzz" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -Wpedantic)
if(MIEN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(MIEN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MIEN_FUZZ needs clang (libFuzzer): configure with CXX=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs objdetect plot photo)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(Boost 1.71 REQUIRED COMPONENTS program_options)
find_package(Threads REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Where the shipped schemes, models and cascades are looked up when no path is given: an
# installation's share/mien first (mien/core/shipped_files.hpp), else this source tree.
set(MIEN_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
include(GNUInstallDirs)
# Shared libraries by default: what an installation, pkg-config and the Python module need (a
# static libmien_asm would bring Ceres' whole link line to every consumer). The sanitizer tree
# builds them static.
option(BUILD_SHARED_LIBS "Build the mien libraries as shared objects" ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Installed programs and libraries find the installed libraries next to them.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
# The commit `--version` reports (mien/core/version.hpp); configuring again after a commit or a
# checkout updates it.
find_package(Git QUIET)
set(MIEN_GIT_COMMIT unknown)
if(GIT_FOUND AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/.git")
  execute_process(COMMAND "${GIT_EXECUTABLE}" describe --always --dirty --abbrev=7
                  WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}" OUTPUT_VARIABLE MIEN_GIT_COMMIT
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  foreach(f HEAD logs/HEAD index)
    if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/.git/${f}")
      set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/.git/${f}")
    endif()
  endforeach()
endif()
set(MIEN_CASCADE_DIR "/usr/share/opencv4/haarcascades" CACHE PATH "OpenCV Haar cascade folder")

add_subdirectory(libcore)
add_subdirectory(libasm)
add_subdirectory(libfap)
add_subdirectory(libstylize)
add_subdirectory(libportrait)
if(MIEN_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
include(cmake/install.cmake)
if(MIEN_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(MIEN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(MIEN_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
