# Layers, lowest first. core: algorithms only (Eigen, nanoflann, TBB or std::thread, std).
# io: file formats.
if(LIDARCLUST_PARALLEL STREQUAL "tbb")
  lidarclust_add_layer(core PUBLIC Eigen3::Eigen nanoflann::nanoflann TBB::tbb)
else()
  lidarclust_add_layer(core PUBLIC Eigen3::Eigen nanoflann::nanoflann Threads::Threads)
  # Public: parallel.hpp's templates must pick the backend the library was built with.
  target_compile_definitions(lidarclust_core PUBLIC LIDARCLUST_PARALLEL_STD=1)
endif()
lidarclust_add_layer(io PUBLIC lidarclust_core nlohmann_json::nlohmann_json
                        PRIVATE fmt::fmt yaml-cpp)
lidarclust_add_layer(pipeline PUBLIC lidarclust_core lidarclust_io PRIVATE fmt::fmt)
lidarclust_add_layer(eval PUBLIC lidarclust_pipeline lidarclust_io PRIVATE fmt::fmt)
lidarclust_add_layer(fusion PUBLIC lidarclust_pipeline lidarclust_io opencv_core opencv_imgproc
                            opencv_calib3d opencv_dnn opencv_imgcodecs PRIVATE fmt::fmt)
lidarclust_add_layer(viz PUBLIC lidarclust_pipeline lidarclust_fusion opencv_core
                         opencv_imgproc opencv_imgcodecs PRIVATE fmt::fmt)
include(${PROJECT_SOURCE_DIR}/viewer/viewer.cmake)  # the HTML viewer's embedded assets

# lidarclust::lidarclust: everything, for find_package(lidarclust) users.
add_library(lidarclust_all INTERFACE)
target_link_libraries(lidarclust_all INTERFACE lidarclust_core lidarclust_io lidarclust_pipeline
                                               lidarclust_eval lidarclust_fusion lidarclust_viz)
set_target_properties(lidarclust_all PROPERTIES EXPORT_NAME lidarclust)
add_library(lidarclust::lidarclust ALIAS lidarclust_all)
