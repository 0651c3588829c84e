#pragma once
/// @file
/// RobotModel from URDF through urdfdom, with meshes through assimp.

#include <string>
#include <vector>

#include "contactfusion/scene/mesh_loader.hpp"
#include "contactfusion/scene/robot_model.hpp"

namespace contactfusion::scene {

struct UrdfOptions {
  std::vector<std::string> package_paths;  ///< searched first for package:// URIs
  bool use_environment{true};              ///< also CONTACTFUSION_PACKAGE_PATH, ROS_PACKAGE_PATH
  bool load_visual_meshes{true};
  std::vector<std::string> allowed_paths;  ///< meshes may also come from these (MeshSearch)
  int max_mesh_triangles{kDefaultMaxMeshTriangles};  ///< per mesh file (LoadMesh)
};

/// Loads a URDF file: revolute, continuous, prismatic, fixed and mimic joints with limits;
/// box, cylinder, sphere and mesh geometry with scale.
/// @throws LoadError naming the file and the link or joint: malformed XML, floating or
///         planar joints (not supported: a floating base is the base pose), a mesh that is
///         missing (with every path tried) or unreadable.
RobotModel LoadUrdf(const std::string& path, const UrdfOptions& options = {});

/// The same from URDF text; `model_dir` resolves relative mesh URIs, `name` names it in errors.
RobotModel ParseUrdf(const std::string& xml, const std::string& model_dir, const std::string& name,
                     const UrdfOptions& options = {});

}  // namespace contactfusion::scene
