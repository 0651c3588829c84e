#include "contactfusion/scene/pose_refiner.hpp"

#include <Eigen/Cholesky>

#include <cmath>
#include <limits>
#include <utility>

namespace contactfusion::scene {
namespace {


// The pose for a deviation δ = [δp, δθ] from the prior mean: (p0 + δp, Exp(δθ) R0).
Eigen::Isometry3d Apply(const Eigen::Isometry3d& X0, const Eigen::Matrix<double, 6, 1>& d) {
  Eigen::Isometry3d X = X0;
  X.translation() += d.head<3>();
  const Eigen::Vector3d w = d.tail<3>();
  if (w.norm() > 0) X.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() * X0.linear();
  return X;
}

}  // namespace

RefinedPose RefinePose(const scene::ObjectSdf& sdf, const scene::PoseEstimate& prior,
                       const std::vector<Eigen::Vector3d>& contacts_W, const RefinerConfig& config,
                       const std::vector<double>& sigmas, const std::vector<TouchPatch>& patches) {
  using Vector6d = Eigen::Matrix<double, 6, 1>;
  const scene::Matrix6d information =
      (prior.covariance + 1e-9 * scene::Matrix6d::Identity()).ldlt().solve(scene::Matrix6d::Identity());
  const double w_default = 1.0 / (config.contact_sigma * config.contact_sigma);

  // Gauss–Newton from `delta`; returns the final cost and leaves H at the solution.
  auto solve = [&](Vector6d delta, scene::Matrix6d* H_out, int* iterations) {
    scene::Matrix6d H = information;
    double cost = 0;
    for (int it = 0; it < config.max_iterations; ++it) {
      const Eigen::Isometry3d X = Apply(prior.X_WO, delta);
      const Eigen::Matrix3d Rt = X.linear().transpose();
      H = information;
      Vector6d g = information * delta;
      cost = delta.dot(information * delta);
      // Point i < contacts_W.size() is a contact; beyond, patch i − size as its nearest point.
      for (std::size_t i = 0; i < contacts_W.size() + patches.size(); ++i) {
        Eigen::Vector3d c = Eigen::Vector3d::Zero();
        double w, d = std::numeric_limits<double>::infinity();
        Eigen::Vector3d grad_O = Eigen::Vector3d::Zero();
        if (i < contacts_W.size()) {
          c = contacts_W[i];
          w = sigmas.empty() ? w_default : 1.0 / (sigmas[i] * sigmas[i]);
          if (!c.allFinite() || !std::isfinite(w)) continue;  // a point or σ that says nothing
          d = sdf.Distance(Rt * (c - X.translation()), &grad_O);
        } else {
          const TouchPatch& patch = patches[i - contacts_W.size()];
          w = 1.0 / (patch.sigma * patch.sigma);
          for (const Eigen::Vector3d& q : patch.points_W) {
            if (!q.allFinite()) continue;
            Eigen::Vector3d g;
            const double dq = sdf.Distance(Rt * (q - X.translation()), &g);
            if (dq < d) d = dq, c = q, grad_O = g;
          }
          if (!std::isfinite(d) || !std::isfinite(w)) continue;
        }
        const Eigen::Vector3d v = c - X.translation();
        // ∂q/∂δp = −Rᵀ, ∂q/∂δθ = Rᵀ [v]× for q = Rᵀ Exp(−δθ)(c − p − δp) at the current pose.
        Eigen::Matrix<double, 1, 6> J;
        J.head<3>() = -grad_O.transpose() * Rt;
        J.tail<3>() = grad_O.transpose() * Rt * Skew(v);
        // Cauchy: ρ(d) = c² log(1 + d²/c²), weight ρ'/(2d) = 1 / (1 + d²/c²) (IRLS).
        const double c2 = config.robust_scale * config.robust_scale;
        const double wi = c2 > 0 ? w / (1.0 + d * d / c2) : w;
        H += wi * J.transpose() * J;
        g += wi * J.transpose() * d;
        cost += c2 > 0 ? w * c2 * std::log1p(d * d / c2) : w * d * d;
      }
      const Vector6d step = -H.ldlt().solve(g);
      if (!step.allFinite()) break;  // keep the last finite pose
      delta += step;
      *iterations = it + 1;
      if (step.norm() < 1e-7) break;
    }
    *H_out = H;
    return std::make_pair(cost, delta);
  };

  // Contacts near an edge of the prior pose can be pulled onto the wrong face: start from the
  // prior mean and from ±1σ along each translation axis, keep the lowest posterior cost.
  std::vector<Vector6d> starts{Vector6d::Zero()};
  for (int a = 0; a < 3 && config.multi_start; ++a)
    for (double sign : {-1.0, 1.0}) {
      Vector6d s = Vector6d::Zero();
      s[a] = sign * std::sqrt(std::max(prior.covariance(a, a), 0.0));
      if (s[a] != 0) starts.push_back(s);
    }
  RefinedPose out;
  double best = std::numeric_limits<double>::infinity();
  scene::Matrix6d best_H = information;
  Vector6d best_delta = Vector6d::Zero();
  for (const Vector6d& start : starts) {
    scene::Matrix6d H;
    int iterations = 0;
    const auto [cost, delta] = solve(start, &H, &iterations);
    out.iterations += iterations;
    if (cost < best && delta.allFinite() && H.allFinite()) {
      best = cost;
      best_H = H;
      best_delta = delta;
    }
  }
  out.estimate.X_WO = Apply(prior.X_WO, best_delta);
  out.estimate.covariance = best_H.ldlt().solve(scene::Matrix6d::Identity());
  out.estimate.covariance = 0.5 * (out.estimate.covariance + out.estimate.covariance.transpose());
  out.estimate.stamp = prior.stamp;
  double sum = 0;
  if (!out.estimate.X_WO.matrix().allFinite() || !out.estimate.covariance.allFinite()) {
    out.estimate = prior;  // nothing finite came of it: the prior stands
  }
  std::size_t used = 0;
  for (const auto& c : contacts_W)
    if (c.allFinite()) {
      sum += std::pow(sdf.Distance(out.estimate.X_WO.inverse() * c), 2);
      ++used;
    }
  out.rms_distance = used == 0 ? 0.0 : std::sqrt(sum / static_cast<double>(used));
  return out;
}

}  // namespace contactfusion::scene
