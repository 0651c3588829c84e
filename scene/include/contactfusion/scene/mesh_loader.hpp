#pragma once
/// @file
/// Mesh files through assimp (STL ascii/binary, OBJ, DAE) and resolution of mesh URIs.

#include <memory>
#include <string>
#include <vector>

#include "contactfusion/scene/geometry.hpp"

namespace contactfusion::scene {

/// Loads a mesh file into metres with z up, scaled by `scale`. Keeps only triangles (line
/// and point elements of real OBJ files are dropped); a missing material file is ignored.
/// DAE: the file's `<unit meter>` and `<up_axis>` are read and applied here (assimp's own
/// up-axis rotation is switched off).
/// At most `max_triangles` (a robot's collision meshes have thousands, a scanned object a
/// few hundred thousand); a file more than 200 bytes per allowed triangle is refused unread.
/// @throws LoadError naming the file when it cannot be read, has no triangles or too many.
inline constexpr int kDefaultMaxMeshTriangles = 2000000;
std::shared_ptr<const TriangleMesh> LoadMesh(const std::string& path,
                                             const Eigen::Vector3d& scale = Eigen::Vector3d::Ones(),
                                             int max_triangles = kDefaultMaxMeshTriangles);

/// Where to look for `package://NAME/rest`, `file://…` and relative mesh URIs.
struct MeshSearch {
  std::string model_dir;                  ///< folder of the URDF that names the mesh
  std::vector<std::string> package_paths;  ///< configured folders, each holding packages
  /// Also split CONTACTFUSION_PACKAGE_PATH and ROS_PACKAGE_PATH (colon-separated).
  bool use_environment{true};
  /// Further folders meshes may come from. A mesh must lie (symbolic links followed) under
  /// model_dir, a package path or one of these: a URDF naming file:///etc/passwd or
  /// ../../secret must not make the program open it.
  std::vector<std::string> allowed_paths;
};

/// The candidate files for `uri`, in the order they are tried: for package://NAME/rest,
/// every search path P as P/NAME/rest (and P/rest if P itself is the package NAME), then
/// model_dir/NAME/rest, then model_dir/rest; `file://` absolute paths; other relative paths
/// against model_dir.
std::vector<std::string> MeshCandidates(const std::string& uri, const MeshSearch& search);

/// The first existing candidate. @throws LoadError listing every path tried, or naming the
/// folders allowed when the file found lies outside them.
std::string ResolveMeshUri(const std::string& uri, const MeshSearch& search);

}  // namespace contactfusion::scene
