# The validation experiment (paper §VI-A, Table I): scenario, sensor models, protocol,
# metrics and the report; the surprise and the grasping (§VI-B) experiments on the same
# world. The reports' stylesheet and scripts are files of their own, embedded at build time.
set(report_assets ${CMAKE_CURRENT_SOURCE_DIR}/report/report.css ${CMAKE_CURRENT_SOURCE_DIR}/report/report.js
  ${CMAKE_CURRENT_SOURCE_DIR}/report/grasp_report.js ${CMAKE_CURRENT_SOURCE_DIR}/report/view3d.js)
set(report_assets_cpp ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp)
add_custom_command(OUTPUT ${report_assets_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${report_assets_cpp} -DCSS=${CMAKE_CURRENT_SOURCE_DIR}/report/report.css
          -DJS=${CMAKE_CURRENT_SOURCE_DIR}/report/report.js
          -DGRASP_JS=${CMAKE_CURRENT_SOURCE_DIR}/report/grasp_report.js -DVIEW_JS=${CMAKE_CURRENT_SOURCE_DIR}/report/view3d.js -P ${PROJECT_SOURCE_DIR}/cmake/EmbedReportAssets.cmake
  DEPENDS ${report_assets} ${PROJECT_SOURCE_DIR}/cmake/EmbedReportAssets.cmake
  COMMENT "Embedding the report's stylesheet and script")
contactfusion_library(contactfusion_validation validation
  src/scenario.cpp
  src/sensor_models.cpp
  src/touch_simulation.cpp
  src/runner.cpp
  src/surprise_experiment.cpp
  src/surprise_report.cpp
  src/refinement_audit.cpp
  src/paired_difference.cpp
  src/grasp_experiment.cpp
  src/grasp_report.cpp
  src/touch_metrics.cpp
  src/confidence_fit.cpp
  src/report.cpp
  ${report_assets_cpp})
target_link_libraries(contactfusion_validation PUBLIC contactfusion_io contactfusion_scene_sim contactfusion_grasp)
