#include "contactfusion/common/file_reader.hpp"

#include <filesystem>
#include <fstream>

#include "contactfusion/common/error.hpp"

namespace contactfusion {

std::string ReadWholeFile(const std::string& path, const std::string& what, std::size_t max_bytes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  CF_THROW_UNLESS(fs::exists(st), path, ": cannot open ", what, " (no such file)");
  CF_THROW_UNLESS(!fs::is_directory(st), path, ": is a folder, not ", what);
  // A pipe (e.g. `<(...)`) is read to its end; a device or socket is refused: /dev/zero and
  // /dev/urandom never end.
  CF_THROW_UNLESS(fs::is_regular_file(st) || fs::is_fifo(st), path, ": is a device or socket, not ", what);
  std::ifstream in(path, std::ios::binary);
  CF_THROW_UNLESS(in.good(), path, ": cannot open ", what);
  std::string bytes;
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    bytes.append(buffer, static_cast<std::size_t>(in.gcount()));
    CF_THROW_UNLESS(bytes.size() <= max_bytes, path, ": longer than ", max_bytes >> 20, " MiB, more than ", what, " can be");
  }
  CF_THROW_UNLESS(in.eof(), path, ": cannot read ", what);
  return bytes;
}

bool IsInsideFolder(const std::filesystem::path& file, const std::filesystem::path& folder) {
  auto f = file.begin();
  for (auto d = folder.begin(); d != folder.end(); ++d, ++f) {
    if (d->empty()) continue;  // a trailing separator
    if (f == file.end() || *f != *d) return false;
  }
  return true;
}

}  // namespace contactfusion
