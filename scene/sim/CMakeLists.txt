# The physics stand-in for a real robot (Bullet): ground truth for the validation and tests.
contactfusion_library(contactfusion_scene_sim sim
  src/simulated_world.cpp
  src/inverse_kinematics.cpp)
target_link_libraries(contactfusion_scene_sim PUBLIC contactfusion_scene)
