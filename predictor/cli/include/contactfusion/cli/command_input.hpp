#pragma once
/// @file
/// A command's line-oriented input: a file, or standard input for "-", with the name messages
/// use (`FILE:LINE` or `<stdin>:LINE`) and the folder relative paths inside it resolve against.

#include <filesystem>
#include <fstream>
#include <istream>
#include <string>

namespace contactfusion::predictor {

class CommandInput {
 public:
  /// Opens `path` ("-": `stdin_stream`, the current folder for relative paths).
  CommandInput(const std::string& path, std::istream& stdin_stream);
  /// False when the file could not be opened (the command reports it in its own words).
  bool ok() const { return in_ != nullptr; }
  std::istream& stream() { return *in_; }
  const std::string& name() const { return name_; }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::ifstream file_;
  std::istream* in_{nullptr};
  std::string name_;
  std::filesystem::path dir_;
};

}  // namespace contactfusion::predictor
