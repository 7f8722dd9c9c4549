# -DLIDARCLUST_BUILD_FUZZERS=ON: every layer is compiled with AddressSanitizer,
# UndefinedBehaviorSanitizer (aborting on the first report) and libFuzzer's coverage
# instrumentation, and fuzz/ adds one libFuzzer target per parser. Needs clang (libFuzzer ships
# with clang; Debian: clang, libclang-rt-14-dev).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "LIDARCLUST_BUILD_FUZZERS=ON needs clang (libFuzzer), not "
                      "${CMAKE_CXX_COMPILER_ID}: configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
set(LIDARCLUST_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined
                          -fno-omit-frame-pointer)
add_compile_options(${LIDARCLUST_SANITIZERS} -fsanitize=fuzzer-no-link)
add_link_options(${LIDARCLUST_SANITIZERS})
# Static libraries need not wait for the libraries they depend on: the io fuzzers can be built
# (and run) while the rest of the project is still compiling.
set(CMAKE_OPTIMIZE_DEPENDENCIES ON)
