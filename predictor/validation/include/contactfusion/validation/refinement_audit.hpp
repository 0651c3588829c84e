#pragma once
/// @file
/// Whether refinement moved an object's estimate as far as its information allowed, and how
/// many objects it must leave worse than the camera alone even so.
///
/// Refinement moves the camera's estimate x_c by Δ = x_r − x_c. For the posterior mean of a
/// correct model the remaining error e_r = x_r − x is independent of Δ (Δ is a function of
/// the data, e_r is orthogonal to every such function), so e_r ~ N(0, P_r) whatever Δ was, and
/// the camera's error is e_r − Δ. An object then ends worse than with the camera alone
/// whenever e_r happens to point along Δ: with probability near ½ where |Δ| is small against
/// √P_r. No estimator that uses the touches at all avoids that; "never worse on any object"
/// is reachable only by not moving. What the runs can check is whether the refinement is that
/// estimator: the scale κ of its moves that fits the truth best (1: as far as it should, < 1:
/// too far), and the count of objects it left worse against the count its own covariance
/// predicts.

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <vector>

namespace contactfusion::predictor {

/// One object's position after some touches, against the truth in the frame both estimates
/// are made in (the surprise experiment: where the mirror's camera sees it).
struct RefinementSample {
  Eigen::Vector3d camera_error{Eigen::Vector3d::Zero()};   ///< the depth posterior alone − truth (m)
  Eigen::Vector3d refined_error{Eigen::Vector3d::Zero()};  ///< the refined estimate − truth (m)
  Eigen::Matrix3d refined_covariance{Eigen::Matrix3d::Zero()};  ///< what the refinement claims of its position (m²)
};

struct RefinementAudit {
  int objects{0};
  /// κ minimising Σ |x_c + κΔ − x|² over the objects, and its standard error (NaN without moves).
  double move_scale{std::numeric_limits<double>::quiet_NaN()};
  double move_scale_se{std::numeric_limits<double>::quiet_NaN()};
  int worse{0};  ///< objects left further from the truth than the camera alone, by more than the margin
  /// The count expected of an estimator whose remaining error is N(0, its covariance) and owes
  /// nothing to its move — as claimed, and with the covariance scaled so that its mean
  /// normalised squared error is 3 (its claimed size calibrated on the same objects).
  double worse_expected{0};
  double worse_expected_calibrated{0};
  /// Median of e_rᵀ P_r⁻¹ e_r (χ²₃'s is 2.37: below, the covariance claims more than its errors).
  double nees_median{std::numeric_limits<double>::quiet_NaN()};
};

/// `margin_m` ≥ 0: how much further counts as worse. The expectations draw `draws` errors per
/// object from a generator seeded with `seed` (the same inputs give the same figures).
RefinementAudit AuditRefinement(const std::vector<RefinementSample>& samples, double margin_m, int draws = 4000,
                                std::uint64_t seed = 1);

}  // namespace contactfusion::predictor
