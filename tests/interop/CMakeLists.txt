# Vendor interoperability: a Fast DDS peer built from the same IDL (fastddsgen generates C++).
# Only for this test; the project itself never links Fast DDS.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)
set(idl_dir ${PROJECT_SOURCE_DIR}/predictor/dds/idl)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/fastdds_generated)
file(MAKE_DIRECTORY ${gen_dir})
set(gen_sources "")
foreach(name ros2_common contactfusion_msgs)
  list(APPEND gen_sources ${gen_dir}/${name}.cxx ${gen_dir}/${name}PubSubTypes.cxx)
endforeach()
add_custom_command(
  OUTPUT ${gen_sources}
  COMMAND ${FASTDDSGEN} -replace -d ${gen_dir} -I ${idl_dir} ${idl_dir}/contactfusion_msgs.idl ${idl_dir}/ros2_common.idl
  DEPENDS ${idl_dir}/contactfusion_msgs.idl ${idl_dir}/ros2_common.idl
  COMMENT "fastddsgen: C++ types for the Fast DDS peer")
set_source_files_properties(${gen_sources} PROPERTIES COMPILE_OPTIONS "-w")
add_executable(fastdds_peer fastdds_peer.cpp ${gen_sources})
target_include_directories(fastdds_peer PRIVATE ${gen_dir})
target_link_libraries(fastdds_peer PRIVATE fastrtps fastcdr nlohmann_json::nlohmann_json)
target_compile_options(fastdds_peer PRIVATE ${CONTACTFUSION_WARNINGS})
