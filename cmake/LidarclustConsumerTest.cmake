# The ctest `install_consumer` (issue 2): find_package(lidarclust) from an install, see
# cmake/RunConsumerTest.cmake. A sanitized build passes its flags on so the consumer links.
set(consumer_flags "")
if(LIDARCLUST_SANITIZE)
  set(consumer_flags "-fsanitize=${LIDARCLUST_SANITIZE} -fno-sanitize-recover=all")
endif()
add_test(NAME install_consumer
         COMMAND "${CMAKE_COMMAND}" "-DBUILD_DIR=${PROJECT_BINARY_DIR}"
                 "-DSOURCE_DIR=${PROJECT_SOURCE_DIR}"
                 "-DWORK_DIR=${PROJECT_BINARY_DIR}/install_consumer"
                 "-DCXX_COMPILER=${CMAKE_CXX_COMPILER}" "-DCXX_FLAGS=${consumer_flags}"
                 "-DSCAN=${PROJECT_SOURCE_DIR}/data/sample/kitti/velodyne/000008.bin"
                 -P "${PROJECT_SOURCE_DIR}/cmake/RunConsumerTest.cmake")
set_tests_properties(install_consumer PROPERTIES TIMEOUT 900 LABELS consumer)
