find_package(CLI11 QUIET CONFIG)

# Configuration, offline I/O and (later) the prediction service.
add_library(contactfusion_predictor STATIC
  src/fuse_config.cpp
  src/fuse_records.cpp
  src/fuse_command.cpp
  src/robot_config_yaml.cpp
  src/inspect_command.cpp
  src/scene_config_yaml.cpp
  src/render_command.cpp)
add_library(contactfusion::predictor ALIAS contactfusion_predictor)
target_include_directories(contactfusion_predictor PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(contactfusion_predictor PUBLIC contactfusion_fusion contactfusion_scene yaml-cpp nlohmann_json::nlohmann_json)
target_compile_options(contactfusion_predictor PRIVATE ${CONTACTFUSION_WARNINGS})
# Default data (built-in robot, objects) is found from the source tree wherever the binary runs.
target_compile_definitions(contactfusion_predictor PRIVATE CONTACTFUSION_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(contactfusion_predictor PROPERTIES EXPORT_NAME predictor)
install(TARGETS contactfusion_predictor EXPORT contactfusionTargets ARCHIVE DESTINATION lib)
install(DIRECTORY include/ DESTINATION include)

add_executable(contactfusion app/main.cpp)
target_link_libraries(contactfusion PRIVATE contactfusion_predictor)
if(TARGET CLI11::CLI11)
  target_link_libraries(contactfusion PRIVATE CLI11::CLI11)
endif()
target_compile_options(contactfusion PRIVATE ${CONTACTFUSION_WARNINGS})
install(TARGETS contactfusion RUNTIME DESTINATION bin)
