#pragma once
/// @file
/// The server's --record: every reading in the order it was handed to the service, in the
/// readings codec `contactfusion replay` reads (depth images as raw float32 files in a folder
/// beside it), so a replay of the recording computes exactly the cycles the server published.
/// Written as `<file>.partial` and renamed onto the file by Close: an earlier file is replaced
/// only by a complete recording; one cut short stays as `<file>.partial`.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "contactfusion/io/readings.hpp"

namespace contactfusion::server {

class ReadingRecorder {
 public:
  /// @throws std::runtime_error naming `path` when it cannot be written, or its image folder
  /// (`<file>.depth`) exists already (an earlier recording's images).
  explicit ReadingRecorder(const std::string& path);
  /// One reading; `line` (when not empty) is its codec line as it was parsed, written instead
  /// of formatting it again. @return false once a write failed.
  bool Write(const predictor::Reading& reading, const std::string& line = "");
  /// Flushes and renames the recording onto its name; @return whether everything was written.
  bool Close();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string target_, writing_;  // the file (through a link) and the name written meanwhile
  bool direct_{false};            // a device or pipe: written in place
  std::filesystem::path image_dir_;
  std::string image_dir_name_;
  std::ofstream out_;
  std::uint64_t images_{0};
  bool ok_{true};
};

}  // namespace contactfusion::server
