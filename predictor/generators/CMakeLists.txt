# The six hypothesis sources (paper §IV–V): F/T, tactile, range, finger pose, motion
# support and the simulator's Support. Each turns one input into a batch.
contactfusion_library(contactfusion_generators generators
  src/batch_builder.cpp
  src/hand_model.cpp
  src/force_torque_generator.cpp
  src/tactile_generator.cpp
  src/finger_pose_generator.cpp
  src/motion_support_generator.cpp
  src/range_generator.cpp
  src/simulator_support_generator.cpp
  src/hand_calibration.cpp
  src/generators_config.cpp)
target_link_libraries(contactfusion_generators PUBLIC contactfusion_fusion contactfusion_scene)
