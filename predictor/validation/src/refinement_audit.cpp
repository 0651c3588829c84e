#include "contactfusion/validation/refinement_audit.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <random>

#include "contactfusion/validation/touch_metrics.hpp"

namespace contactfusion::predictor {
namespace {

// A covariance that may be singular on an unconstrained axis, made factorable.
Eigen::Matrix3d Regularised(const Eigen::Matrix3d& p) {
  return 0.5 * (p + p.transpose()) + 1e-12 * Eigen::Matrix3d::Identity();
}

}  // namespace

RefinementAudit AuditRefinement(const std::vector<RefinementSample>& samples, double margin_m, int draws, std::uint64_t seed) {
  RefinementAudit a;
  a.objects = static_cast<int>(samples.size());
  if (samples.empty()) return a;

  // κ: a least-squares fit of the truth's offset from the camera, −e_c, on the moves Δ.
  double moved2 = 0, along = 0;
  for (const RefinementSample& s : samples) {
    const Eigen::Vector3d move = s.refined_error - s.camera_error;
    moved2 += move.squaredNorm();
    along -= s.camera_error.dot(move);
  }
  if (moved2 > 0) {
    a.move_scale = along / moved2;
    double residual2 = 0;
    for (const RefinementSample& s : samples) residual2 += (s.camera_error + a.move_scale * (s.refined_error - s.camera_error)).squaredNorm();
    const double dof = std::max(1.0, 3.0 * a.objects - 1.0);
    a.move_scale_se = std::sqrt(residual2 / dof / moved2);
  }

  std::vector<double> nees;
  for (const RefinementSample& s : samples) {
    nees.push_back(s.refined_error.dot(Regularised(s.refined_covariance).ldlt().solve(s.refined_error)));
    if (s.refined_error.norm() > s.camera_error.norm() + margin_m) ++a.worse;
  }
  a.nees_median = Median(nees);
  double nees_mean = 0;
  for (double v : nees) nees_mean += v / static_cast<double>(nees.size());
  const double calibration = std::sqrt(std::max(nees_mean, 1e-12) / 3.0);  // scales the covariance's square root

  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  for (const RefinementSample& s : samples) {
    const Eigen::Vector3d move = s.refined_error - s.camera_error;
    const Eigen::Matrix3d root = Regularised(s.refined_covariance).llt().matrixL();
    int worse = 0, worse_calibrated = 0;
    for (int d = 0; d < draws; ++d) {
      const Eigen::Vector3d z(normal(rng), normal(rng), normal(rng));
      const Eigen::Vector3d e = root * z, f = calibration * e;
      // The camera's error, had the remaining error been e: e − Δ.
      if (e.norm() > (e - move).norm() + margin_m) ++worse;
      if (f.norm() > (f - move).norm() + margin_m) ++worse_calibrated;
    }
    a.worse_expected += static_cast<double>(worse) / draws;
    a.worse_expected_calibrated += static_cast<double>(worse_calibrated) / draws;
  }
  return a;
}

}  // namespace contactfusion::predictor
