# The predictor layer: everything that needs both fusion and the scene. Each folder is one
# target; the link lines below are the only allowed direction of includes.
add_subdirectory(generators)
add_subdirectory(prediction)
add_subdirectory(grasp)
add_subdirectory(io)
add_subdirectory(dds)
add_subdirectory(server)
add_subdirectory(client)
add_subdirectory(validation)
add_subdirectory(cli)

# contactfusion::predictor for a downstream project: the service with its file formats.
add_library(contactfusion_predictor INTERFACE)
add_library(contactfusion::predictor ALIAS contactfusion_predictor)
target_link_libraries(contactfusion_predictor INTERFACE contactfusion_io)
set_target_properties(contactfusion_predictor PROPERTIES EXPORT_NAME predictor)
install(TARGETS contactfusion_predictor EXPORT contactfusionTargets)
