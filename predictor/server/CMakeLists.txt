# The prediction server: a PredictionService on live DDS topics (contactfusion serve).
contactfusion_library(contactfusion_server server
  src/message_readings.cpp
  src/cycle_messages.cpp
  src/marker_messages.cpp
  src/input_monitor.cpp
  src/input_reorder.cpp
  src/reading_recorder.cpp
  src/reading_publisher.cpp
  src/hypothesis_sharing.cpp
  src/prediction_server.cpp)
target_link_libraries(contactfusion_server PUBLIC contactfusion_io contactfusion_dds)
