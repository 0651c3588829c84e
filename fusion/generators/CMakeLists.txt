# Sensor hypothesis generators (paper §IV–V): they join fusion (batches) and scene (geometry).
contactfusion_library(contactfusion_generators generators
  src/batch_builder.cpp
  src/hand_model.cpp
  src/force_torque_generator.cpp
  src/tactile_generator.cpp
  src/finger_pose_generator.cpp
  src/motion_support_generator.cpp
  src/range_generator.cpp
  src/generators_config.cpp)
target_link_libraries(contactfusion_generators PUBLIC contactfusion_fusion contactfusion_scene)
