# One libFuzzer target per parser (see FUZZING.md); the layers are already instrumented by
# cmake/LidarclustFuzz.cmake. Each target: fuzz/<name>_fuzz.cpp -> build/fuzz/fuzz/<name>_fuzz.
function(lidarclust_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "LIBS;SOURCES" ${ARGN})
  add_executable(${name}_fuzz ${name}_fuzz.cpp ${ARG_SOURCES})
  target_link_libraries(${name}_fuzz PRIVATE ${ARG_LIBS})
  target_compile_options(${name}_fuzz PRIVATE ${LIDARCLUST_WARNINGS})
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  set_property(GLOBAL APPEND PROPERTY LIDARCLUST_FUZZERS ${name}_fuzz)
endfunction()

# The io fuzzers link the io layer's objects and the one core file they use (PointCloud), not
# the core library: they build (and can start) long before the clustering code is compiled.
add_library(lidarclust_fuzz_io STATIC $<TARGET_OBJECTS:lidarclust_io>
                                      ${PROJECT_SOURCE_DIR}/src/lidarclust/core/point_cloud.cpp)
target_include_directories(lidarclust_fuzz_io PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(lidarclust_fuzz_io PUBLIC Eigen3::Eigen nanoflann::nanoflann
                                                nlohmann_json::nlohmann_json fmt::fmt yaml-cpp)

lidarclust_add_fuzzer(kitti_bin LIBS lidarclust_fuzz_io)
lidarclust_add_fuzzer(semantic_kitti LIBS lidarclust_fuzz_io)
lidarclust_add_fuzzer(pcd LIBS lidarclust_fuzz_io)
lidarclust_add_fuzzer(ply LIBS lidarclust_fuzz_io)
lidarclust_add_fuzzer(kitti_object_calib LIBS lidarclust_fuzz_io)
lidarclust_add_fuzzer(kitti_raw_calib LIBS lidarclust_fuzz_io)
lidarclust_add_fuzzer(odometry_calib LIBS lidarclust_fuzz_io)
lidarclust_add_fuzzer(camera_yaml LIBS lidarclust_fuzz_io)
lidarclust_add_fuzzer(timestamps LIBS lidarclust_fuzz_io)
lidarclust_add_fuzzer(config LIBS lidarclust_pipeline)
# The detections readers live in the fusion layer; their one source file is compiled in so that
# the fuzzers do not pull in OpenCV and the detectors.
set(detection_files ${PROJECT_SOURCE_DIR}/src/lidarclust/fusion/detection_files.cpp)
lidarclust_add_fuzzer(kitti_label LIBS lidarclust_fuzz_io SOURCES ${detection_files})
lidarclust_add_fuzzer(detections LIBS lidarclust_fuzz_io SOURCES ${detection_files})

get_property(fuzzers GLOBAL PROPERTY LIDARCLUST_FUZZERS)
add_custom_target(fuzzers DEPENDS ${fuzzers})
