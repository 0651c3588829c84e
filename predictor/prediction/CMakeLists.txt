# What the robot's own model adds to fusion (paper §V-F, §VII): robot Null regions, contact
# attribution, surprise, touches, and the PredictionService that runs it all per cycle.
contactfusion_library(contactfusion_prediction prediction
  src/null_regions.cpp
  src/contact_attribution.cpp
  src/contact_confidence.cpp
  src/surprise_detector.cpp
  src/surprise_hold.cpp
  src/force_apportioning.cpp
  src/touch_episodes.cpp
  src/depth_preparer.cpp
  src/prediction_service.cpp)
target_link_libraries(contactfusion_prediction PUBLIC contactfusion_generators)
