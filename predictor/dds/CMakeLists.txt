# DDS: the messages (IDL compiled by Cyclone's idlc into C) and the C API behind RAII.
# Depends on nothing else of the project, so the client library can link it alone.
enable_language(C)
find_package(CycloneDDS REQUIRED)
# Debian's package exports the library but not the idlc target: the program on the PATH.
if(TARGET CycloneDDS::idlc)
  set(IDLC CycloneDDS::idlc)
else()
  find_program(IDLC idlc REQUIRED)
endif()

# idlc writes X.c and X.h per IDL file; they are compiled into this library. Final
# extensibility is what ROS 2 puts on the wire (appendable would switch to XCDR2).
set(idl_dir ${CMAKE_CURRENT_SOURCE_DIR}/idl)
set(generated_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${generated_dir})
set(idl_files ${idl_dir}/ros2_common.idl ${idl_dir}/contactfusion_msgs.idl)
set(generated "")
foreach(idl ${idl_files})
  get_filename_component(name ${idl} NAME_WE)
  add_custom_command(
    OUTPUT ${generated_dir}/${name}.c ${generated_dir}/${name}.h
    COMMAND ${IDLC} -x final -Wno-implicit-extensibility -I ${idl_dir} -o ${generated_dir} ${idl}
    DEPENDS ${idl_files}
    COMMENT "idlc ${name}.idl")
  list(APPEND generated ${generated_dir}/${name}.c)
endforeach()

contactfusion_library(contactfusion_dds dds
  src/entity.cpp
  src/security.cpp
  src/ros_names.cpp
  ${generated})
target_include_directories(contactfusion_dds PUBLIC $<BUILD_INTERFACE:${generated_dir}> $<INSTALL_INTERFACE:include/contactfusion/dds/generated>)
target_link_libraries(contactfusion_dds PUBLIC CycloneDDS::ddsc)
# DDS Security plugins: Debian installs them beside the library in a folder of their own.
find_library(CONTACTFUSION_DDS_SECURITY_AUTH NAMES dds_security_auth
  PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE} /usr/local/lib)
if(CONTACTFUSION_DDS_SECURITY_AUTH)
  get_filename_component(security_plugin_dir ${CONTACTFUSION_DDS_SECURITY_AUTH} DIRECTORY)
else()
  set(security_plugin_dir "")
  message(STATUS "Cyclone DDS security plugins not found: serve --security will say so")
endif()
set_source_files_properties(src/security.cpp PROPERTIES COMPILE_DEFINITIONS
  "CONTACTFUSION_DDS_SECURITY_PLUGIN_DIR=\"${security_plugin_dir}\"")
install(DIRECTORY ${generated_dir}/ DESTINATION include/contactfusion/dds/generated FILES_MATCHING PATTERN "*.h")
install(DIRECTORY idl msg srv DESTINATION share/contactfusion)
# Generated code is not ours: its warnings are not counted.
set_source_files_properties(${generated} PROPERTIES COMPILE_OPTIONS "-w")
