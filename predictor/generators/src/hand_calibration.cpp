#include "contactfusion/generators/hand_calibration.hpp"

#include <Eigen/Dense>

#include <cmath>

#include "contactfusion/scene/geometry.hpp"

namespace contactfusion::generators {
namespace {

// The smallest singular value over the largest: how well the columns are determined.
double Conditioning(const Eigen::MatrixXd& A) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A);
  const auto& s = svd.singularValues();
  return s(0) > 0 ? s(s.size() - 1) / s(0) : 0.0;
}

}  // namespace

std::optional<HandInertiaEstimate> EstimateHandInertia(const std::vector<StillPose>& poses, std::string* why,
                                                      const Eigen::Vector3d& gravity_W) {
  const auto n = static_cast<Eigen::Index>(poses.size());
  if (n < 3) {
    *why = "need at least 3 still poses, got " + std::to_string(n);
    return std::nullopt;
  }
  // Forces: [g_S  I] (m, b_f) = f.
  Eigen::MatrixXd A(3 * n, 4);
  Eigen::VectorXd b(3 * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& p = poses[static_cast<std::size_t>(i)];
    A.block<3, 1>(3 * i, 0) = p.R_WS.transpose() * gravity_W;
    A.block<3, 3>(3 * i, 1).setIdentity();
    b.segment<3>(3 * i) = p.force_S;
  }
  // Poses whose gravity directions nearly coincide cannot separate the mass from the offsets.
  if (Conditioning(A) < 1e-3) {
    *why = "the still poses do not turn the sensor enough: hold at least three clearly different orientations";
    return std::nullopt;
  }
  const Eigen::VectorXd x = A.colPivHouseholderQr().solve(b);
  HandInertiaEstimate e;
  e.mass = x(0);
  e.force_offset = x.tail<3>();
  e.force_rms = std::sqrt((A * x - b).squaredNorm() / static_cast<double>(n));
  // Torques: [−[m g_S]×  I] (c, b_τ) = τ.
  Eigen::MatrixXd B(3 * n, 6);
  Eigen::VectorXd t(3 * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& p = poses[static_cast<std::size_t>(i)];
    B.block<3, 3>(3 * i, 0) = -scene::Skew(e.mass * (p.R_WS.transpose() * gravity_W));
    B.block<3, 3>(3 * i, 3).setIdentity();
    t.segment<3>(3 * i) = p.torque_S;
  }
  if (!(e.mass > 1e-3) || Conditioning(B) < 1e-4) {
    *why = "the centre of mass is not determined (mass " + std::to_string(e.mass) + " kg, or too few orientations)";
    return std::nullopt;
  }
  const Eigen::VectorXd y = B.colPivHouseholderQr().solve(t);
  e.com_S = y.head<3>();
  e.torque_offset = y.tail<3>();
  e.torque_rms = std::sqrt((B * y - t).squaredNorm() / static_cast<double>(n));
  return e;
}

}  // namespace contactfusion::generators
