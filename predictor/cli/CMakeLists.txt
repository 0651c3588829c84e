find_package(CLI11 QUIET CONFIG)

# The commands, one file each; main.cpp only parses the command line.
contactfusion_library(contactfusion_cli cli
  src/data_dir.cpp
  src/command_input.cpp
  src/fuse_command.cpp
  src/inspect_command.cpp
  src/render_command.cpp
  src/replay_command.cpp
  src/validate_command.cpp
  src/surprise_command.cpp
  src/grasp_command.cpp
  src/calibrate_ft_command.cpp
  src/progress_bar.cpp
  src/serve_command.cpp
  src/simrobot_command.cpp)
target_link_libraries(contactfusion_cli PUBLIC contactfusion_validation contactfusion_server contactfusion_client)

add_executable(contactfusion src/main.cpp)
target_link_libraries(contactfusion PRIVATE contactfusion_cli)
if(TARGET CLI11::CLI11)
  target_link_libraries(contactfusion PRIVATE CLI11::CLI11)
endif()
target_compile_options(contactfusion PRIVATE ${CONTACTFUSION_WARNINGS})
# In the build tree too the binary sits in bin/ beside share/contactfusion, as installed.
set_target_properties(contactfusion PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
install(TARGETS contactfusion RUNTIME DESTINATION bin)
