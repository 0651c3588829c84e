#include "contactfusion/generators/force_torque_generator.hpp"

#include <cmath>
#include <limits>

namespace contactfusion::generators {

bool DetectContact(const Wrench& compensated, double threshold) { return compensated.force.norm() >= threshold; }

ForceTorqueGenerator::ForceTorqueGenerator(HandModel* hand, const ForceTorqueConfig& config, const fusion::VoxelGrid& grid)
    : hand_(hand), config_(config), grid_(grid), builder_(grid) {}

namespace {

// The hand's weight as a wrench on the hand, in S about S's origin.
Wrench Weight(const HandModel& hand, const scene::KinematicsData& data, const Eigen::Vector3d& g_W) {
  const Eigen::Isometry3d X_WS = hand.SensorPose(data);
  Wrench w;
  w.force = X_WS.linear().transpose() * (hand.total_mass() * g_W);
  w.torque = hand.CenterOfMassInSensor(data).cross(w.force);
  return w;
}

}  // namespace

void ForceTorqueGenerator::Tare(const WrenchReading& reading, const scene::KinematicsData& data) {
  const Wrench g = Weight(*hand_, data, config_.gravity_W);
  bias_.force = reading.force_S - g.force;
  bias_.torque = reading.torque_S - g.torque;
}

Wrench ForceTorqueGenerator::Compensate(const WrenchReading& reading, const scene::KinematicsData& data) const {
  const Wrench g = Weight(*hand_, data, config_.gravity_W);
  return {reading.force_S - bias_.force - g.force, reading.torque_S - bias_.torque - g.torque};
}

std::optional<Refusal> ForceTorqueGenerator::Generate(const WrenchReading& reading, const scene::KinematicsData& data,
                                                          fusion::HypothesisBatch* batch) {
  batch->hypotheses.clear();
  batch->stamp = reading.stamp;
  batch->type = fusion::HypothesisType::kRegular;
  if (!reading.finite()) return Refusal{RefusalKind::kNotFinite, "nan: wrench is not finite"};
  if (!recent_.empty() && reading.stamp <= recent_.back().first) recent_.clear();  // time went back: restart
  recent_.emplace_back(reading.stamp, Compensate(reading, data));
  const std::int64_t window = DurationFromSeconds(config_.filter_window).count();
  std::size_t drop = 0;
  while (recent_.size() - drop > 1 && reading.stamp.ns() - recent_[drop].first.ns() >= std::max<std::int64_t>(window, 1))
    ++drop;
  recent_.erase(recent_.begin(), recent_.begin() + static_cast<std::ptrdiff_t>(drop));
  Wrench w;
  for (const auto& [stamp, r] : recent_) {
    w.force += r.force;
    w.torque += r.torque;
  }
  w.force /= static_cast<double>(recent_.size());
  w.torque /= static_cast<double>(recent_.size());
  if (!DetectContact(w, config_.detection_threshold)) return std::nullopt;  // no contact: an empty batch
  hand_->Update(data);
  const Eigen::Isometry3d X_WS = hand_->SensorPose(data);
  const Eigen::Vector3d f_W = X_WS.linear() * w.force;
  builder_.Clear();
  if (config_.method == ForceTorqueMethod::kPaperLines) {
    PaperLines(w, X_WS, data, f_W);
  } else {
    LineOfAction(w, X_WS, data, f_W);
  }
  builder_.Build(/*single_contact=*/true, 0.0, &batch->hypotheses);
  return std::nullopt;
}

// Eq. (7): two of the three equations of Eq. (6) at a time give three lines of candidate
// points, sampled at voxel steps across the hand; points near the hand surface are kept.
void ForceTorqueGenerator::PaperLines(const Wrench& w, const Eigen::Isometry3d& X_WS, const scene::KinematicsData& data,
                                      const Eigen::Vector3d& f_W) {
  const Eigen::Vector3d& f = w.force;
  const Eigen::Vector3d& t = w.torque;
  // Hand bounds in S, a little enlarged.
  Eigen::AlignedBox3d box_S;
  for (int l : hand_->links())
    for (const auto& s : hand_->samples(l)) box_S.extend(X_WS.inverse() * (data.X_WL[l] * s.p_L));
  box_S.min().array() -= config_.surface_distance;
  box_S.max().array() += config_.surface_distance;
  const double min_component = 0.05 * f.norm();  // an axis with almost no force gives no line
  // Points every half voxel along the line; the sphere query runs once per voxel.
  std::optional<fusion::VoxelKey> last;
  auto consider = [&](const Eigen::Vector3d& p_S) {
    if (!box_S.contains(p_S)) return;
    const Eigen::Vector3d p_W = X_WS * p_S;
    const auto key = grid_.KeyOf(p_W);
    if (!key || (last && *last == *key)) return;
    last = key;
    if (std::abs(hand_->spheres().SignedDistance(p_W, 2 * config_.surface_distance)) <= config_.surface_distance)
      builder_.Add(p_W, 1.0, f_W);
  };
  for (int axis = 0; axis < 3; ++axis) {
    if (std::abs(f[axis]) < min_component) continue;
    const double step = 0.5 * grid_.voxel_size() * std::abs(f[axis]) / f.norm();
    last.reset();
    for (double s = box_S.min()[axis]; s <= box_S.max()[axis]; s += step) {
      Eigen::Vector3d p;
      if (axis == 0) {  // x given: y = (fy x − τz)/fx, z = (τy + fz x)/fx
        p = {s, (f.y() * s - t.z()) / f.x(), (t.y() + f.z() * s) / f.x()};
      } else if (axis == 1) {  // y given: x = (τz + fx y)/fy, z = (fz y − τx)/fy
        p = {(t.z() + f.x() * s) / f.y(), s, (f.z() * s - t.x()) / f.y()};
      } else {  // z given: x = (fx z − τy)/fz, y = (τx + fy z)/fz
        p = {(f.x() * s - t.y()) / f.z(), (t.x() + f.y() * s) / f.z(), s};
      }
      consider(p);
    }
  }
}

// The exact line of action r(t) = (f × τ)/|f|² + t f̂, intersected with the hand where the
// force pushes into the surface (f · n < 0): the object pushes along f̂ from outside, so the
// contact is where the line, travelling along f̂, first enters the hand. The probability is
// spread over the surface around that point by the error the sensor noise implies there:
// σ² = (σ_τ/|f|)² + (L σ_f/|f|)², L the distance from the sensor.
void ForceTorqueGenerator::LineOfAction(const Wrench& w, const Eigen::Isometry3d& X_WS, const scene::KinematicsData& data,
                                        const Eigen::Vector3d& f_W) {
  const double fn = w.force.norm();
  const Eigen::Vector3d f_hat_W = f_W / fn;
  const Eigen::Vector3d r0_W = X_WS * Eigen::Vector3d(w.force.cross(w.torque) / (fn * fn));
  const Eigen::AlignedBox3d box = hand_->Bounds(data);
  const double reach = box.diagonal().norm() + (box.center() - r0_W).norm();
  const Eigen::Vector3d to = r0_W + reach * f_hat_W;
  Eigen::Vector3d start = r0_W - reach * f_hat_W;
  std::optional<Eigen::Vector3d> entry;
  Eigen::Vector3d entry_n = -f_hat_W;
  for (int i = 0; i < 16 && !entry; ++i) {
    const scene::RayHit hit = hand_->caster().Cast(start, to);
    if (!hit.hit) break;
    if (hit.n_W.dot(f_hat_W) < 0) {
      entry = hit.p_W;
      entry_n = hit.n_W;
    }
    start = hit.p_W + 1e-4 * f_hat_W;
  }
  if (!entry) {
    // The line misses the hand (noise, or a contact off the model): take the hand surface
    // point nearest to the line where the force could push.
    double best = std::numeric_limits<double>::infinity();
    for (int l : hand_->links())
      for (const auto& s : hand_->samples(l)) {
        if ((data.X_WL[l].linear() * s.n_L).dot(f_hat_W) >= 0) continue;
        const Eigen::Vector3d p = data.X_WL[l] * s.p_L;
        const double d = (p - r0_W).cross(f_hat_W).norm();
        if (d < best) {
          best = d;
          entry = p;
          entry_n = data.X_WL[l].linear() * s.n_L;
        }
      }
    if (!entry) return;
  }
  const double lever = (*entry - X_WS.translation()).norm();
  const double sigma = std::max(0.5 * grid_.voxel_size(),
                                std::hypot(config_.torque_noise / fn, lever * config_.force_noise / fn));
  const double radius = 2.5 * sigma;
  for (int l : hand_->links())
    for (const auto& s : hand_->samples(l)) {
      const Eigen::Vector3d p = data.X_WL[l] * s.p_L;
      const double d2 = (p - *entry).squaredNorm();
      if (d2 > radius * radius) continue;
      // The neighbourhood is the surface around the entry that faces the same way (within
      // 30°): spreading over other faces would pull the centroid off the surface.
      if ((data.X_WL[l].linear() * s.n_L).dot(entry_n) < std::cos(M_PI / 6)) continue;
      builder_.Add(p, std::exp(-0.5 * d2 / (sigma * sigma)), f_W);
    }
  if (builder_.empty()) builder_.Add(*entry, 1.0, f_W);
}

}  // namespace contactfusion::generators
