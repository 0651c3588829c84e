#pragma once
/// @file
/// The commands' one way to write an output file: into a temporary file beside it, flushed to
/// disk (fsync), then a rename, so a failed run or a power cut leaves the previous file (or
/// none) and never half of one — at once (WriteAtomically) or for files streamed over a whole
/// run (PendingFiles). `-` is standard output.

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>
#include <system_error>

#include "contactfusion/common/error.hpp"

namespace contactfusion {

/// Where an output named `path` really goes: through a symbolic link, the file it names (the
/// link stays a link); `direct` for an existing device or pipe (/dev/stdout), which is written
/// in place — renaming onto it would replace the device node.
struct OutputTarget {
  std::string path;
  bool direct{false};
};

inline OutputTarget ResolveOutput(const std::string& path) {
  if (path == "-") return {"/dev/stdout", true};
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (std::filesystem::exists(st) && !std::filesystem::is_regular_file(st)) return {path, true};
  if (std::filesystem::is_symlink(std::filesystem::symlink_status(path, ec))) {
    const std::filesystem::path target = std::filesystem::weakly_canonical(path, ec);
    if (!ec) return {target.string(), false};
  }
  return {path, false};
}

/// Flushes a written file to the disk, and after a rename the folder that holds the new name
/// (what makes the rename itself survive a power cut). Best effort: a file system without
/// fsync (some FUSE mounts) must not fail a run that wrote its data.
inline void SyncToDisk(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return;
  (void)::fsync(fd);
  ::close(fd);
}

inline void RenameSynced(const std::string& from, const std::string& to, std::error_code& ec) {
  SyncToDisk(from);
  std::filesystem::rename(from, to, ec);
  if (!ec) SyncToDisk(std::filesystem::absolute(to).parent_path().string());
}

/// Calls `write(temporary_path)` and renames the result onto the output `requested` names
/// (ResolveOutput; a device is written directly); `suffix` ends the temporary name (some
/// writers choose their format by extension). The temporary file is removed when `write`
/// throws or the rename fails. @throws LoadError naming the path.
template <class WriteFn>
void WriteAtomically(const std::string& requested, const std::string& suffix, WriteFn write) {
  const OutputTarget target = ResolveOutput(requested);
  if (target.direct) {
    write(target.path);
    return;
  }
  const std::string& path = target.path;
  const std::string tmp = path + ".partial" + suffix;
  try {
    write(tmp);
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  std::error_code ec;
  RenameSynced(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    CF_THROW_UNLESS(false, path, ": cannot write (", ec.message(), ")");
  }
}

// Output files under construction: each written as `<path>.partial` and renamed onto its path
// by Commit(); whatever is not committed is removed.
class PendingFiles {
 public:
  PendingFiles() = default;
  PendingFiles(const PendingFiles&) = delete;
  PendingFiles& operator=(const PendingFiles&) = delete;
  ~PendingFiles() {
    for (const auto& [path, partial] : files_) std::remove(partial.c_str());
  }
  /// The name to write `path` under: a temporary one beside it; through a symbolic link, beside
  /// the file it names (the link stays); a device or pipe (/dev/stdout) is written directly.
  std::string Add(const std::string& path) {
    const OutputTarget target = ResolveOutput(path);
    if (target.direct) return target.path;
    files_.emplace_back(target.path, target.path + ".partial");
    return files_.back().second;
  }
  /// Renames every file onto its path; the first failure as a message (the rest removed).
  std::optional<std::string> Commit() {
    std::optional<std::string> failure;
    for (const auto& [path, partial] : files_) {
      std::error_code ec;
      if (!failure) RenameSynced(partial, path, ec);
      if (ec) failure = path + ": cannot write (" + ec.message() + ")";
      std::remove(partial.c_str());  // no-op once renamed
    }
    files_.clear();
    return failure;
  }

 private:
  std::vector<std::pair<std::string, std::string>> files_;
};

}  // namespace contactfusion
