#include "contactfusion/cli/command_input.hpp"

namespace contactfusion::predictor {

CommandInput::CommandInput(const std::string& path, std::istream& stdin_stream)
    : name_(path == "-" ? "<stdin>" : path), dir_(std::filesystem::absolute(path == "-" ? "." : path).parent_path()) {
  if (path == "-") {
    in_ = &stdin_stream;
    return;
  }
  file_.open(path);
  if (file_.good()) in_ = &file_;
}

}  // namespace contactfusion::predictor
