#include "contactfusion/generators/motion_support_generator.hpp"

#include <algorithm>
#include <cmath>

namespace contactfusion::generators {

MotionSupportGenerator::MotionSupportGenerator(HandModel* hand, const MotionSupportConfig& config,
                                               const fusion::VoxelGrid& grid)
    : hand_(hand), config_(config), builder_(grid), now_(hand->robot().model), ahead_(hand->robot().model) {}

std::optional<Refusal> MotionSupportGenerator::AddJointState(Timestamp stamp, const Eigen::VectorXd& q) {
  if (q.size() != hand_->robot().model.num_positions()) return Refusal{RefusalKind::kWrongSize, "size: configuration has the wrong size"};
  if (!q.allFinite()) return Refusal{RefusalKind::kNotFinite, "nan: configuration is not finite"};
  if (count_ > 0 && stamp <= history_[count_ - 1].stamp) return Refusal{RefusalKind::kStaleStamp, "stale_stamp: joint state not newer"};
  if (count_ == history_.size()) history_.push_back({stamp, q});
  else {
    history_[count_].stamp = stamp;
    history_[count_].q = q;  // a same-sized vector: its storage is reused
  }
  ++count_;
  const std::int64_t window = DurationFromSeconds(config_.window).count();
  std::size_t drop = 0;  // the oldest states beyond the window (at least two are kept)
  while (count_ - drop > 2 && stamp.ns() - history_[drop].stamp.ns() > window) ++drop;
  if (drop > 0) {
    std::rotate(history_.begin(), history_.begin() + static_cast<std::ptrdiff_t>(drop),
                history_.begin() + static_cast<std::ptrdiff_t>(count_));  // dropped slots go after the window
    count_ -= drop;
  }
  return std::nullopt;
}

std::optional<Refusal> MotionSupportGenerator::AddJointState(Timestamp stamp, const std::vector<std::string>& names,
                                                                 const std::vector<double>& values) {
  Eigen::VectorXd q = count_ == 0 ? Eigen::VectorXd::Zero(hand_->robot().model.num_positions()) : history_[count_ - 1].q;
  if (auto e = scene::SetJointPositions(hand_->robot().model, names, values, &q)) return e;
  return AddJointState(stamp, q);
}

const Eigen::VectorXd& MotionSupportGenerator::Velocity() const {
  const int n = hand_->robot().model.num_positions();
  velocity_.setZero(n);
  if (count_ < 3) return velocity_;
  // Least-squares slope of q(t) per joint, t relative to the newest stamp.
  const std::int64_t t0 = history_[count_ - 1].stamp.ns();
  double st = 0, stt = 0;
  sum_q_.setZero(n);
  sum_tq_.setZero(n);
  for (std::size_t i = 0; i < count_; ++i) {
    const Eigen::VectorXd& q = history_[i].q;
    const double t = ToSeconds(Duration(history_[i].stamp.ns() - t0));
    st += t;
    stt += t * t;
    sum_q_ += q;
    sum_tq_ += t * q;
  }
  const double m = static_cast<double>(count_);
  const double den = m * stt - st * st;
  if (den > 0) velocity_ = (m * sum_tq_ - st * sum_q_) / den;
  return velocity_;
}

void MotionSupportGenerator::Generate(fusion::HypothesisBatch* batch) {
  batch->hypotheses.clear();
  batch->type = fusion::HypothesisType::kSupport;
  if (count_ == 0) return;
  batch->stamp = history_[count_ - 1].stamp;
  if (count_ < 3) return;
  const scene::Robot& robot = hand_->robot();
  const Eigen::VectorXd& v = Velocity();
  // Fitted position now (the regression line at t = 0), and Eq. (8) at the horizon.
  const std::int64_t t0 = history_[count_ - 1].stamp.ns();
  double st = 0;
  for (std::size_t i = 0; i < count_; ++i) st += ToSeconds(Duration(history_[i].stamp.ns() - t0));
  const double m = static_cast<double>(count_);
  q_now_ = sum_q_ / m - v * (st / m);  // sum_q_ was filled by Velocity()
  q_ahead_ = q_now_ + config_.horizon * v;
  scene::ForwardKinematics(robot.model, robot.X_WB, q_now_, &now_);
  scene::ForwardKinematics(robot.model, robot.X_WB, q_ahead_, &ahead_);
  const double cos_max = std::cos(config_.max_angle_deg * M_PI / 180.0);
  builder_.Clear();
  for (int l : hand_->links()) {
    for (const auto& s : hand_->samples(l)) {
      const Eigen::Vector3d p_ahead = ahead_.X_WL[l] * s.p_L;
      const Eigen::Vector3d velocity = (p_ahead - now_.X_WL[l] * s.p_L) / config_.horizon;
      const double speed = velocity.norm();
      if (speed < config_.min_speed) continue;
      const Eigen::Vector3d n = ahead_.X_WL[l].linear() * s.n_L;
      if (n.dot(velocity / speed) < cos_max) continue;  // not facing the motion
      builder_.Add(p_ahead, config_.likelihood);
    }
  }
  builder_.Build(/*single_contact=*/false, 0.0, &batch->hypotheses);
}

}  // namespace contactfusion::generators
