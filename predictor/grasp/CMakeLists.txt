# The grasp primitive a controller runs on the service's contacts (paper §VI-B).
contactfusion_library(contactfusion_grasp grasp
  src/grasp_controller.cpp)
target_link_libraries(contactfusion_grasp PUBLIC contactfusion_prediction)
