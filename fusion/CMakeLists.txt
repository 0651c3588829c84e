add_subdirectory(common)

# The fusion core (paper §III): hypotheses, the space, the integrator, the condenser, Null
# regions, export. Knows nothing of the scene.
contactfusion_library(contactfusion_fusion fusion
  src/rejection.cpp
  src/hypothesis_space.cpp
  src/integrator.cpp
  src/condenser.cpp
  src/likelihood.cpp
  src/space_export.cpp)
target_include_directories(contactfusion_fusion SYSTEM PUBLIC ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(contactfusion_fusion PUBLIC contactfusion_common Eigen3::Eigen octomap octomath)
