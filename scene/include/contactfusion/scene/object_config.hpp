#pragma once
/// @file
/// Objects and environment around the robot as users describe them (a mesh file or a
/// primitive, and a pose). YAML reading: predictor/io/scene_config_yaml.hpp.

#include <string>
#include <vector>

#include "contactfusion/scene/geometry.hpp"
#include "contactfusion/scene/robot_config.hpp"

namespace contactfusion::scene {

/// One object: exactly one of `mesh`, `box`, `cylinder` (radius, length) or `sphere`.
/// The largest variance an object estimate may carry (m² or rad²: σ of 100 m or 100 rad), and
/// the farthest an object may be from the world origin (m). Beyond them a finite number still
/// overflows the products of sampling and refinement.
inline constexpr double kMaxVariance = 1e4;
inline constexpr double kMaxObjectDistance = 1e4;

struct ObjectConfig {
  std::string name;
  std::string mesh;                                 ///< path, relative to the config's folder
  Eigen::Vector3d mesh_scale{Eigen::Vector3d::Ones()};
  std::vector<double> box;                          ///< full extents [x, y, z] (m)
  std::vector<double> cylinder;                     ///< [radius, length] (m), along z
  double sphere{0.0};                               ///< radius (m)
  PoseConfig pose;                                  ///< pose of the object frame in the world
  bool environment{false};                          ///< e.g. the table: never a contact target
  /// The uncertainty of `pose` as the robot knows it (σ per axis, world frame): position (m)
  /// and rotation (rad). 0: exactly known. The mirror starts from this covariance until a
  /// pose message replaces it.
  double position_sigma{0.0};
  double rotation_sigma{0.0};

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("name", &name);
    a->Visit("mesh", &mesh);
    a->Visit("mesh_scale", &mesh_scale);
    a->Visit("box", &box);
    a->Visit("cylinder", &cylinder);
    a->Visit("sphere", &sphere);
    a->Visit("pose", &pose);
    a->Visit("environment", &environment);
    a->Visit("position_sigma", &position_sigma);
    a->Visit("rotation_sigma", &rotation_sigma);
  }
};

struct SceneObjectsConfig {
  std::vector<ObjectConfig> objects;
  /// Folders besides the scene file's own that meshes may come from (relative to the file);
  /// a mesh anywhere else is refused (MeshSearch).
  std::vector<std::string> allowed_paths;
  int max_mesh_triangles{kDefaultMaxMeshTriangles};  ///< per mesh file; more is refused

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("objects", &objects);
    a->Visit("allowed_paths", &allowed_paths);
    a->Visit("max_mesh_triangles", &max_mesh_triangles);
  }
};

/// An object ready to use.
struct SceneObject {
  std::string name;
  std::vector<PlacedGeometry> shapes;  ///< in the object frame
  Eigen::Isometry3d X_WO{Eigen::Isometry3d::Identity()};
  bool environment{false};
  /// Covariance of X_WO over [δp, δθ] (world frame; m², rad²), diagonal from the config's σs.
  Eigen::Matrix<double, 6, 6> covariance{Eigen::Matrix<double, 6, 6>::Zero()};
};

/// Loads meshes and checks each object. @throws LoadError naming `source`, the object and
/// the key (missing mesh file, no or several geometries, bad dimensions).
std::vector<SceneObject> BuildObjects(const SceneObjectsConfig& config, const std::string& config_dir,
                                      const std::string& source);

}  // namespace contactfusion::scene
