# A project outside lidarclust that uses it only through its install: find_package(lidarclust)
# and the lidarclust::lidarclust target. Built and run by the ctest `install_consumer`
# (cmake/RunConsumerTest.cmake) against an install into a temporary prefix.
cmake_minimum_required(VERSION 3.25)
project(lidarclust_consumer LANGUAGES CXX)
find_package(lidarclust 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE lidarclust::lidarclust)
