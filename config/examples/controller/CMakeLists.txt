# A controller beside `contactfusion serve`: build it against the installed package.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/where/contactfusion/is/installed && cmake --build build
cmake_minimum_required(VERSION 3.16)
project(contactfusion_example_controller LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(contactfusion REQUIRED)
add_executable(example_controller example_controller.cpp)
target_link_libraries(example_controller PRIVATE contactfusion::client)
