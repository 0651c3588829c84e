# cmake -DOUTPUT=F.cpp -DCSS=report.css -DJS=report.js -P EmbedReportAssets.cmake
# Writes the validation report's stylesheet and script as two C++ strings, so the report
# opens offline and the assets stay readable files in the repository.
file(READ "${CSS}" css)
file(READ "${JS}" js)
foreach(text css js)
  string(FIND "${${text}}" ")cfasset\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "${text} holds the raw-string delimiter )cfasset\"")
  endif()
endforeach()
file(WRITE "${OUTPUT}" "// Generated from predictor/validation/report/ by cmake/EmbedReportAssets.cmake.\n"
  "namespace contactfusion::predictor {\n"
  "extern const char* const kReportCss;\nextern const char* const kReportJs;\n"
  "const char* const kReportCss = R\"cfasset(${css})cfasset\";\n"
  "const char* const kReportJs = R\"cfasset(${js})cfasset\";\n"
  "}  // namespace contactfusion::predictor\n")
