# Base utilities shared by every module (errors, logging, ids, time); no algorithms.
contactfusion_library(contactfusion_common common src/log.cpp src/error.cpp)
target_link_libraries(contactfusion_common PUBLIC spdlog::spdlog)
