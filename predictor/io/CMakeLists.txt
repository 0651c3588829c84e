# Files: the configs (YAML) and the record formats (JSON Lines) of readings and batches.
contactfusion_library(contactfusion_io io
  src/fuse_config.cpp
  src/fuse_records.cpp
  src/json_line.cpp
  src/readings.cpp
  src/confidence_config_yaml.cpp
  src/generators_config_yaml.cpp
  src/robot_config_yaml.cpp
  src/scene_config_yaml.cpp
  src/service_config_yaml.cpp
  src/joint_assignments.cpp)
target_link_libraries(contactfusion_io PUBLIC contactfusion_prediction nlohmann_json::nlohmann_json)
