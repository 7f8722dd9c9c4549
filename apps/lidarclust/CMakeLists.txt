file(GLOB cli_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_executable(lidarclust_cli ${cli_sources})
set_target_properties(lidarclust_cli PROPERTIES OUTPUT_NAME lidarclust
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(lidarclust_cli PRIVATE lidarclust_all CLI11::CLI11 fmt::fmt yaml-cpp)
target_compile_options(lidarclust_cli PRIVATE ${LIDARCLUST_WARNINGS})
target_compile_definitions(lidarclust_cli PRIVATE
  LIDARCLUST_VERSION="${PROJECT_VERSION}"
  LIDARCLUST_SOURCE_SAMPLE_DIR="${PROJECT_SOURCE_DIR}/data/sample")
