#include "contactfusion/cli/command_input.hpp"

#include "contactfusion/io/fuse_records.hpp"  // InputError

namespace contactfusion::predictor {

CommandInput::CommandInput(const std::string& path, std::istream& stdin_stream)
    : name_(path == "-" ? "<stdin>" : path), dir_(std::filesystem::absolute(path == "-" ? "." : path).parent_path()) {
  if (path == "-") {
    in_ = &stdin_stream;
    return;
  }
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return;  // a folder opens, then reads as nothing
  file_.open(path);
  if (file_.good()) in_ = &file_;
}

bool CommandInput::NextLine(std::string* line) {
  line->clear();
  std::streambuf* buffer = in_->rdbuf();
  for (;;) {
    const int c = buffer->sbumpc();
    if (c == std::char_traits<char>::eof()) {
      in_->setstate(std::ios::eofbit);
      if (line->empty()) return false;
      ++line_;
      return true;
    }
    if (c == '\n') {
      ++line_;
      return true;
    }
    if (line->size() >= kMaxLineBytes)
      throw InputError(name_ + ":" + std::to_string(line_ + 1) + ": a line longer than " +
                       std::to_string(kMaxLineBytes >> 20) + " MiB (is this the right file?)");
    line->push_back(static_cast<char>(c));
  }
}

}  // namespace contactfusion::predictor
