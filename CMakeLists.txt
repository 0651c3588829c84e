cmake_minimum_required(VERSION 3.16)
project(contactfusion VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CONTACTFUSION_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CONTACTFUSION_BUILD_BENCHMARKS "Build the Google Benchmark binaries in tests/bench" ON)
# Third-party robot models used by tests; never copied into this repository.
set(CONTACTFUSION_ROBOTS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/robots"
    CACHE PATH "Folder with third-party robot models (URDF + meshes) for tests")

# Warnings on for our code only (third-party headers come in as SYSTEM).
set(CONTACTFUSION_WARNINGS -Wall -Wextra)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(octomap REQUIRED)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

include(cmake/ContactfusionLibrary.cmake)

add_subdirectory(fusion)
add_subdirectory(scene)
add_subdirectory(predictor)

# The built-in data (config/, meshes/) sits beside the binary as it will once installed:
# bin/contactfusion finds ../share/contactfusion, in the build tree and under any prefix.
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share/contactfusion)
foreach(data config meshes)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${data} ${PROJECT_BINARY_DIR}/share/contactfusion/${data} SYMBOLIC)
endforeach()
install(DIRECTORY config meshes DESTINATION share/contactfusion PATTERN "*.py" EXCLUDE)

if(CONTACTFUSION_BUILD_TESTS)
  enable_testing()
endif()
if(CONTACTFUSION_BUILD_TESTS OR CONTACTFUSION_BUILD_BENCHMARKS)
  add_subdirectory(tests)
endif()

include(CMakePackageConfigHelpers)
install(EXPORT contactfusionTargets NAMESPACE contactfusion:: DESTINATION lib/cmake/contactfusion)
configure_package_config_file(cmake/contactfusionConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/contactfusionConfig.cmake
  INSTALL_DESTINATION lib/cmake/contactfusion)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/contactfusionConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/contactfusionConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/contactfusionConfigVersion.cmake
        DESTINATION lib/cmake/contactfusion)
