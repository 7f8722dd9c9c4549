# LIDARCLUST_SANITIZE: a comma-separated list of sanitizers applied to every target of the build
# (libraries, CLI, tests, benchmarks), e.g. -DLIDARCLUST_SANITIZE=address,undefined or =thread.
# Any finding aborts the program (-fno-sanitize-recover=all), so a test with a finding fails.
# Build each variant in its own directory (build/asan, build/tsan); scripts/sanitize.sh does both.
set(LIDARCLUST_SANITIZE "" CACHE STRING
    "Sanitizers for every target: address,undefined | thread | empty for none")
if(LIDARCLUST_SANITIZE)
  if(LIDARCLUST_SANITIZE MATCHES "thread" AND LIDARCLUST_SANITIZE MATCHES "address")
    message(FATAL_ERROR "LIDARCLUST_SANITIZE: thread and address cannot be combined")
  endif()
  message(STATUS "lidarclust: sanitizers ${LIDARCLUST_SANITIZE}")
  # -O1 (after the build type's -O3, so it wins): the optimisation the sanitizers' manuals
  # suggest, and about half the compile time of -O3 on this code. -g1: line tables for
  # readable reports at little build cost.
  add_compile_options(-fsanitize=${LIDARCLUST_SANITIZE} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -O1 -g1)
  add_link_options(-fsanitize=${LIDARCLUST_SANITIZE} -fno-sanitize-recover=all)
endif()
