#pragma once
/// @file
/// A robot as users describe it: one or more URDFs and how they compose (a hand attached to
/// an arm's flange with an offset), the base pose, and the sensors. The YAML reading lives
/// with the other configuration (predictor/robot_config_yaml.hpp); the structs and the
/// building live here.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "contactfusion/common/config_problem.hpp"
#include "contactfusion/common/enum_names.hpp"
#include "contactfusion/scene/mesh_loader.hpp"
#include "contactfusion/scene/robot_model.hpp"

namespace contactfusion::scene {

/// A pose written as translation (m) and roll-pitch-yaw (rad, URDF convention:
/// R = Rz(yaw) Ry(pitch) Rx(roll)).
struct PoseConfig {
  Eigen::Vector3d xyz{Eigen::Vector3d::Zero()};
  Eigen::Vector3d rpy{Eigen::Vector3d::Zero()};
  Eigen::Isometry3d ToIsometry() const;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("xyz", &xyz);
    a->Visit("rpy", &rpy);
  }
};

/// One URDF of the robot. The first is the root; each later one is attached to a link of
/// the robot built so far.
struct UrdfPartConfig {
  std::string file;        ///< path, relative to the robot config's folder
  std::string attach_to;   ///< parent link (empty for the first URDF)
  PoseConfig offset;       ///< pose of this URDF's root link in the parent link
  std::string joint_name;  ///< name of the fixed joint created (default: "<attach_to>_to_<root>")

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("file", &file);
    a->Visit("attach_to", &attach_to);
    a->Visit("offset", &offset);
    a->Visit("joint_name", &joint_name);
  }
};

/// The sign of a force-torque driver's wrench. The project's convention is what the
/// environment exerts on the hand, in S, at S's origin (`applied_to_hand`); many drivers
/// report what the sensor measures, the opposite (`measured_by_sensor`).
enum class WrenchConvention : std::uint8_t { kAppliedToHand, kMeasuredBySensor };
constexpr std::array<EnumName<WrenchConvention>, 2> EnumNames(WrenchConvention*) {
  return {{{WrenchConvention::kAppliedToHand, "applied_to_hand"}, {WrenchConvention::kMeasuredBySensor, "measured_by_sensor"}}};
}

/// A wrist force-torque sensor: its frame S on `link` (X_LS). The hand is every link beyond
/// `link`; its weight, compensated before contact is looked for, comes from their URDF
/// inertials unless `hand_mass` (and `hand_com`, in S) override them — many URDFs carry
/// placeholder inertials (`contactfusion calibrate-ft` estimates both from still poses).
struct ForceTorqueConfig {
  std::string link;
  PoseConfig pose;
  WrenchConvention wrench{WrenchConvention::kAppliedToHand};
  std::optional<double> hand_mass;           ///< kg
  std::optional<Eigen::Vector3d> hand_com;   ///< centre of mass in S (m)

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("link", &link);
    a->Visit("pose", &pose);
    a->Visit("wrench", &wrench);
    a->Visit("hand_mass", &hand_mass);
    a->Visit("hand_com", &hand_com);
  }
};

/// A tactile pad (like tactile_toolbox's taxel arrays): its frame P on `link`, centred on the
/// array, x along columns, y along rows, z the outward surface normal.
struct TactilePadConfig {
  std::string name;
  std::string link;
  PoseConfig pose;
  int rows{6};
  int cols{14};
  double pitch{0.0034};      ///< taxel spacing (m)
  double full_scale{1.0};    ///< sensor units of a full-scale reading (Eq. 4 floor)

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("name", &name);
    a->Visit("link", &link);
    a->Visit("pose", &pose);
    a->Visit("rows", &rows);
    a->Visit("cols", &cols);
    a->Visit("pitch", &pitch);
    a->Visit("full_scale", &full_scale);
  }
};

/// A depth camera: optical frame C (z forward, x right, y down) on `link`, or fixed in the
/// world when `link` is empty (then `pose` is the camera's pose in the world); pinhole
/// intrinsics in pixels. Every intrinsic is required: no camera's values stand in for another's.
struct DepthCameraConfig {
  std::string link;
  PoseConfig pose;
  int width{0};
  int height{0};
  double fx{0}, fy{0};
  double cx{-1}, cy{-1};
  /// m per axis: how far the robot's kinematics may put its hand from where this camera sees
  /// things (the hand–eye calibration); touches and camera disagreeing by about this much is
  /// the robot's error, not the object's. 0: exact.
  double hand_eye_sigma{0.0};

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("link", &link);
    a->Visit("pose", &pose);
    a->Visit("hand_eye_sigma", &hand_eye_sigma);
    a->Visit("width", &width);
    a->Visit("height", &height);
    a->Visit("fx", &fx);
    a->Visit("fy", &fy);
    a->Visit("cx", &cx);
    a->Visit("cy", &cy);
  }
};

/// A passively compliant joint (e.g. a finger's distal joint).
struct CompliantJointConfig {
  std::string joint;
  double stiffness{0.5};  ///< N·m/rad (revolute) or N/m (prismatic)

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("joint", &joint);
    a->Visit("stiffness", &stiffness);
  }
};

struct RobotConfig {
  std::vector<UrdfPartConfig> urdfs;
  PoseConfig base_pose;                     ///< pose of the root link in the world
  std::vector<std::string> package_paths;   ///< for package:// URIs, relative to the config
  /// Folders besides the URDFs' own and the package paths that meshes may come from
  /// (relative to the config); a mesh anywhere else is refused.
  std::vector<std::string> allowed_paths;
  int max_mesh_triangles{kDefaultMaxMeshTriangles};  ///< per mesh file; more is refused
  std::optional<ForceTorqueConfig> force_torque;
  std::vector<TactilePadConfig> tactile_pads;
  std::optional<DepthCameraConfig> depth_camera;
  std::vector<CompliantJointConfig> compliant_joints;
  /// m per axis (1σ): how far each joint origin of the model may be from the real robot's
  /// (its URDF's `<origin xyz>`, calibration left over). A touch then errs by that error
  /// carried through its configuration's chain, and the scene refinement weighs it so
  /// (scene::JointOriginJacobian). 0: the origins are exact.
  double joint_origin_sigma{0.0};
  /// Joint names as the robot's driver sends them → the model's (e.g. fr3_joint1 → panda_joint1).
  std::map<std::string, std::string> joint_map;
  /// Joints the driver sends that the model does not have (e.g. a gripper's), skipped; any
  /// other unknown name is refused.
  std::vector<std::string> ignore_joints;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("urdfs", &urdfs);
    a->Visit("base_pose", &base_pose);
    a->Visit("package_paths", &package_paths);
    a->Visit("allowed_paths", &allowed_paths);
    a->Visit("max_mesh_triangles", &max_mesh_triangles);
    a->Visit("force_torque", &force_torque);
    a->Visit("tactile_pads", &tactile_pads);
    a->Visit("depth_camera", &depth_camera);
    a->Visit("compliant_joints", &compliant_joints);
    a->Visit("joint_origin_sigma", &joint_origin_sigma);
    a->Visit("joint_map", &joint_map);
    a->Visit("ignore_joints", &ignore_joints);
  }
};

/// Problems that need no files (counts, ranges), with dotted paths.
ConfigProblems Validate(const RobotConfig& config);

/// A tactile pad resolved against the model.
struct TactilePad {
  std::string name;
  int link{-1};
  Eigen::Isometry3d X_LP{Eigen::Isometry3d::Identity()};
  int rows{0}, cols{0};
  double pitch{0}, full_scale{1};
  /// Centre of taxel (row, col) in the pad frame (m); row-major index = row · cols + col.
  Eigen::Vector3d TaxelInPad(int row, int col) const;
};

struct DepthCamera {
  int link{-1};  ///< −1: fixed in the world
  Eigen::Isometry3d X_LC{Eigen::Isometry3d::Identity()};
  int width{0}, height{0};
  double fx{0}, fy{0}, cx{0}, cy{0};
  double hand_eye_sigma{0};  ///< m per axis (DepthCameraConfig::hand_eye_sigma)
};

/// The robot ready to use: model, base pose and resolved sensors.
struct Robot {
  RobotModel model;
  Eigen::Isometry3d X_WB{Eigen::Isometry3d::Identity()};
  std::optional<std::pair<int, Eigen::Isometry3d>> force_torque;  ///< link, X_LS
  WrenchConvention wrench_convention{WrenchConvention::kAppliedToHand};
  std::optional<double> hand_mass;          ///< kg, overriding the URDF inertials beyond the sensor
  std::optional<Eigen::Vector3d> hand_com_S;  ///< m, in S, with hand_mass
  std::vector<TactilePad> tactile_pads;
  std::optional<DepthCamera> depth_camera;
  std::vector<std::pair<int, double>> compliant_joints;  ///< joint index, stiffness
  double joint_origin_sigma{0};  ///< m per axis (RobotConfig::joint_origin_sigma)
  std::map<std::string, std::string> joint_map;  ///< driver name → model joint name
  std::vector<std::string> ignore_joints;        ///< driver names skipped
};

/// Loads and composes the URDFs and resolves the sensors. `config_dir` resolves relative
/// paths; `source` names the config in messages.
/// @throws LoadError naming the config key and the missing link or joint.
Robot BuildRobot(const RobotConfig& config, const std::string& config_dir, const std::string& source);

}  // namespace contactfusion::scene
