# The ctest `install_consumer`: installs this build into a fresh temporary prefix, configures
# and builds tests/consumer against it with find_package(lidarclust), and runs the consumer on
# a sample scan. Any failing step fails the test.
# Inputs (-D): BUILD_DIR, SOURCE_DIR, WORK_DIR, CXX_COMPILER, CXX_FLAGS, SCAN.
file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")

function(run_step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "install_consumer: ${what} failed (${status}):\n${out}\n${err}")
  endif()
  message(STATUS "install_consumer: ${what}: ok")
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

run_step("install into ${prefix}" "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${prefix}")
run_step("configure the consumer" "${CMAKE_COMMAND}" -S "${SOURCE_DIR}/tests/consumer"
         -B "${WORK_DIR}/build" -G Ninja -DCMAKE_BUILD_TYPE=Release
         "-DCMAKE_PREFIX_PATH=${prefix}" "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}"
         "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}")
run_step("build the consumer" "${CMAKE_COMMAND}" --build "${WORK_DIR}/build")
run_step("run the consumer on ${SCAN}" "${WORK_DIR}/build/consumer" "${SCAN}")
message(STATUS "${step_output}")
