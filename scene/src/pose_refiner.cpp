#include "contactfusion/scene/pose_refiner.hpp"

#include <Eigen/Cholesky>

#include <cmath>
#include <limits>
#include <utility>

namespace contactfusion::scene {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;

// The pose for a deviation δ = [δp, δθ] from the prior mean: (p0 + δp, Exp(δθ) R0).
Eigen::Isometry3d Apply(const Eigen::Isometry3d& X0, const Vector6d& d) {
  Eigen::Isometry3d X = X0;
  X.translation() += d.head<3>();
  const Eigen::Vector3d w = d.tail<3>();
  if (w.norm() > 0) X.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() * X0.linear();
  return X;
}

struct Problem {
  const scene::ObjectSdf& sdf;
  const scene::PoseEstimate& prior;
  const std::vector<Eigen::Vector3d>& contacts_W;
  const RefinerConfig& config;
  const std::vector<double>& sigmas;
  const std::vector<TouchPatch>& patches;
};

// The minimum of the distance over each patch's points, with what the previous iterations
// learnt of every point (see Solve).
class PatchSearch {
 public:
  explicit PatchSearch(const std::vector<TouchPatch>& patches) : patches_(patches), argmin_(patches.size(), kNone) {
    std::size_t n = 0;
    for (const TouchPatch& patch : patches) first_.push_back(n), n += patch.points_W.size();
    u_last_.resize(n);
    d_last_.assign(n, std::numeric_limits<double>::quiet_NaN());  // NaN: never evaluated
  }

  // min over q of d(Rt (q + b − t)); its point q into *point, its gradient into *gradient.
  double Minimum(const scene::ObjectSdf& sdf, std::size_t k, const Eigen::Matrix3d& Rt, const Eigen::Vector3d& b,
                 const Eigen::Vector3d& t, bool bounded, Eigen::Vector3d* point, Eigen::Vector3d* gradient) {
    const std::vector<Eigen::Vector3d>& q = patches_[k].points_W;
    const double L = sdf.lipschitz();
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_j = kNone;
    auto evaluate = [&](std::size_t j, const Eigen::Vector3d& u) {
      Eigen::Vector3d g;
      const double d = sdf.Distance(u, &g);
      u_last_[first_[k] + j] = u;
      d_last_[first_[k] + j] = d;
      if (d < best || (d == best && j < best_j)) best = d, best_j = j, *point = q[j], *gradient = g;
    };
    if (argmin_[k] != kNone) evaluate(argmin_[k], Rt * (q[argmin_[k]] + b - t));  // likely the minimum again
    for (std::size_t j = 0; j < q.size(); ++j) {
      if (j == argmin_[k] || !q[j].allFinite()) continue;
      const Eigen::Vector3d u = Rt * (q[j] + b - t);
      const double last = d_last_[first_[k] + j];
      if (bounded && std::isfinite(last) && last - L * (u - u_last_[first_[k] + j]).norm() > best) continue;
      evaluate(j, u);
    }
    argmin_[k] = best_j;
    return best_j == kNone ? std::numeric_limits<double>::infinity() : best;
  }

 private:
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  const std::vector<TouchPatch>& patches_;
  std::vector<std::size_t> argmin_, first_;
  std::vector<Eigen::Vector3d> u_last_;
  std::vector<double> d_last_;
};

// The prior's information on the N unknowns (a singular prior regularised with 1e-9).
template <int N>
Eigen::Matrix<double, N, N> Information(const Problem& p) {
  Eigen::Matrix<double, N, N> information = Eigen::Matrix<double, N, N>::Zero();
  information.template topLeftCorner<6, 6>() =
      (p.prior.covariance + 1e-9 * scene::Matrix6d::Identity()).ldlt().solve(scene::Matrix6d::Identity());
  if constexpr (N == 9)
    information.template bottomRightCorner<3, 3>() =
        Eigen::Matrix3d::Identity() / (p.config.touch_offset_sigma * p.config.touch_offset_sigma);
  return information;
}

// Gauss–Newton on N = 6 (the pose) or 9 unknowns (the pose and the touches' offset b, which
// moves every patch point q to q + b) from `delta`; returns the final cost and the solution,
// and leaves H at it.
template <int N>
std::pair<double, Eigen::Matrix<double, N, 1>> Solve(const Problem& p, const Eigen::Matrix<double, N, N>& information,
                                                    Eigen::Matrix<double, N, 1> delta, Eigen::Matrix<double, N, N>* H_out,
                                                    int* iterations) {
  using Vector = Eigen::Matrix<double, N, 1>;
  using Matrix = Eigen::Matrix<double, N, N>;
  const double w_default = 1.0 / (p.config.contact_sigma * p.config.contact_sigma);
  Matrix H = information;
  double cost = 0;
  // Each patch's minimum, found without evaluating every point each iteration: a point last
  // evaluated at u_last (object frame) with distance d_last is at least d_last − L |u − u_last|
  // now (L = the field's Lipschitz bound), so where that exceeds the best found it cannot be
  // the minimum and is skipped. The minimum, its point and gradient are exactly those of the
  // full search (the earliest point among equal distances, as in order).
  PatchSearch search(p.patches);
  for (int it = 0; it < p.config.max_iterations; ++it) {
    const Eigen::Isometry3d X = Apply(p.prior.X_WO, delta.template head<6>());
    const Eigen::Matrix3d Rt = X.linear().transpose();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    if constexpr (N == 9) b = delta.template tail<3>();
    H = information;
    Vector g = information * delta;
    cost = delta.dot(information * delta);
    // Point i < contacts_W.size() is a contact; beyond, patch i − size as its nearest point.
    for (std::size_t i = 0; i < p.contacts_W.size() + p.patches.size(); ++i) {
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      double w, d = std::numeric_limits<double>::infinity();
      Eigen::Vector3d grad_O = Eigen::Vector3d::Zero();
      const bool patch = i >= p.contacts_W.size();
      if (!patch) {
        c = p.contacts_W[i];
        w = p.sigmas.empty() ? w_default : 1.0 / (p.sigmas[i] * p.sigmas[i]);
        if (!c.allFinite() || !std::isfinite(w)) continue;  // a point or σ that says nothing
        d = p.sdf.Distance(Rt * (c - X.translation()), &grad_O);
      } else {
        const std::size_t k = i - p.contacts_W.size();
        w = 1.0 / (p.patches[k].sigma * p.patches[k].sigma);
        d = search.Minimum(p.sdf, k, Rt, b, X.translation(), p.config.bound_patch_search, &c, &grad_O);
        c += b;
        if (!std::isfinite(d) || !std::isfinite(w)) continue;
      }
      const Eigen::Vector3d v = c - X.translation();
      // ∂q/∂δp = −Rᵀ, ∂q/∂δθ = Rᵀ [v]× for q = Rᵀ Exp(−δθ)(c − p − δp) at the current pose;
      // a patch point also moves with b: ∂q/∂b = Rᵀ.
      Eigen::Matrix<double, 1, N> J = Eigen::Matrix<double, 1, N>::Zero();
      J.template head<3>() = -grad_O.transpose() * Rt;
      J.template segment<3>(3) = grad_O.transpose() * Rt * Skew(v);
      if constexpr (N == 9)
        if (patch) J.template tail<3>() = grad_O.transpose() * Rt;
      // Cauchy: ρ(d) = c² log(1 + d²/c²), weight ρ'/(2d) = 1 / (1 + d²/c²) (IRLS).
      const double c2 = p.config.robust_scale * p.config.robust_scale;
      const double wi = c2 > 0 ? w / (1.0 + d * d / c2) : w;
      H += wi * J.transpose() * J;
      g += wi * J.transpose() * d;
      cost += c2 > 0 ? w * c2 * std::log1p(d * d / c2) : w * d * d;
    }
    const Vector step = -H.ldlt().solve(g);
    if (!step.allFinite()) break;  // keep the last finite pose
    delta += step;
    *iterations = it + 1;
    if (step.norm() < 1e-7) break;
  }
  *H_out = H;
  return std::make_pair(cost, delta);
}

// Contacts near an edge of the prior pose can be pulled onto the wrong face: start from the
// prior mean and from ±1σ along each translation axis, keep the lowest posterior cost. The
// estimate's covariance is that of the pose's unknowns (the first six) of H⁻¹.
template <int N>
RefinedPose Refine(const Problem& p) {
  using Vector = Eigen::Matrix<double, N, 1>;
  using Matrix = Eigen::Matrix<double, N, N>;
  std::vector<Vector> starts{Vector::Zero()};
  if (p.config.warm_start) {  // δ of the given start: (p − p0, Log(R R0ᵀ)) as Apply reads it
    Vector s = Vector::Zero();
    s.template head<3>() = p.config.start_X_WO.translation() - p.prior.X_WO.translation();
    const Eigen::AngleAxisd w(p.config.start_X_WO.linear() * p.prior.X_WO.linear().transpose());
    s.template segment<3>(3) = w.angle() * w.axis();
    if constexpr (N == 9) s.template tail<3>() = p.config.start_touch_offset;
    if (s.allFinite()) starts.front() = s;
  }
  for (int a = 0; a < 3 && p.config.multi_start; ++a)
    for (double sign : {-1.0, 1.0}) {
      Vector s = Vector::Zero();
      s[a] = sign * std::sqrt(std::max(p.prior.covariance(a, a), 0.0));
      if (s[a] != 0) starts.push_back(s);
    }
  RefinedPose out;
  double best = std::numeric_limits<double>::infinity();
  const Matrix information = Information<N>(p);  // once: every start shares the prior
  Matrix best_H = information;
  Vector best_delta = Vector::Zero();
  for (const Vector& start : starts) {
    Matrix H;
    int iterations = 0;
    const auto [cost, delta] = Solve<N>(p, information, start, &H, &iterations);
    out.iterations += iterations;
    if (cost < best && delta.allFinite() && H.allFinite()) {
      best = cost;
      best_H = H;
      best_delta = delta;
    }
  }
  const Matrix covariance = best_H.ldlt().solve(Matrix::Identity());
  out.estimate.X_WO = Apply(p.prior.X_WO, best_delta.template head<6>());
  out.estimate.covariance = covariance.template topLeftCorner<6, 6>();
  out.estimate.covariance = 0.5 * (out.estimate.covariance + out.estimate.covariance.transpose());
  out.estimate.stamp = p.prior.stamp;
  out.as_touched = out.estimate;
  if constexpr (N == 9) {
    out.touch_offset = best_delta.template tail<3>();
    // (δp − b, δθ): A = [I 0 −I; 0 I 0].
    Eigen::Matrix<double, 6, 9> A = Eigen::Matrix<double, 6, 9>::Zero();
    A.template leftCols<6>().setIdentity();
    A.template rightCols<3>().template topRows<3>() = -Eigen::Matrix3d::Identity();
    out.as_touched.X_WO.translation() -= out.touch_offset;
    out.as_touched.covariance = A * covariance * A.transpose();
    out.as_touched.covariance = 0.5 * (out.as_touched.covariance + out.as_touched.covariance.transpose());
  }
  if (!out.estimate.X_WO.matrix().allFinite() || !out.estimate.covariance.allFinite() ||
      !out.as_touched.X_WO.matrix().allFinite() || !out.as_touched.covariance.allFinite()) {
    out.estimate = p.prior;  // nothing finite came of it: the prior stands
    out.as_touched = p.prior;
    out.touch_offset.setZero();
  }
  double sum = 0;
  std::size_t used = 0;
  for (const auto& c : p.contacts_W)
    if (c.allFinite()) {
      sum += std::pow(p.sdf.Distance(out.estimate.X_WO.inverse() * c), 2);
      ++used;
    }
  out.rms_distance = used == 0 ? 0.0 : std::sqrt(sum / static_cast<double>(used));
  return out;
}

}  // namespace

RefinedPose RefinePose(const scene::ObjectSdf& sdf, const scene::PoseEstimate& prior,
                       const std::vector<Eigen::Vector3d>& contacts_W, const RefinerConfig& config,
                       const std::vector<double>& sigmas, const std::vector<TouchPatch>& patches) {
  const Problem problem{sdf, prior, contacts_W, config, sigmas, patches};
  // The offset is only estimated where there are touches to move and a σ that lets it.
  const bool offset = config.touch_offset_sigma > 0 && std::isfinite(config.touch_offset_sigma) && !patches.empty();
  return offset ? Refine<9>(problem) : Refine<6>(problem);
}

}  // namespace contactfusion::scene
