# The base every module shares: errors, ids, time, logging, enum names, the strict YAML
# archive. No algorithms, no dependency on any other contactfusion target.
contactfusion_library(contactfusion_common common src/log.cpp src/error.cpp src/yaml_file.cpp src/file_reader.cpp)
target_link_libraries(contactfusion_common PUBLIC spdlog::spdlog yaml-cpp Eigen3::Eigen)
