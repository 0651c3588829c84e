#pragma once
/// @file
/// Proximity queries with FCL 0.7: the robot's links and the objects and environment around
/// it, with a broadphase. Contacts (point, normal, depth, link, object), distances per
/// link–object pair, point-to-surface distances, robot self-collision with adjacent links
/// skipped and allowed pairs.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <limits>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "contactfusion/scene/geometry.hpp"
#include "contactfusion/scene/kinematics.hpp"
#include "contactfusion/scene/robot_model.hpp"

namespace contactfusion::scene {

/// One contact between a robot link and an object (world frame).
struct ContactPoint {
  Eigen::Vector3d p_W{Eigen::Vector3d::Zero()};  ///< contact point (m)
  Eigen::Vector3d n_W{Eigen::Vector3d::UnitZ()};  ///< unit normal, from the object towards the link
  double depth{0.0};                               ///< penetration (m), ≥ 0
  int link{-1};
  int object{-1};
};

struct ContactRequest {
  int max_contacts_per_pair{4};
};

struct ContactResult {
  std::vector<ContactPoint> contacts;  ///< sorted by link, then object
};

/// Closest points of a link and an object.
struct PairDistance {
  int link{-1};
  int object{-1};
  double distance{0.0};  ///< ≥ 0; 0 when they touch or overlap
  Eigen::Vector3d p_link_W{Eigen::Vector3d::Zero()};
  Eigen::Vector3d p_object_W{Eigen::Vector3d::Zero()};
};

class CollisionWorld {
 public:
  /// Builds one FCL object per collision shape of every link; mesh BVHs are built once here.
  explicit CollisionWorld(const RobotModel& model);
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  /// Adds an object (or a piece of environment, e.g. the table) made of shapes in its frame
  /// O, at X_WO. Returns its index. @throws LoadError for an empty shape list.
  int AddObject(const std::string& name, const std::vector<PlacedGeometry>& shapes, const Eigen::Isometry3d& X_WO,
                bool environment = false);
  void SetObjectPose(int object, const Eigen::Isometry3d& X_WO);
  /// Moves the robot's shapes to the link poses of `data`. O(shapes).
  void SetRobotPoses(const KinematicsData& data);

  int num_objects() const;
  const std::string& object_name(int object) const;
  bool is_environment(int object) const;
  const Eigen::Isometry3d& object_pose(int object) const;

  /// Link–object contacts through the broadphase (objects and environment).
  void RobotContacts(const ContactRequest& request, ContactResult* result) const;
  /// Distance between one link and one object (min over their shapes).
  PairDistance LinkObjectDistance(int link, int object) const;
  /// Every link–object pair, link-major.
  std::vector<PairDistance> Distances() const;
  /// Distance from p_W to the robot's surface (0 inside a link); `link` receives the nearest.
  double DistanceToRobot(const Eigen::Vector3d& p_W, int* link = nullptr) const;
  /// Distance from p_W to an object's surface (0 inside). Exact when it is ≤ max_distance;
  /// otherwise some value > max_distance (a bound from the shapes' boxes, cheaper to get).
  double DistanceToObject(const Eigen::Vector3d& p_W, int object,
                          double max_distance = std::numeric_limits<double>::infinity()) const;

  /// Never reports this link pair as self-collision (adjacent links are allowed already).
  void AllowSelfCollision(int link_a, int link_b);
  /// Link pairs in collision, excluding adjacent and allowed pairs; sorted.
  std::vector<std::pair<int, int>> SelfCollisions() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace contactfusion::scene
