#pragma once
/// @file
/// The commands' one way to write an output file: into a temporary file beside it, then a
/// rename, so a failed run leaves the previous file (or none) and never half of one.

#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>

#include "contactfusion/common/error.hpp"

namespace contactfusion::predictor {

/// Where an output named `path` really goes: through a symbolic link, the file it names (the
/// link stays a link); `direct` for an existing device or pipe (/dev/stdout), which is written
/// in place — renaming onto it would replace the device node.
struct OutputTarget {
  std::string path;
  bool direct{false};
};

inline OutputTarget ResolveOutput(const std::string& path) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (std::filesystem::exists(st) && !std::filesystem::is_regular_file(st)) return {path, true};
  if (std::filesystem::is_symlink(std::filesystem::symlink_status(path, ec))) {
    const std::filesystem::path target = std::filesystem::weakly_canonical(path, ec);
    if (!ec) return {target.string(), false};
  }
  return {path, false};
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
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    CF_THROW_UNLESS(false, path, ": cannot write (", ec.message(), ")");
  }
}

}  // namespace contactfusion::predictor
