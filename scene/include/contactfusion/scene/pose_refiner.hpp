#pragma once
/// @file
/// Scene refinement from contacts: the maximum a posteriori pose of an object given contact
/// points that lie on its surface and a prior (mean, covariance), by Gauss–Newton on the
/// signed distances; the result updates the scene mirror's estimate.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vector>

#include "contactfusion/scene/object_sdf.hpp"
#include "contactfusion/scene/scene_mirror.hpp"

namespace contactfusion::scene {

struct RefinerConfig {
  double contact_sigma{0.003};  ///< σ of a contact point off the surface (m)
  int max_iterations{30};
  /// > 0: a Cauchy loss of this scale (m), so points that belong to something else (another
  /// object, the robot) lose their pull; 0: plain least squares.
  double robust_scale{0.0};
  /// Also start from ±1σ along each translation axis and keep the best (few points near an
  /// edge can fall onto the wrong face); false: from the prior mean only.
  bool multi_start{true};
  /// > 0: the patches were felt by a robot whose kinematics may put its hand off from the frame
  /// of the other points (the camera's) by one translation b common to every patch, σ per axis
  /// (m) — the hand–eye calibration. b is estimated beside the pose (RefinedPose::common_offset),
  /// so where touches and camera disagree by about that much the offset takes it, not the
  /// object. 0: no common offset (a patch's own TouchPatch::offset_basis may still move it).
  double touch_offset_sigma{0.0};
  /// A patch's minimum skips the points that provably cannot hold it (a Lipschitz bound from
  /// where each was last evaluated): the same result, fewer distance evaluations. false: every
  /// point every iteration (the baseline the benchmark and the test compare with).
  bool bound_patch_search{true};
  /// Where Gauss–Newton starts instead of the prior's mean (the prior still weighs as the
  /// prior): the pose, the common offset and the basis coordinates an earlier solve of the
  /// same object reached (coordinates of another length than the patches' bases are ignored).
  bool warm_start{false};
  Eigen::Isometry3d start_X_WO{Eigen::Isometry3d::Identity()};
  Eigen::Vector3d start_touch_offset{Eigen::Vector3d::Zero()};
  Eigen::VectorXd start_basis_coordinates;
};

/// A touch given as the robot's surface around where it was felt (world points) rather than as
/// one point: the object touched that surface somewhere and penetrates it nowhere, so the
/// minimum of its signed distance over the patch is 0. Unbiased where a single robot surface
/// point is not — every robot surface point but the true contact lies outside the object, so a
/// point off the contact says "the surface is further out" (measured: 5–11 mm mean).
///
/// A robot's kinematics err by different amounts at different configurations (an error in a
/// joint origin turns with the joints after it): `offset_basis` says how, as the patch's offset
/// from the other points' frame B z for coordinates z ~ N(0, I) that every patch shares (e.g.
/// σ times the touching link's JointOriginJacobian less the camera's: joints both paths share
/// cancel, and two touches at nearby configurations err alike). Empty: no offset but the common
/// one (RefinerConfig::touch_offset_sigma). Bases narrower than the widest count as padded with
/// zero columns; a basis that is not finite counts as empty.
struct TouchPatch {
  std::vector<Eigen::Vector3d> points_W;
  double sigma{0.003};  ///< of the minimum's zero (m): the simulator's penetration, the field's grid
  Eigen::Matrix<double, 3, Eigen::Dynamic> offset_basis;
};

struct RefinedPose {
  scene::PoseEstimate estimate;  ///< MAP pose and the covariance H⁻¹ (same δ convention as the mirror)
  /// Where the last patch's points q lie in the other points' frame: q + touch_offset, with
  /// touch_offset = common_offset + its offset_basis · basis_coordinates (0 without offsets).
  Eigen::Vector3d touch_offset{Eigen::Vector3d::Zero()};
  Eigen::Vector3d common_offset{Eigen::Vector3d::Zero()};  ///< b (RefinerConfig::touch_offset_sigma)
  /// z, as wide as the widest offset_basis (empty without): 0 where no patch's basis moves.
  Eigen::VectorXd basis_coordinates;
  /// The pose in the touching robot's frame at the last patch — translated by −touch_offset,
  /// its covariance that of the difference — what that robot's kinematics must aim at near
  /// that configuration (= estimate when no offset).
  scene::PoseEstimate as_touched;
  int iterations{0};
  double rms_distance{0.0};  ///< of the contacts to the refined surface (m)
};

/// @pre prior.covariance is symmetric positive definite on the constrained axes (a singular
///      prior is regularised with 1e-9 m² / rad²).
/// `sigmas`, when not empty, gives each point its own σ (m) instead of config.contact_sigma
/// (depth points and touches in one estimate). @pre sigmas empty or one per point, each > 0.
/// `patches`: touches, each a residual min over its points (TouchPatch), beside the points.
RefinedPose RefinePose(const scene::ObjectSdf& sdf, const scene::PoseEstimate& prior,
                       const std::vector<Eigen::Vector3d>& contacts_W, const RefinerConfig& config = {},
                       const std::vector<double>& sigmas = {}, const std::vector<TouchPatch>& patches = {});

}  // namespace contactfusion::scene
