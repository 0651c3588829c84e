#pragma once
/// @file
/// The one way configs, URDFs and images are read whole: a file or a pipe, never a folder or
/// a device (/dev/zero never ends), and at most a size beyond which no such file is real.

#include <cstddef>
#include <filesystem>
#include <string>

namespace contactfusion {

/// 64 MiB: larger than any config, URDF or depth PNG of ours by a factor of a hundred.
inline constexpr std::size_t kMaxInputFileBytes = std::size_t{64} << 20;

/// The bytes of `path`. @throws LoadError naming the path and `what` ("the URDF file") when it
/// is missing, a folder, a device or socket, unreadable, or longer than `max_bytes`.
std::string ReadWholeFile(const std::string& path, const std::string& what, std::size_t max_bytes = kMaxInputFileBytes);

/// True when `file` lies in `folder` or below it, comparing whole path elements (both already
/// resolved by the caller: canonical, absolute). The one check behind every "files may only
/// come from these folders" rule (meshes, a reading's images).
bool IsInsideFolder(const std::filesystem::path& file, const std::filesystem::path& folder);

}  // namespace contactfusion
