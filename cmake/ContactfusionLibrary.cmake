# contactfusion_library(TARGET EXPORT_NAME sources...): a static library of one module with
# its public include/ folder, warnings on, the contactfusion::EXPORT_NAME alias and install rules.
function(contactfusion_library target export_name)
  add_library(${target} STATIC ${ARGN})
  add_library(contactfusion::${export_name} ALIAS ${target})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
  target_compile_options(${target} PRIVATE ${CONTACTFUSION_WARNINGS})
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ${export_name})
  install(TARGETS ${target} EXPORT contactfusionTargets ARCHIVE DESTINATION lib)
  install(DIRECTORY include/ DESTINATION include)
endfunction()
