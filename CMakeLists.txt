cmake_minimum_required(VERSION 3.22)
project(placerec VERSION 0.1.0 LANGUAGES CXX)

# Multi-sensor appearance-based place recognition for MRPT.
# Every executable lands in build/bin, libraries in build/lib.

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(PLACEREC_BUILD_TESTS "Build the unit and end-to-end tests" ON)
option(PLACEREC_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
# share/scripts/test.sh --sanitize builds with this in its own folder:
# every target of the project compiled and linked with AddressSanitizer
# (LeakSanitizer included) and UndefinedBehaviorSanitizer, any UB report
# fatal. The libraries built so carry the flags on to their users
# (the find_package consumer test links with them).
option(PLACEREC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(PLACEREC_SANITIZE)
  set(PLACEREC_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_compile_options(${PLACEREC_SANITIZER_FLAGS})
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
set(CMAKE_INSTALL_RPATH "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}")

find_package(mrpt-obs REQUIRED)
find_package(mrpt-maps REQUIRED)
find_package(mrpt-vision REQUIRED)
find_package(mrpt-topography REQUIRED)
find_package(mrpt-opengl REQUIRED)
find_package(mrpt-graphslam REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d features2d)
# PCL through pkg-config: Debian's PCLConfig.cmake drags in VTK, Qt and MPI
# (and fails without MPI's CMake targets) though only pcl_io is used.
find_package(PkgConfig REQUIRED)
pkg_check_modules(PCL_IO REQUIRED IMPORTED_TARGET pcl_io>=1.13 pcl_common>=1.13)

add_subdirectory(mrpt-plugin)
add_subdirectory(rawlog-tools)
add_subdirectory(apps)
add_subdirectory(share)

if(PLACEREC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
