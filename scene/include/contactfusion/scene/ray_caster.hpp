#pragma once
/// @file
/// Ray casts with Bullet (double precision, margins ≤ 0.1 mm) against the robot's links and
/// the objects: first hit, normal and body, one ray or a batch. Not thread-safe (scene/README.md "Pitfalls":
/// one Bullet world per thread).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <memory>
#include <string>
#include <vector>

#include "contactfusion/scene/geometry.hpp"
#include "contactfusion/scene/kinematics.hpp"
#include "contactfusion/scene/robot_model.hpp"

namespace contactfusion::scene {

/// What a ray hit.
struct BodyRef {
  enum class Kind : std::uint8_t { kNone, kLink, kObject };
  Kind kind{Kind::kNone};
  int index{-1};  ///< link or object index
  bool operator==(const BodyRef& o) const { return kind == o.kind && index == o.index; }
};

struct RayHit {
  bool hit{false};
  double fraction{1.0};                          ///< along from → to, in [0, 1]
  Eigen::Vector3d p_W{Eigen::Vector3d::Zero()};  ///< first hit (m)
  Eigen::Vector3d n_W{Eigen::Vector3d::Zero()};  ///< surface normal at the hit, facing the ray
  BodyRef body;
};

struct Ray {
  Eigen::Vector3d from_W, to_W;
};

class RayCaster {
 public:
  /// An empty world; AddRobot() and AddObject() fill it.
  RayCaster();
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  /// Adds the collision shapes of every link (`visual`: the visual shapes instead); with
  /// `links`, only those links (e.g. the hand).
  void AddRobot(const RobotModel& model, bool visual = false, const std::vector<int>* links = nullptr);
  /// Adds an object at X_WO; returns its index.
  int AddObject(const std::string& name, const std::vector<PlacedGeometry>& shapes, const Eigen::Isometry3d& X_WO);
  void SetObjectPose(int object, const Eigen::Isometry3d& X_WO);
  void SetRobotPoses(const KinematicsData& data);

  /// The first hit along the segment from → to.
  RayHit Cast(const Eigen::Vector3d& from_W, const Eigen::Vector3d& to_W) const;
  /// How many mesh triangles the segment from → to crosses, each counted (two coincident
  /// faces count two; primitives are not counted): ray parity for inside tests.
  int MeshCrossings(const Eigen::Vector3d& from_W, const Eigen::Vector3d& to_W) const;
  /// One Cast per ray (Bullet has no batch ray test in C++); `hits` is resized.
  void CastBatch(const std::vector<Ray>& rays, std::vector<RayHit>* hits) const;
  /// Distance between a sphere at c_W and a convex object (GJK, Bullet), for cross-checks
  /// with FCL; negative when they overlap. @pre the object's shapes are convex primitives.
  double SphereConvexDistance(double radius, const Eigen::Vector3d& c_W, int object) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace contactfusion::scene
