cmake_minimum_required(VERSION 3.25)
project(lidarclust VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "LiDAR ground removal, clustering, boxes and camera fusion")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LIDARCLUST_BUILD_TESTS "Build the GoogleTest suite" ON)
option(LIDARCLUST_BUILD_BENCH "Build the benchmark programs" ON)
option(LIDARCLUST_WERROR "Treat compiler warnings as errors" OFF)
option(LIDARCLUST_NATIVE "Compile for the build machine's CPU (-march=native)" OFF)
set(LIDARCLUST_PARALLEL "tbb" CACHE STRING
    "Backend of the parallel layer (src/lidarclust/core/parallel.hpp): tbb | std (std::thread, for ThreadSanitizer)")
set_property(CACHE LIDARCLUST_PARALLEL PROPERTY STRINGS tbb std)
if(NOT LIDARCLUST_PARALLEL MATCHES "^(tbb|std)$")
  message(FATAL_ERROR "LIDARCLUST_PARALLEL must be tbb or std, not '${LIDARCLUST_PARALLEL}'")
endif()
option(LIDARCLUST_BUILD_FUZZERS "Build the libFuzzer targets of fuzz/ (clang only; instruments every layer with ASan+UBSan)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nanoflann REQUIRED)
if(LIDARCLUST_PARALLEL STREQUAL "tbb")
  find_package(TBB REQUIRED)
else()
  find_package(Threads REQUIRED)
endif()
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d dnn)

include(cmake/LidarclustSanitize.cmake)  # LIDARCLUST_SANITIZE=address,undefined | thread
include(cmake/LidarclustLayers.cmake)
if(LIDARCLUST_BUILD_FUZZERS)
  include(cmake/LidarclustFuzz.cmake)
endif()

add_subdirectory(src)
add_subdirectory(apps/lidarclust)

if(LIDARCLUST_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LIDARCLUST_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(LIDARCLUST_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

include(cmake/LidarclustInstall.cmake)
if(LIDARCLUST_BUILD_TESTS)
  include(cmake/LidarclustConsumerTest.cmake)  # find_package(lidarclust) from an install
endif()
