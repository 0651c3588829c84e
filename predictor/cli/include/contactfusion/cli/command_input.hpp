#pragma once
/// @file
/// A command's line-oriented input: a file, or standard input for "-", with the name messages
/// use (`FILE:LINE` or `<stdin>:LINE`), the folder relative paths inside it resolve against, and
/// a cap on the length of a line.

#include <filesystem>
#include <fstream>
#include <cstdint>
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
  /// The next line (without its newline) into `line`; false at the end. A line longer than
  /// kMaxLineBytes is an InputError naming it (`/dev/zero` as input used to grow without bound).
  bool NextLine(std::string* line);
  /// 64 MiB: a batch of 100,000 hypotheses or an inline depth image is well below it.
  static constexpr std::size_t kMaxLineBytes = std::size_t{64} << 20;
  const std::string& name() const { return name_; }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::ifstream file_;
  std::istream* in_{nullptr};
  std::string name_;
  std::filesystem::path dir_;
  std::uint64_t line_{0};
};

}  // namespace contactfusion::predictor
