#include "contactfusion/scene/pose_refiner.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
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

// The unknowns beyond the pose's six: the common offset b (3, where touch_offset_sigma > 0)
// and the basis coordinates some patch moves along (the others stay 0: nothing observes
// them), each patch's offset their linear function.
struct OffsetLayout {
  bool common{false};
  int width{0};                 // of the widest basis: z's length in and out
  std::vector<int> active;      // z's columns that some patch's basis moves along
  std::vector<Eigen::Matrix<double, 3, Eigen::Dynamic>> bases;  // per patch, on `active`
  int size() const { return 6 + (common ? 3 : 0) + static_cast<int>(active.size()); }
  int first_z() const { return common ? 9 : 6; }
  // Patch k's offset for the unknowns x (of size()).
  Eigen::Vector3d Offset(std::size_t k, const Eigen::VectorXd& x) const {
    Eigen::Vector3d o = common ? Eigen::Vector3d(x.segment<3>(6)) : Eigen::Vector3d::Zero();
    if (!active.empty()) o += bases[k] * x.tail(static_cast<Eigen::Index>(active.size()));
    return o;
  }
};

OffsetLayout Layout(const Problem& p) {
  OffsetLayout layout;
  if (p.patches.empty()) return layout;
  const double s = p.config.touch_offset_sigma;
  layout.common = s > 0 && std::isfinite(s);
  const auto usable = [](const TouchPatch& patch) { return patch.offset_basis.allFinite(); };
  for (const TouchPatch& patch : p.patches)
    if (usable(patch)) layout.width = std::max(layout.width, static_cast<int>(patch.offset_basis.cols()));
  for (int c = 0; c < layout.width; ++c)
    for (const TouchPatch& patch : p.patches)
      if (usable(patch) && c < patch.offset_basis.cols() && !patch.offset_basis.col(c).isZero()) {
        layout.active.push_back(c);
        break;
      }
  const int k = static_cast<int>(layout.active.size());
  for (const TouchPatch& patch : p.patches) {
    Eigen::Matrix<double, 3, Eigen::Dynamic> B = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, k);
    for (int i = 0; i < k && usable(patch); ++i)
      if (layout.active[i] < patch.offset_basis.cols()) B.col(i) = patch.offset_basis.col(layout.active[i]);
    layout.bases.push_back(std::move(B));
  }
  return layout;
}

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

// The prior's information on the unknowns (a singular prior regularised with 1e-9): the
// pose's, b's (σ per axis) and z's (unit).
Eigen::MatrixXd Information(const Problem& p, const OffsetLayout& layout) {
  const int n = layout.size();
  Eigen::MatrixXd information = Eigen::MatrixXd::Identity(n, n);
  information.topLeftCorner<6, 6>() =
      (p.prior.covariance + 1e-9 * scene::Matrix6d::Identity()).ldlt().solve(scene::Matrix6d::Identity());
  if (layout.common)
    information.block<3, 3>(6, 6) =
        Eigen::Matrix3d::Identity() / (p.config.touch_offset_sigma * p.config.touch_offset_sigma);
  return information;
}

// Gauss–Newton on the pose and the offsets' unknowns (OffsetLayout: patch k's points q move to
// q + its offset) from `delta`; returns the final cost and the solution, and leaves H at it.
std::pair<double, Eigen::VectorXd> Solve(const Problem& p, const OffsetLayout& layout,
                                         const Eigen::MatrixXd& information, Eigen::VectorXd delta,
                                         Eigen::MatrixXd* H_out, int* iterations) {
  const int n = layout.size();
  const double w_default = 1.0 / (p.config.contact_sigma * p.config.contact_sigma);
  Eigen::MatrixXd H = information;
  Eigen::VectorXd g(n), J(n);
  double cost = 0;
  // Each patch's minimum, found without evaluating every point each iteration: a point last
  // evaluated at u_last (object frame) with distance d_last is at least d_last − L |u − u_last|
  // now (L = the field's Lipschitz bound), so where that exceeds the best found it cannot be
  // the minimum and is skipped. The minimum, its point and gradient are exactly those of the
  // full search (the earliest point among equal distances, as in order).
  PatchSearch search(p.patches);
  for (int it = 0; it < p.config.max_iterations; ++it) {
    const Eigen::Isometry3d X = Apply(p.prior.X_WO, delta.head<6>());
    const Eigen::Matrix3d Rt = X.linear().transpose();
    H = information;
    g = information * delta;
    cost = delta.dot(g);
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
        const Eigen::Vector3d offset = layout.Offset(k, delta);
        w = 1.0 / (p.patches[k].sigma * p.patches[k].sigma);
        d = search.Minimum(p.sdf, k, Rt, offset, X.translation(), p.config.bound_patch_search, &c, &grad_O);
        c += offset;
        if (!std::isfinite(d) || !std::isfinite(w)) continue;
      }
      const Eigen::Vector3d v = c - X.translation();
      // ∂q/∂δp = −Rᵀ, ∂q/∂δθ = Rᵀ [v]× for q = Rᵀ Exp(−δθ)(c − p − δp) at the current pose;
      // a patch point also moves with its offset: ∂q/∂b = Rᵀ, ∂q/∂z = Rᵀ B.
      const Eigen::RowVector3d gR = grad_O.transpose() * Rt;
      // Cauchy: ρ(d) = c² log(1 + d²/c²), weight ρ'/(2d) = 1 / (1 + d²/c²) (IRLS).
      const double c2 = p.config.robust_scale * p.config.robust_scale;
      const double wi = c2 > 0 ? w / (1.0 + d * d / c2) : w;
      cost += c2 > 0 ? w * c2 * std::log1p(d * d / c2) : w * d * d;
      Eigen::Matrix<double, 6, 1> J6;
      J6.head<3>() = -gR.transpose();
      J6.tail<3>() = (gR * Skew(v)).transpose();
      if (!patch || n == 6) {  // only the pose's block: most points are the camera's
        H.topLeftCorner<6, 6>() += wi * J6 * J6.transpose();
        g.head<6>() += wi * d * J6;
        continue;
      }
      J.setZero();
      J.head<6>() = J6;
      if (layout.common) J.segment<3>(6) = gR.transpose();
      if (!layout.active.empty())
        J.tail(static_cast<Eigen::Index>(layout.active.size())) = (gR * layout.bases[i - p.contacts_W.size()]).transpose();
      H.noalias() += wi * J * J.transpose();
      g += wi * d * J;
    }
    const Eigen::VectorXd step = -H.ldlt().solve(g);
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
RefinedPose Refine(const Problem& p) {
  const OffsetLayout layout = Layout(p);
  const int n = layout.size();
  const Eigen::Index nz = static_cast<Eigen::Index>(layout.active.size());
  std::vector<Eigen::VectorXd> starts{Eigen::VectorXd::Zero(n)};
  if (p.config.warm_start) {  // δ of the given start: (p − p0, Log(R R0ᵀ)) as Apply reads it
    Eigen::VectorXd s = Eigen::VectorXd::Zero(n);
    s.head<3>() = p.config.start_X_WO.translation() - p.prior.X_WO.translation();
    const Eigen::AngleAxisd w(p.config.start_X_WO.linear() * p.prior.X_WO.linear().transpose());
    s.segment<3>(3) = w.angle() * w.axis();
    if (layout.common) s.segment<3>(6) = p.config.start_touch_offset;
    if (p.config.start_basis_coordinates.size() == layout.width)
      for (Eigen::Index i = 0; i < nz; ++i) s[layout.first_z() + i] = p.config.start_basis_coordinates[layout.active[i]];
    if (s.allFinite()) starts.front() = s;
  }
  for (int a = 0; a < 3 && p.config.multi_start; ++a)
    for (double sign : {-1.0, 1.0}) {
      Eigen::VectorXd s = Eigen::VectorXd::Zero(n);
      s[a] = sign * std::sqrt(std::max(p.prior.covariance(a, a), 0.0));
      if (s[a] != 0) starts.push_back(s);
    }
  RefinedPose out;
  double best = std::numeric_limits<double>::infinity();
  const Eigen::MatrixXd information = Information(p, layout);  // once: every start shares the prior
  Eigen::MatrixXd best_H = information;
  Eigen::VectorXd best_delta = Eigen::VectorXd::Zero(n);
  for (const Eigen::VectorXd& start : starts) {
    Eigen::MatrixXd H;
    int iterations = 0;
    const auto [cost, delta] = Solve(p, layout, information, start, &H, &iterations);
    out.iterations += iterations;
    if (cost < best && delta.allFinite() && H.allFinite()) {
      best = cost;
      best_H = H;
      best_delta = delta;
    }
  }
  const Eigen::MatrixXd covariance = best_H.ldlt().solve(Eigen::MatrixXd::Identity(n, n));
  out.estimate.X_WO = Apply(p.prior.X_WO, best_delta.head<6>());
  out.estimate.covariance = covariance.topLeftCorner<6, 6>();
  out.estimate.covariance = 0.5 * (out.estimate.covariance + out.estimate.covariance.transpose());
  out.estimate.stamp = p.prior.stamp;
  out.as_touched = out.estimate;
  if (layout.width > 0) out.basis_coordinates = Eigen::VectorXd::Zero(layout.width);
  if (n > 6) {
    if (layout.common) out.common_offset = best_delta.segment<3>(6);
    for (Eigen::Index i = 0; i < nz; ++i) out.basis_coordinates[layout.active[i]] = best_delta[layout.first_z() + i];
    const std::size_t last = p.patches.size() - 1;
    out.touch_offset = layout.Offset(last, best_delta);
    // The last patch's frame: (δp − offset, δθ), A = [I 0; 0 I] less ∂offset on the first rows.
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(6, n);
    A.leftCols<6>().setIdentity();
    if (layout.common) A.block<3, 3>(0, 6) = -Eigen::Matrix3d::Identity();
    if (nz > 0) A.block(0, layout.first_z(), 3, nz) = -layout.bases[last];
    out.as_touched.X_WO.translation() -= out.touch_offset;
    out.as_touched.covariance = A * covariance * A.transpose();
    out.as_touched.covariance = 0.5 * (out.as_touched.covariance + out.as_touched.covariance.transpose());
  }
  if (!out.estimate.X_WO.matrix().allFinite() || !out.estimate.covariance.allFinite() ||
      !out.as_touched.X_WO.matrix().allFinite() || !out.as_touched.covariance.allFinite()) {
    out.estimate = p.prior;  // nothing finite came of it: the prior stands
    out.as_touched = p.prior;
    out.touch_offset.setZero();
    out.common_offset.setZero();
    out.basis_coordinates.setZero();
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
  // Offsets are only estimated where there are touches to move and a σ or basis that lets them.
  return Refine(Problem{sdf, prior, contacts_W, config, sigmas, patches});
}

}  // namespace contactfusion::scene
