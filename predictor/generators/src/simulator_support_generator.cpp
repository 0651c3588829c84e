#include "contactfusion/generators/simulator_support_generator.hpp"

#include <algorithm>
#include <bitset>
#include <cmath>
#include <limits>

#include "contactfusion/common/error.hpp"
#include "contactfusion/scene/pose_refiner.hpp"

namespace contactfusion::generators {
namespace {

// Whether a posterior solved from `solved_from` is still one of `estimate` (the same message).
bool SameEstimate(const scene::PoseEstimate& solved_from, const scene::PoseEstimate& estimate) {
  return solved_from.stamp == estimate.stamp && solved_from.X_WO.matrix() == estimate.X_WO.matrix() &&
         solved_from.covariance == estimate.covariance;
}

// The world-aligned bounds of `box` (in its frame) placed at X.
Eigen::AlignedBox3d BoxInWorld(const Eigen::Isometry3d& X, const Eigen::AlignedBox3d& box) {
  Eigen::AlignedBox3d out;
  for (int c = 0; c < 8; ++c) out.extend(X * box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
  return out;
}

}  // namespace

SimulatorSupportGenerator::SimulatorSupportGenerator(const scene::SceneMirror* mirror, const SimulatorSupportConfig& config,
                                         const fusion::VoxelGrid& grid)
    : mirror_(mirror), config_(config), grid_(grid), ahead_(mirror->model()) {
  CF_THROW_UNLESS(config.samples >= 1 && config.samples <= 64, "SimulatorSupportGenerator: samples: got ", config.samples,
                  ", expected 1 to 64");
  for (std::size_t o = 0; o < mirror->objects().size(); ++o) {
    const scene::SceneObject& obj = mirror->objects()[o];
    if (obj.environment) {
      environment_.push_back({static_cast<int>(o), scene::Bounds(obj.shapes)});
      continue;
    }
    objects_.push_back(static_cast<int>(o));
    // The field reaches past the near-contact band to where observed points of a 2 cm-off
    // estimate still find the surface (beyond it, Distance is a lower bound).
    sdf_.push_back(std::make_unique<scene::ObjectSdf>(obj.shapes, config.sdf_resolution,
                                                      std::max(0.04, config.near_contact_distance + 2 * config.sdf_resolution)));
    object_bounds_O_.push_back(scene::Bounds(obj.shapes));
  }
  posterior_.resize(objects_.size());
  assigned_.resize(objects_.size());
  held_.resize(objects_.size());
  const scene::RobotModel& m = mirror->model();
  samples_.resize(m.links().size());
  link_bounds_L_.resize(m.links().size());
  for (std::size_t l = 0; l < m.links().size(); ++l) {
    samples_[l] = scene::SampleLinkSurface(m, static_cast<int>(l), grid.voxel_size());
    for (const auto& s : samples_[l]) link_bounds_L_[l].extend(s.p_L);
  }
}

void SimulatorSupportGenerator::Accumulate(const scene::KinematicsData& data, int entry, int sample, const Eigen::Isometry3d& X_WO) {
  const double near = config_.near_contact_distance;
  Eigen::AlignedBox3d object_W = BoxInWorld(X_WO, object_bounds_O_[entry]);
  object_W.min().array() -= near;
  object_W.max().array() += near;
  const Eigen::Isometry3d X_OW = X_WO.inverse();
  for (std::size_t l = 0; l < samples_.size(); ++l) {
    if (samples_[l].empty()) continue;
    const Eigen::AlignedBox3d link_W = BoxInWorld(data.X_WL[l], link_bounds_L_[l]);
    if (!link_W.intersects(object_W)) continue;
    const Eigen::Isometry3d X_OL = X_OW * data.X_WL[l];
    // The distance field is 1-Lipschitz (and a lower bound off its grid): a link whose centre
    // is farther than its radius + near (+ a cell for interpolation) has no sample within near.
    const double radius = 0.5 * link_bounds_L_[l].diagonal().norm();
    if (sdf_[entry]->Distance(X_OL * link_bounds_L_[l].center()) > radius + near + config_.sdf_resolution) continue;
    const double lambda2 = config_.graded_lambda * config_.graded_lambda;
    for (const auto& s : samples_[l]) {
      const double d = sdf_[entry]->Distance(X_OL * s.p_L);
      if (d > near) continue;
      const auto key = grid_.KeyOf(data.X_WL[l] * s.p_L);
      if (!key) continue;
      auto [index, inserted] = index_.Insert(key->Packed(), static_cast<std::uint32_t>(hits_.size()));
      if (inserted) hits_.push_back({*key, 0, 0.0});
      Hit& hit = hits_[*index];
      hit.samples |= std::uint64_t{1} << sample;
      hit.closeness = std::max(hit.closeness, lambda2 > 0 && d > 0 ? lambda2 / (lambda2 + d * d) : 1.0);
    }
  }
}

void SimulatorSupportGenerator::Observe(const std::vector<Eigen::Vector3d>& points_W, const fusion::NullRegion* seen_through) {
  if (config_.mode != SimulatorSupportConfig::Mode::kSampled || !config_.condition_on_depth) return;
  mirror_->Snapshot(&snapshot_);
  for (auto& a : assigned_) a.clear();
  association_radius_.resize(objects_.size());
  X_OW_.resize(objects_.size());
  for (std::size_t e = 0; e < objects_.size(); ++e) {  // once per call, not per point
    association_radius_[e] = 3 * scene::PositionSigma(snapshot_.objects[objects_[e]]) + 0.01;  // 3σ + 1 cm
    X_OW_[e] = snapshot_.objects[objects_[e]].X_WO.inverse();
  }
  for (const Eigen::Vector3d& p : points_W) {
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (std::size_t e = 0; e < objects_.size(); ++e) {
      const double d = std::abs(sdf_[e]->Distance(X_OW_[e] * p));
      if (d <= association_radius_[e] && d < best_d) {
        best_d = d;
        best = static_cast<int>(e);
      }
    }
    if (best < 0) continue;
    // Only then the exact (slower) test: a point on the table is not the object's.
    bool environment = false;
    for (int o = 0; o < static_cast<int>(mirror_->objects().size()) && !environment; ++o)
      environment = mirror_->objects()[o].environment && mirror_->collision().DistanceToObject(p, o, 0.01) <= 0.01;
    if (!environment) assigned_[static_cast<std::size_t>(best)].push_back(p);
  }
  for (std::size_t e = 0; e < objects_.size(); ++e) {
    std::vector<Eigen::Vector3d>& pts = assigned_[e];
    if (static_cast<int>(pts.size()) > config_.depth_max_points) {  // evenly subsampled, in order
      const double step = static_cast<double>(pts.size()) / config_.depth_max_points;
      for (int i = 0; i < config_.depth_max_points; ++i) pts[static_cast<std::size_t>(i)] = pts[static_cast<std::size_t>(i * step)];
      pts.resize(static_cast<std::size_t>(config_.depth_max_points));
    }
    // What the hand hides now, earlier images saw: this image's points first, then the
    // latest of those held, up to depth_max_points (a fully seen object is this image's
    // alone), less those the camera now sees through: gone from there.
    std::vector<Eigen::Vector3d>& held = held_[e];
    const std::size_t held_before = held.size();
    const std::size_t room = static_cast<std::size_t>(config_.depth_max_points) - std::min(pts.size(), static_cast<std::size_t>(config_.depth_max_points));
    merged_.assign(pts.begin(), pts.end());
    merged_.insert(merged_.end(), held.begin(), held.begin() + static_cast<std::ptrdiff_t>(std::min(room, held.size())));
    held.swap(merged_);
    if (seen_through != nullptr)
      held.erase(std::remove_if(held.begin(), held.end(), [&](const Eigen::Vector3d& p) { return seen_through->Contains(p); }), held.end());
    // Hidden, nothing seen through, the same estimate: the same inputs give the same posterior.
    const scene::PoseEstimate& estimate = snapshot_.objects[objects_[e]];
    const Posterior& post = posterior_[e];
    const bool unchanged = pts.empty() && held.size() == held_before && post.valid && SameEstimate(post.prior, estimate);
    if (!unchanged) UpdatePosterior(e);
  }
}

void SimulatorSupportGenerator::SetTouches(int object, const std::vector<Eigen::Vector3d>& places, double sigma,
                                           const std::vector<scene::TouchPatch>& patches) {
  mirror_->Snapshot(&snapshot_);
  for (std::size_t e = 0; e < objects_.size(); ++e)
    if (objects_[e] == object) {
      touches_.resize(objects_.size());
      patches_.resize(objects_.size());
      // A place with a patch of points enters as the patch, any other as the point.
      touches_[e].clear();
      patches_[e].clear();
      for (std::size_t i = 0; i < places.size(); ++i)
        if (i < patches.size() && !patches[i].points_W.empty())
          patches_[e].push_back(patches[i]);
        else
          touches_[e].push_back(places[i]);
      touch_sigma_ = sigma;
      UpdatePosterior(e);
    }
}

// The posterior of entry e from the mirror's estimate (snapshot_), its held depth points
// (when enough) and its touches, each point with its own σ.
void SimulatorSupportGenerator::UpdatePosterior(std::size_t e) {
  Posterior& post = posterior_[e];
  const std::vector<Eigen::Vector3d>& touches = e < touches_.size() ? touches_[e] : no_points_;
  const std::vector<scene::TouchPatch>& patches = e < patches_.size() ? patches_[e] : no_patches_;
  const bool depth = static_cast<int>(held_[e].size()) >= config_.depth_min_points;
  const bool solved_before = post.valid;
  post.valid = depth || !touches.empty() || !patches.empty();
  if (!post.valid) return;
  points_.clear();
  sigmas_.clear();
  if (depth) {
    points_ = held_[e];
    sigmas_.assign(points_.size(), config_.depth_sigma);
  }
  points_.insert(points_.end(), touches.begin(), touches.end());
  sigmas_.resize(points_.size(), touch_sigma_);
  scene::RefinerConfig refiner;
  refiner.robust_scale = config_.depth_robust_scale;
  refiner.max_iterations = 15;
  refiner.touch_offset_sigma = config_.hand_eye_sigma;  // the prior is perception's, the camera's frame too
  // Tracked: from where the last solve for this very estimate ended. From the estimate each
  // time, an object seen on one face only came out 1–2 cm apart from image to image — the
  // solve ended in whichever of nearby minima the image's points favoured.
  const scene::PoseEstimate& estimate = snapshot_.objects[objects_[e]];
  if (config_.track_posterior && solved_before && SameEstimate(post.prior, estimate)) {
    refiner.warm_start = true;
    refiner.start_X_WO = post.posterior.X_WO;
    refiner.start_touch_offset = post.common_offset;
    refiner.start_basis_coordinates = post.basis_coordinates;
  }
  // A new estimate, far off, can lead the robust solve from its mean to a wrong minimum (a
  // bottle 5 cm off ended 7 cm off): solved first from the mean and from ±1σ along each axis,
  // the lowest posterior cost kept; tracked from there on.
  refiner.multi_start = !refiner.warm_start;
  post.prior = estimate;
  const scene::RefinedPose refined = scene::RefinePose(*sdf_[e], post.prior, points_, refiner, sigmas_, patches);
  post.posterior = refined.estimate;
  post.as_touched = refined.as_touched;
  post.common_offset = refined.common_offset;
  post.basis_coordinates = refined.basis_coordinates;
}

void SimulatorSupportGenerator::ObserveFreeSpace(const fusion::NullRegion& seen_through, const scene::SphereModel& robot) {
  absent_.resize(objects_.size(), false);
  core_seen_.resize(objects_.size(), 0);
  core_pose_.resize(objects_.size(), Eigen::Matrix4d::Zero());
  found_since_estimate_.resize(objects_.size(), false);
  mirror_->Snapshot(&snapshot_);
  for (std::size_t e = 0; e < objects_.size(); ++e) {
    const Eigen::Isometry3d& X_WO = snapshot_.objects[objects_[e]].X_WO;
    // Found: enough of its points away from the robot (the hand in the believed volume gives
    // points near the object's estimate that are not the object).
    int found = 0;
    for (const Eigen::Vector3d& p : assigned_[e]) found += robot.SignedDistance(p, kRobotClearance + 0.01) > kRobotClearance;
    const bool seen = found >= config_.depth_min_points;
    if (core_pose_[e] != X_WO.matrix()) found_since_estimate_[e] = false;
    found_since_estimate_[e] = found_since_estimate_[e] || seen;
    if (seen || core_pose_[e] != X_WO.matrix()) {  // found, or a new estimate: start again
      core_seen_[e] = 0;
      core_pose_[e] = X_WO.matrix();
      absent_[e] = false;
      if (seen) continue;
    }
    // The object's core — its bounds' centre and the corners of the bounds shrunk by half —
    // seen through point by point, by this image or an earlier one (the hand hides different
    // parts as it moves): once all of it, the object is absent where believed. A present
    // object hides its own core, even moved by less than half its size.
    for (int k = 0; k < 9; ++k)
      if (seen_through.Contains(X_WO * CorePoint(e, k))) core_seen_[e] |= 1u << k;
    absent_[e] = (core_seen_[e] | RuledOutOnItsSupport(e, snapshot_.objects[objects_[e]])) == 0x1FFu;
  }
}

unsigned SimulatorSupportGenerator::RuledOutOnItsSupport(std::size_t e, const scene::PoseEstimate& estimate) const {
  const Eigen::Isometry3d& X_WO = estimate.X_WO;
  const Eigen::AlignedBox3d& bounds = object_bounds_O_[e];
  // The object's up axis: the one of its frame nearest the world's vertical, within 5°
  // (the estimate's tilt is its rotation noise, 2°; an object lying at a slant has no column).
  int up = 0;
  X_WO.linear().row(2).cwiseAbs().maxCoeff(&up);
  if (std::abs(X_WO.linear()(2, up)) < std::cos(5 * M_PI / 180)) return 0;
  const double bottom = BoxInWorld(X_WO, bounds).min().z();
  const Eigen::Vector3d centre = X_WO * bounds.center();
  // Its support: an environment object whose top lies within 3σ (vertical) + 1 cm of the
  // estimate's bottom and whose extent holds the estimate's centre, horizontally.
  const double reach = 3 * std::sqrt(std::max(estimate.covariance(2, 2), 0.0)) + 0.01;
  std::optional<double> top;
  for (const Environment& env : environment_) {
    const Eigen::AlignedBox3d env_W = BoxInWorld(snapshot_.objects[env.object].X_WO, env.bounds_O);
    if (std::abs(env_W.max().z() - bottom) > reach || centre.x() < env_W.min().x() || centre.x() > env_W.max().x() ||
        centre.y() < env_W.min().y() || centre.y() > env_W.max().y())
      continue;
    top = top ? std::max(*top, env_W.max().z()) : env_W.max().z();
  }
  if (!top) return 0;
  // Standing on it, a present object's height in its own frame at a world height z is
  // z − top above its bottom, whatever the estimate's height says. Two core points one above
  // the other (a column) at heights where its cross-sections are the same (a box's, a
  // cylinder's; not a bottle's neck against its body) are inside it together or not at all,
  // wherever it stands: either seen through rules out the other.
  const double low = bounds.min()(up), high = bounds.max()(up), margin = 0.005;  // 5 mm: the depth noise
  const bool upright = X_WO.linear()(2, up) > 0;
  auto height_in_object = [&](int k) {
    const double above = (X_WO * CorePoint(e, k)).z() - *top;
    return upright ? low + above : high - above;
  };
  unsigned ruled_out = 0;
  for (int k = 0; k < 8; ++k) {
    const int partner = k ^ (1 << up);
    if (!(core_seen_[e] >> k & 1u) || (core_seen_[e] >> partner & 1u)) continue;
    const double u = height_in_object(k), v = height_in_object(partner);
    if (std::min(u, v) > low + margin && std::max(u, v) < high - margin && SameCrossSection(e, up, u, v)) ruled_out |= 1u << partner;
  }
  return ruled_out;
}

bool SimulatorSupportGenerator::SameCrossSection(std::size_t e, int up, double u, double v) const {
  // On the field's grid over the bounds: no point clearly inside at one height and clearly
  // outside at the other (within a cell of the surface, the field cannot tell).
  const scene::ObjectSdf& sdf = *sdf_[e];
  const Eigen::AlignedBox3d& bounds = object_bounds_O_[e];
  const int i = (up + 1) % 3, j = (up + 2) % 3;
  const double step = sdf.resolution(), near = 1.5 * sdf.resolution();
  Eigen::Vector3d p, q;
  for (double a = bounds.min()(i); a <= bounds.max()(i); a += step)
    for (double b = bounds.min()(j); b <= bounds.max()(j); b += step) {
      p(i) = q(i) = a;
      p(j) = q(j) = b;
      p(up) = u;
      q(up) = v;
      const double dp = sdf.Distance(p), dq = sdf.Distance(q);
      if (std::abs(dp) > near && std::abs(dq) > near && (dp < 0) != (dq < 0)) return false;
    }
  return true;
}

Eigen::Vector3d SimulatorSupportGenerator::CorePoint(std::size_t e, int k) const {
  const Eigen::Vector3d c = object_bounds_O_[e].center(), h = 0.25 * object_bounds_O_[e].sizes();
  return k == 8 ? c : Eigen::Vector3d(c + Eigen::Vector3d(k & 1 ? h.x() : -h.x(), k & 2 ? h.y() : -h.y(), k & 4 ? h.z() : -h.z()));
}

std::optional<std::size_t> SimulatorSupportGenerator::EntryOf(int object) const {
  for (std::size_t e = 0; e < objects_.size(); ++e)
    if (objects_[e] == object) return e;
  return std::nullopt;
}

bool SimulatorSupportGenerator::Absent(int object) const {
  const std::optional<std::size_t> e = EntryOf(object);
  return e && *e < absent_.size() && absent_[*e];  // absent_ is sized by ObserveFreeSpace
}

bool SimulatorSupportGenerator::AbsentNeverFound(int object) const {
  const std::optional<std::size_t> e = EntryOf(object);
  return Absent(object) && !found_since_estimate_[*e];
}

const scene::PoseEstimate& SimulatorSupportGenerator::SamplingEstimate(int object) const { return Estimate(object, true); }

const scene::PoseEstimate& SimulatorSupportGenerator::WorldEstimate(int object) const { return Estimate(object, false); }

bool SimulatorSupportGenerator::TouchOffsets(int object, Eigen::Vector3d* b, Eigen::VectorXd* z) const {
  b->setZero();
  const std::optional<std::size_t> e = EntryOf(object);
  if (!e || !config_.condition_on_depth) return false;
  mirror_->Snapshot(&snapshot_);
  if (!Current(*e)) return false;
  const Posterior& post = posterior_[*e];
  *b = post.common_offset;
  *z = post.basis_coordinates;
  return true;
}

const scene::PoseEstimate& SimulatorSupportGenerator::Estimate(int object, bool as_touched) const {
  mirror_->Snapshot(&snapshot_);
  if (const std::optional<std::size_t> e = EntryOf(object)) return FromSnapshot(*e, as_touched);
  return snapshot_.objects.at(static_cast<std::size_t>(object));
}

const scene::PoseEstimate& SimulatorSupportGenerator::FromSnapshot(std::size_t entry, bool as_touched) const {
  const scene::PoseEstimate& prior = snapshot_.objects[static_cast<std::size_t>(objects_[entry])];
  if (!Current(entry) || !config_.condition_on_depth) return prior;
  const Posterior& post = posterior_[entry];
  return as_touched ? post.as_touched : post.posterior;
}

bool SimulatorSupportGenerator::Current(std::size_t entry) const {
  const Posterior& post = posterior_[entry];
  const scene::PoseEstimate& prior = snapshot_.objects[static_cast<std::size_t>(objects_[entry])];
  // A posterior of an estimate since replaced (refinement, a new pose message) is stale.
  return post.valid && post.prior.X_WO.matrix() == prior.X_WO.matrix() && post.prior.covariance == prior.covariance;
}

const scene::ObjectSdf* SimulatorSupportGenerator::Sdf(int object) const {
  const std::optional<std::size_t> e = EntryOf(object);
  return e ? sdf_[*e].get() : nullptr;
}

void SimulatorSupportGenerator::Penetrations(const scene::KinematicsData& data, double margin,
                                       std::vector<Penetration>* out) const {
  out->clear();
  mirror_->Snapshot(&snapshot_);
  for (std::size_t e = 0; e < objects_.size(); ++e) {
    const Eigen::Isometry3d& X_WO = FromSnapshot(e).X_WO;  // the belief: the depth posterior once seen
    const Eigen::Isometry3d X_OW = X_WO.inverse();
    Eigen::AlignedBox3d object_W;
    for (int c = 0; c < 8; ++c) object_W.extend(X_WO * object_bounds_O_[e].corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
    for (std::size_t l = 0; l < samples_.size(); ++l) {
      if (samples_[l].empty()) continue;
      Eigen::AlignedBox3d link_W;  // only links whose bounds meet the object's can be inside it
      for (int c = 0; c < 8; ++c) link_W.extend(data.X_WL[l] * link_bounds_L_[l].corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
      if (!link_W.intersects(object_W)) continue;
      for (const auto& s : samples_[l]) {
        const Eigen::Vector3d p_W = data.X_WL[l] * s.p_L;
        const double d = sdf_[e]->Distance(X_OW * p_W);
        if (d < -margin) out->push_back({p_W, scene::LinkIndex(static_cast<int>(l)), scene::ObjectIndex(objects_[e]), -d});
      }
    }
  }
}

void SimulatorSupportGenerator::Predict(Timestamp stamp, const scene::KinematicsData& current, const Eigen::VectorXd& velocity,
                                  fusion::HypothesisBatch* batch) {
  batch->hypotheses.clear();
  batch->stamp = stamp;
  batch->type = fusion::HypothesisType::kSupport;
  index_.Clear();
  hits_.clear();
  const bool sampled = config_.mode == SimulatorSupportConfig::Mode::kSampled;
  const int k = sampled ? config_.samples : 1;
  const scene::RobotModel& m = mirror_->model();
  q_ahead_ = current.q;
  if (velocity.size() == current.q.size() && velocity.allFinite()) q_ahead_ += config_.horizon * velocity;
  scene::ForwardKinematics(m, current.X_WB, q_ahead_, &ahead_);
  mirror_->Snapshot(&snapshot_);
  for (std::size_t e = 0; e < objects_.size(); ++e) {
    const int object = objects_[e];
    // Seeded per cycle and object, so a replay gives the same Support.
    const std::uint64_t seed = static_cast<std::uint64_t>(stamp.ns()) * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(object);
    if (sampled) {
      scene::SamplePoses(FromSnapshot(e), k, seed, &poses_);
    } else {
      poses_.assign(1, snapshot_.objects[object].X_WO);
    }
    for (int s = 0; s < k; ++s) {
      Accumulate(current, static_cast<int>(e), s, poses_[static_cast<std::size_t>(s)]);
      Accumulate(ahead_, static_cast<int>(e), s, poses_[static_cast<std::size_t>(s)]);
    }
  }
  int max_count = 0;
  for (const Hit& h : hits_) max_count = std::max(max_count, static_cast<int>(std::bitset<64>(h.samples).count()));
  std::sort(hits_.begin(), hits_.end(), [](const Hit& a, const Hit& b) { return a.key < b.key; });
  for (const Hit& hit : hits_) {
    const int count = static_cast<int>(std::bitset<64>(hit.samples).count());
    fusion::Hypothesis h;
    h.p_W = grid_.CenterOf(hit.key);
    h.likelihood = sampled ? config_.weight * hit.closeness * count / std::max(1, max_count) : config_.weight;
    batch->hypotheses.push_back(h);
  }
}

}  // namespace contactfusion::generators
