#pragma once
/// @file
/// The server's --record: every reading in the order it was handed to the service, in the
/// readings codec `contactfusion replay` reads (depth images as raw float32 files in a folder
/// beside it), so a replay of the recording computes exactly the cycles the server published.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "contactfusion/io/readings.hpp"

namespace contactfusion::server {

class ReadingRecorder {
 public:
  /// @throws std::runtime_error naming `path` when it or its image folder cannot be written.
  explicit ReadingRecorder(const std::string& path);
  /// One reading; `line` (when not empty) is its codec line as it was parsed, written instead
  /// of formatting it again. @return false once a write failed.
  bool Write(const predictor::Reading& reading, const std::string& line = "");
  /// Flushes; @return whether everything was written.
  bool Close();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::filesystem::path image_dir_;
  std::string image_dir_name_;
  std::ofstream out_;
  std::uint64_t images_{0};
  bool ok_{true};
};

}  // namespace contactfusion::server
