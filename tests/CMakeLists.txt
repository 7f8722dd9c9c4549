find_package(GTest REQUIRED)
set(LIDARCLUST_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "The shared real data (KITTI, SemanticKITTI) read by tests and benchmarks")
include(GoogleTest)

# One test program per layer: tests/<layer>/*_test.cpp, found by glob.
function(lidarclust_add_test_program layer library)
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*_test.cpp")
  if(NOT sources)
    return()
  endif()
  set(target test_${layer})
  add_executable(${target} ${sources} ${ARGN})
  target_link_libraries(${target} PRIVATE ${library} GTest::gtest GTest::gtest_main
                                          GTest::gmock fmt::fmt)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${target} PRIVATE ${LIDARCLUST_WARNINGS})
  target_compile_definitions(${target} PRIVATE
    LIDARCLUST_FIXTURES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures"
    LIDARCLUST_SHARED_DATA_DIR="${LIDARCLUST_SHARED_DATA_DIR}"
    LIDARCLUST_SAMPLE_DIR="${PROJECT_SOURCE_DIR}/data/sample"
    LIDARCLUST_CLI_PATH="$<TARGET_FILE:lidarclust_cli>")
  if(layer STREQUAL "cli")
    add_dependencies(${target} lidarclust_cli)
  endif()
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

# Each program links only its layer (and what that layer depends on).
lidarclust_add_test_program(core lidarclust_io)  # core tests read real scans
lidarclust_add_test_program(io lidarclust_io)
lidarclust_add_test_program(pipeline lidarclust_pipeline)
lidarclust_add_test_program(eval lidarclust_eval)
lidarclust_add_test_program(fusion lidarclust_fusion)
# The fusion is scored with METRICS.md section 4, which lives in eval (eval never uses fusion).
if(TARGET test_fusion)
  target_link_libraries(test_fusion PRIVATE lidarclust_eval)
endif()
lidarclust_add_test_program(viz lidarclust_viz)
lidarclust_add_test_program(cli lidarclust_pipeline)
if(TARGET test_cli)  # the camera-YAML test writes a camera of the fusion layer
  target_link_libraries(test_cli PRIVATE lidarclust_fusion)
endif()

# Huge clouds (tests/limits): limits_probe runs one size per process; test_limits drives it.
# The 100-million-point case carries the label `large` (minutes, ~8 GB):
#   ctest --test-dir build -L large      # only it;   ctest -LE large   # everything else
add_executable(limits_probe limits/limits_probe.cpp)
target_link_libraries(limits_probe PRIVATE lidarclust_io)
target_compile_options(limits_probe PRIVATE ${LIDARCLUST_WARNINGS})
add_executable(test_limits limits/limits_test.cpp)
target_link_libraries(test_limits PRIVATE nlohmann_json::nlohmann_json GTest::gtest
                                          GTest::gtest_main)
target_compile_options(test_limits PRIVATE ${LIDARCLUST_WARNINGS})
target_compile_definitions(test_limits PRIVATE
                           LIDARCLUST_LIMITS_PROBE="$<TARGET_FILE:limits_probe>")
add_dependencies(test_limits limits_probe)
add_test(NAME Limits.TenMillionPoints
         COMMAND test_limits --gtest_filter=Limits.TenMillion*)
add_test(NAME Limits.HundredMillionPoints
         COMMAND test_limits --gtest_filter=Limits.HundredMillion*)
set_tests_properties(Limits.TenMillionPoints PROPERTIES TIMEOUT 900)
set_tests_properties(Limits.HundredMillionPoints PROPERTIES TIMEOUT 3600 LABELS large)
