# A project outside contactfusion that uses the installed package: find_package, link, fuse.
cmake_minimum_required(VERSION 3.16)
project(contactfusion_downstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(contactfusion REQUIRED)
add_executable(fuse_two_batches fuse_two_batches.cpp)
target_link_libraries(fuse_two_batches PRIVATE contactfusion::fusion)
# The predictor package links too (the service and its file formats).
add_executable(load_service load_service.cpp)
target_link_libraries(load_service PRIVATE contactfusion::predictor)
