#pragma once
/// @file
/// The system's belief about the scene: the robot model, its latest joint state, the objects
/// with their pose estimates (mean + 6×6 covariance) and stamps, and the environment. Keeps
/// the FCL and Bullet worlds in step with every update, samples object poses from their
/// covariance, and hands readers a consistent snapshot.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "contactfusion/common/refusal.hpp"
#include "contactfusion/common/timestamp.hpp"
#include "contactfusion/scene/collision_world.hpp"
#include "contactfusion/scene/kinematics.hpp"
#include "contactfusion/scene/object_config.hpp"
#include "contactfusion/scene/ray_caster.hpp"
#include "contactfusion/scene/robot_config.hpp"

namespace contactfusion::scene {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// A pose estimate. The covariance is over δ = [δp (m), δθ (rad)] in the world frame: a
/// sample is X = (p + δp, Exp(δθ) · R).
struct PoseEstimate {
  Eigen::Isometry3d X_WO{Eigen::Isometry3d::Identity()};
  Matrix6d covariance{Matrix6d::Zero()};
  Timestamp stamp;
};

/// σ of the position along its least certain direction (m): √ of the largest eigenvalue of
/// the covariance's position block.
double PositionSigma(const PoseEstimate& estimate);

/// `count` poses drawn from `estimate` with a seeded generator (same seed, same poses), into
/// `out` (its storage is reused). Valid for singular (PSD) covariances too.
void SamplePoses(const PoseEstimate& estimate, int count, std::uint64_t seed, std::vector<Eigen::Isometry3d>* out);

/// What readers see: a copy taken under the mirror's lock, never half-updated.
struct MirrorSnapshot {
  std::uint64_t version{0};          ///< increments with every accepted update
  Eigen::VectorXd q;                 ///< joint positions (dim model.num_positions())
  Timestamp joint_stamp;
  std::vector<Eigen::Isometry3d> X_WL;  ///< link poses at q
  std::vector<PoseEstimate> objects;    ///< per object index
};

class SceneMirror {
 public:
  /// Takes the robot and the objects (their configured poses become the first estimates,
  /// with zero covariance). Environment objects (e.g. the table) are part of the worlds too.
  SceneMirror(Robot robot, std::vector<SceneObject> objects);

  const Robot& robot() const { return robot_; }
  const RobotModel& model() const { return robot_.model; }
  const std::vector<SceneObject>& objects() const { return objects_; }
  std::optional<int> FindObject(const std::string& name) const;

  /// Joint positions by name; unknown names or non-finite values are refused with a reason.
  std::optional<Refusal> SetJointPositions(const std::vector<std::string>& names,
                                               const std::vector<double>& values, Timestamp stamp);
  /// The same for a whole configuration vector. @pre q.size() == num_positions.
  std::optional<Refusal> SetConfiguration(const Eigen::VectorXd& q, Timestamp stamp);
  /// A new pose estimate. Refused: unknown object, non-finite values, a covariance that is
  /// not symmetric positive semi-definite.
  std::optional<Refusal> SetObjectEstimate(int object, const PoseEstimate& estimate);

  /// `count` poses drawn from the object's estimate with a seeded generator (same seed,
  /// same poses).
  std::vector<Eigen::Isometry3d> SampleObjectPoses(int object, int count, std::uint64_t seed) const;
  /// The same into `out` (reuses its storage: no allocation once it is large enough).
  void SampleObjectPoses(int object, int count, std::uint64_t seed, std::vector<Eigen::Isometry3d>* out) const;

  MirrorSnapshot Snapshot() const;
  /// The same into `out`, reusing its storage (the 1 kHz loop allocates nothing).
  void Snapshot(MirrorSnapshot* out) const;
  const KinematicsData& kinematics() const { return kinematics_; }
  /// FCL world in step with the latest update (objects at their mean poses).
  const CollisionWorld& collision() const { return *collision_; }
  /// Bullet world in step with the latest update.
  const RayCaster& rays() const { return *rays_; }

 private:
  void Publish();

  Robot robot_;
  std::vector<SceneObject> objects_;
  KinematicsData kinematics_;
  Timestamp joint_stamp_;
  Eigen::VectorXd q_scratch_;
  std::vector<std::string> names_scratch_;  // joint_map / ignore_joints applied
  std::vector<double> values_scratch_;
  std::vector<PoseEstimate> estimates_;
  std::unique_ptr<CollisionWorld> collision_;
  std::unique_ptr<RayCaster> rays_;
  mutable std::mutex mutex_;
  MirrorSnapshot published_;
};

/// Why `covariance` is not a valid 6×6 covariance (symmetric PSD, finite, no variance above
/// kMaxVariance, object_config.hpp), or nullopt.
std::optional<Refusal> CheckCovariance(const Matrix6d& covariance);

}  // namespace contactfusion::scene
