# One static library per layer of src/lidarclust/<layer>, its sources found by glob so that a new
# file needs no CMake edit. Dependencies point one way: core <- io <- pipeline/eval/fusion <- cli.
set(LIDARCLUST_WARNINGS -Wall -Wextra -Wpedantic)
if(LIDARCLUST_WERROR)
  list(APPEND LIDARCLUST_WARNINGS -Werror)
endif()

function(lidarclust_add_layer layer)
  cmake_parse_arguments(ARG "" "" "PUBLIC;PRIVATE" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS
       "${PROJECT_SOURCE_DIR}/src/lidarclust/${layer}/*.cpp")
  set(target lidarclust_${layer})
  if(NOT sources)
    # A layer with no sources yet is a header-only interface target.
    add_library(${target} INTERFACE)
    add_library(lidarclust::${layer} ALIAS ${target})
    target_include_directories(${target} INTERFACE
      $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src> $<INSTALL_INTERFACE:include>)
    target_link_libraries(${target} INTERFACE ${ARG_PUBLIC})
    set_target_properties(${target} PROPERTIES EXPORT_NAME ${layer})
    set_property(GLOBAL APPEND PROPERTY LIDARCLUST_LAYERS ${target})
    return()
  endif()
  add_library(${target} STATIC ${sources})
  add_library(lidarclust::${layer} ALIAS ${target})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
    $<INSTALL_INTERFACE:include>)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_compile_options(${target} PRIVATE ${LIDARCLUST_WARNINGS})
  if(LIDARCLUST_NATIVE)
    # PUBLIC: every target that includes the headers is compiled for the same CPU as the library.
    # Eigen aligns fixed-size types such as Matrix4d to the widest vector the flags allow, so code
    # built with and without -march=native disagrees on the layout of the structs holding them.
    # -ffp-contract=off: no fused multiply-adds (the portable build has none).
    target_compile_options(${target} PUBLIC -march=native -ffp-contract=off)
  endif()
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${layer})
  set_property(GLOBAL APPEND PROPERTY LIDARCLUST_LAYERS ${target})
endfunction()
