#include "contactfusion/sim/inverse_kinematics.hpp"

namespace contactfusion::scene {

IkResult SolveIk(const RobotModel& model, const Eigen::Isometry3d& X_WB, const IkTarget& target, Eigen::VectorXd* q,
                 const std::vector<bool>& movable, int max_iterations, double tolerance) {
  KinematicsData data(model);
  IkResult r;
  const double lambda = 0.05;  // damping: stays stable near singularities
  for (r.iterations = 0; r.iterations < max_iterations; ++r.iterations) {
    ForwardKinematics(model, X_WB, *q, &data);
    const Eigen::Isometry3d& X = data.X_WL[target.link];
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = target.p_W - X * target.p_L;
    const Eigen::AngleAxisd rot(target.R_WL * X.linear().transpose());
    e.tail<3>() = rot.angle() * rot.axis();
    r.position_error = e.head<3>().norm();
    r.orientation_error = std::abs(rot.angle());
    if (r.position_error < tolerance && r.orientation_error < 10 * tolerance) {
      r.converged = true;
      break;
    }
    Eigen::Matrix<double, 6, Eigen::Dynamic> J = PointJacobian(model, data, target.link, target.p_L);
    for (int i = 0; i < J.cols(); ++i)
      if (!movable.empty() && !movable[i]) J.col(i).setZero();
    const Eigen::Matrix<double, 6, 6> A = J * J.transpose() + lambda * lambda * Eigen::Matrix<double, 6, 6>::Identity();
    Eigen::VectorXd dq = J.transpose() * A.ldlt().solve(e);
    const double step = dq.cwiseAbs().maxCoeff();
    if (step > 0.2) dq *= 0.2 / step;  // small steps keep the linearisation valid
    *q += dq;
    ClampToLimits(model, q);
  }
  return r;
}

}  // namespace contactfusion::scene
