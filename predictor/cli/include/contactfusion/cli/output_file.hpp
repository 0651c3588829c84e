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

/// Calls `write(temporary_path)` and renames the result onto `path`; `suffix` ends the
/// temporary name (some writers choose their format by extension). The temporary file is
/// removed when `write` throws or the rename fails. @throws LoadError naming `path`.
template <class WriteFn>
void WriteAtomically(const std::string& path, const std::string& suffix, WriteFn write) {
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
