# cmake -DOUTPUT=F.cpp -DCSS=report.css -DJS=report.js -DGRASP_JS=grasp_report.js -DVIEW_JS=view3d.js
#       -P EmbedReportAssets.cmake
# Writes the reports' stylesheet and scripts as C++ strings, so a report opens offline and
# the assets stay readable files in the repository.
file(READ "${CSS}" css)
file(READ "${JS}" js)
file(READ "${GRASP_JS}" grasp_js)
file(READ "${VIEW_JS}" view_js)
foreach(text css js grasp_js view_js)
  string(FIND "${${text}}" ")cfasset\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "${text} holds the raw-string delimiter )cfasset\"")
  endif()
endforeach()
file(WRITE "${OUTPUT}" "// Generated from predictor/validation/report/ by cmake/EmbedReportAssets.cmake.\n"
  "namespace contactfusion::predictor {\n"
  "extern const char* const kReportCss;\nextern const char* const kReportJs;\nextern const char* const kGraspReportJs;\n"
  "extern const char* const kView3dJs;\n"
  "const char* const kReportCss = R\"cfasset(${css})cfasset\";\n"
  "const char* const kReportJs = R\"cfasset(${js})cfasset\";\n"
  "const char* const kGraspReportJs = R\"cfasset(${grasp_js})cfasset\";\n"
  "const char* const kView3dJs = R\"cfasset(${view_js})cfasset\";\n"
  "}  // namespace contactfusion::predictor\n")
