find_package(CLI11 QUIET CONFIG)

# Configuration, offline I/O and (later) the prediction service.
contactfusion_library(contactfusion_predictor predictor
  src/fuse_config.cpp
  src/fuse_records.cpp
  src/fuse_command.cpp
  src/robot_config_yaml.cpp
  src/inspect_command.cpp
  src/scene_config_yaml.cpp
  src/render_command.cpp
  src/yaml_file.cpp
  src/joint_assignments.cpp
  src/generators_config_yaml.cpp
  src/scene_refiner.cpp
  src/null_regions.cpp
  src/simulation_predictor.cpp
  src/contact_attribution.cpp
  src/prediction_service.cpp
  src/touch_episodes.cpp
  src/replay_command.cpp
  src/simulated_sensors.cpp
  src/validation_scenario.cpp
  src/validation_runner.cpp
  src/validate_command.cpp
  src/validation_report.cpp)
target_link_libraries(contactfusion_predictor PUBLIC contactfusion_fusion contactfusion_scene contactfusion_generators yaml-cpp nlohmann_json::nlohmann_json)
# Default data (built-in robot, objects) is found from the source tree wherever the binary runs.
target_compile_definitions(contactfusion_predictor PRIVATE CONTACTFUSION_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(contactfusion app/main.cpp)
target_link_libraries(contactfusion PRIVATE contactfusion_predictor)
if(TARGET CLI11::CLI11)
  target_link_libraries(contactfusion PRIVATE CLI11::CLI11)
endif()
target_compile_options(contactfusion PRIVATE ${CONTACTFUSION_WARNINGS})
install(TARGETS contactfusion RUNTIME DESTINATION bin)
