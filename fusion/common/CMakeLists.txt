# Base utilities shared by every module (errors, logging, ids, time); no algorithms.
add_library(contactfusion_common STATIC src/log.cpp src/error.cpp)
add_library(contactfusion::common ALIAS contactfusion_common)
target_include_directories(contactfusion_common PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(contactfusion_common PUBLIC spdlog::spdlog)
target_compile_options(contactfusion_common PRIVATE ${CONTACTFUSION_WARNINGS})
set_target_properties(contactfusion_common PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME common)
install(TARGETS contactfusion_common EXPORT contactfusionTargets ARCHIVE DESTINATION lib)
install(DIRECTORY include/ DESTINATION include)
