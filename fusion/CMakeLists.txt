add_subdirectory(common)

# The fusion core (paper §III): no scene dependency.
add_library(contactfusion_fusion STATIC
  src/types.cpp
  src/rejection.cpp
  src/hypothesis_space.cpp
  src/integrator.cpp
  src/condenser.cpp
  src/likelihood.cpp
  src/space_export.cpp)
add_library(contactfusion::fusion ALIAS contactfusion_fusion)
target_include_directories(contactfusion_fusion PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_include_directories(contactfusion_fusion SYSTEM PUBLIC ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(contactfusion_fusion PUBLIC contactfusion_common Eigen3::Eigen octomap octomath)
target_compile_options(contactfusion_fusion PRIVATE ${CONTACTFUSION_WARNINGS})
set_target_properties(contactfusion_fusion PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME fusion)
install(TARGETS contactfusion_fusion EXPORT contactfusionTargets ARCHIVE DESTINATION lib)
install(DIRECTORY include/ DESTINATION include)
