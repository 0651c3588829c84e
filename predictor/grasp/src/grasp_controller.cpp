#include "contactfusion/grasp/grasp_controller.hpp"

#include <algorithm>
#include <cmath>

#include "contactfusion/common/error.hpp"

namespace contactfusion::grasp {
namespace {

// A reported contact is acted on only while it is on the hand as it is now: the service keeps
// reporting a contact for a while after the hand has left it.
constexpr double kOnHand = 0.01;  // m between the contact and the robot surface point nearest it

}  // namespace

const char* PhaseName(GraspPhase p) {
  switch (p) {
    case GraspPhase::kApproach: return "approach";
    case GraspPhase::kCorrect: return "correct";
    case GraspPhase::kClose: return "close";
    case GraspPhase::kLift: return "lift";
    case GraspPhase::kHold: return "hold";
    case GraspPhase::kDone: return "done";
  }
  return "?";
}

void ValidateGraspControllerConfig(const GraspControllerConfig& c, const std::string& where) {
  CF_THROW_UNLESS(!c.palm_link.empty(), where, ".palm_link: expected a link name");
  CF_THROW_UNLESS(c.grasp_point.allFinite(), where, ".grasp_point: expected finite numbers");
  for (const auto& [key, value] : {std::pair<const char*, double>{"speed", c.speed}, {"move_speed", c.move_speed},
                                   {"standoff", c.standoff}, {"close_speed", c.close_speed},
                                   {"finger_stiffness", c.finger_stiffness}, {"lift_time", c.lift_time}})
    CF_THROW_UNLESS(std::isfinite(value) && value > 0, where, ".", key, ": expected a finite value > 0, got ", value);
  for (const auto& [key, value] : {std::pair<const char*, double>{"palm_depth", c.palm_depth}, {"centred", c.centred},
                                   {"palm_centred", c.palm_centred},
                                   {"overshoot", c.overshoot}, {"back_off", c.back_off}, {"close_time", c.close_time},
                                   {"lift", c.lift}, {"hold_time", c.hold_time}, {"lift_gain", c.lift_gain}})
    CF_THROW_UNLESS(std::isfinite(value) && value >= 0, where, ".", key, ": expected a finite value >= 0, got ", value);
  CF_THROW_UNLESS(std::isfinite(c.grasp_depth), where, ".grasp_depth: expected a finite value");
  CF_THROW_UNLESS(c.max_corrections >= 0 && c.max_corrections <= 100, where, ".max_corrections: expected 0..100, got ",
                  c.max_corrections);
  CF_THROW_UNLESS(std::isfinite(c.open) && std::isfinite(c.closed) && c.open < c.closed, where,
                  ": expected finite open < closed (rad), got ", c.open, " and ", c.closed);
  CF_THROW_UNLESS(!c.fingers.empty(), where, ".fingers: expected at least one finger");
  for (std::size_t i = 0; i < c.fingers.size(); ++i) {
    const FingerConfig& f = c.fingers[i];
    const std::string key = where + ".fingers[" + std::to_string(i) + "]";
    CF_THROW_UNLESS(!f.joint.empty(), key, ".joint: expected a joint name");
    CF_THROW_UNLESS(std::isfinite(f.coupling) && std::isfinite(f.squeeze) && f.squeeze >= 0, key,
                    ": expected a finite coupling and a squeeze >= 0 (N·m)");
  }
}

GraspController::GraspController(const GraspControllerConfig& config, const GraspTarget& target, bool use_contacts)
    : config_(config), target_(target), use_contacts_(use_contacts) {
  ValidateGraspControllerConfig(config, "grasp controller");
  CF_THROW_UNLESS(target.centre_W.allFinite() && std::isfinite(target.radius) && target.radius > 0,
                  "grasp controller: the target needs a finite centre and a radius > 0");
  CF_THROW_UNLESS(target.approach_W.allFinite() && std::abs(target.approach_W.z()) < 1e-3 &&
                      target.approach_W.head<2>().norm() > 1e-6,
                  "grasp controller: the approach must be a horizontal direction");
  d_ = Eigen::Vector3d(target.approach_W.x(), target.approach_W.y(), 0).normalized();
  lateral_ = Eigen::Vector3d::UnitZ().cross(d_);
  R_WP_.col(0) = lateral_;
  R_WP_.col(1) = d_.cross(lateral_);  // up
  R_WP_.col(2) = d_;
  const Eigen::Vector3d front = target.centre_W - target.radius * d_;
  g_ = from_ = front - config.standoff * d_;
  end_ = to_ = front + (use_contacts ? config.overshoot : config.grasp_depth) * d_;
  length_ = (to_ - from_).norm();
  speed_ = config.speed;
  command_.X_WP = PalmAt(g_);
  command_.actuated.assign(config.fingers.size(), config.open);
  command_.coupled.resize(config.fingers.size());
  for (std::size_t f = 0; f < config.fingers.size(); ++f) command_.coupled[f] = config.fingers[f].coupling * std::max(0.0, config.open);
  acted_.reserve(static_cast<std::size_t>(config.max_corrections) + 1);
}

Eigen::Isometry3d GraspController::PalmAt(const Eigen::Vector3d& g_W) const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R_WP_;
  X.translation() = g_W - R_WP_ * config_.grasp_point;
  return X;
}

void GraspController::Close(double t, const Eigen::Isometry3d& X_WP_measured) {
  command_.phase = GraspPhase::kClose;
  close_t_ = phase_t_ = t;
  g_ = X_WP_measured * config_.grasp_point;  // stop where the hand is: no further push
}

bool GraspController::ActOn(double t, const Eigen::Isometry3d& X_WP_measured,
                            const std::vector<predictor::AttributedContact>& contacts) {
  // The contacts on the hand as it is now, in the palm frame about the grasp point.
  const Eigen::Isometry3d X_PW = X_WP_measured.inverse();
  const predictor::AttributedContact* best = nullptr;
  bool any_palm = false;
  for (const predictor::AttributedContact& c : contacts) {
    if (!c.link || (c.surface_W - c.contact.centroid_W).norm() > kOnHand) continue;
    const Eigen::Vector3d rel = X_PW * c.contact.centroid_W - config_.grasp_point;
    const bool palm = rel.z() <= config_.palm_depth;
    // A palm-side contact says more than a finger's (the object's front is there).
    if (!best || (palm && !any_palm) || (palm == any_palm && c.confidence > best->confidence)) best = &c;
    any_palm |= palm;
  }
  if (!best) return false;
  const Eigen::Vector3d rel = X_PW * best->contact.centroid_W - config_.grasp_point;
  ActedContact a;
  a.t = t;
  a.p_W = best->contact.centroid_W;
  a.on_palm_side = rel.z() <= config_.palm_depth;
  a.lateral = rel.x();
  // Felt on the palm side near the axis, the object is in front of the palm, between the
  // fingers: close. Felt at the edge of the palm side, its axis is about there: move by that.
  // Felt on a finger, it is inside the open hand against that finger, its axis a radius
  // further in: move toward it by that much.
  const double sign = a.lateral < 0 ? -1.0 : 1.0;
  double shift = a.lateral - sign * std::min(std::abs(a.lateral), target_.radius);
  if (a.on_palm_side) shift = std::abs(a.lateral) <= config_.palm_centred ? 0.0 : a.lateral;
  if (std::abs(shift) <= config_.centred || corrections_ >= config_.max_corrections) {
    acted_.push_back(a);
    Close(t, X_WP_measured);
    return true;
  }
  a.shift = shift;
  acted_.push_back(a);
  ++corrections_;
  command_.phase = GraspPhase::kCorrect;
  phase_t_ = t;
  from_ = g_;
  to_ = g_ - config_.back_off * d_ + shift * lateral_;
  end_ += shift * lateral_;
  along_ = 0;
  length_ = (to_ - from_).norm();
  speed_ = config_.move_speed;
  return true;
}

const GraspCommand& GraspController::Step(double t, const Eigen::Isometry3d& X_WP_measured,
                                          const std::vector<double>& finger_angles,
                                          const std::vector<predictor::AttributedContact>& contacts) {
  CF_THROW_UNLESS(finger_angles.size() == config_.fingers.size(), "grasp controller: expected ", config_.fingers.size(),
                  " finger angles, got ", finger_angles.size());
  const double dt = last_t_ < 0 ? 0.0 : std::max(0.0, t - last_t_);
  last_t_ = t;
  switch (command_.phase) {
    case GraspPhase::kApproach:
    case GraspPhase::kCorrect: {
      along_ = std::min(length_, along_ + speed_ * dt);
      g_ = length_ > 0 ? Eigen::Vector3d(from_ + (to_ - from_) * (along_ / length_)) : to_;
      if (command_.phase == GraspPhase::kApproach && use_contacts_ && ActOn(t, X_WP_measured, contacts)) break;
      if (along_ >= length_) {
        if (command_.phase == GraspPhase::kCorrect) {  // re-approach from here
          command_.phase = GraspPhase::kApproach;
          from_ = g_;
          to_ = end_;
          along_ = 0;
          length_ = (to_ - from_).norm();
          speed_ = config_.speed;
        } else {
          Close(t, X_WP_measured);  // nothing felt (or not looking): close here
        }
      }
      break;
    }
    case GraspPhase::kClose:
      if (t - close_t_ >= config_.close_time) {
        command_.phase = GraspPhase::kLift;
        lift_t_ = phase_t_ = t;
        from_ = g_;
      }
      break;
    case GraspPhase::kLift:
    case GraspPhase::kHold: {
      const double frac = config_.lift_time > 0 ? std::min(1.0, (t - lift_t_) / config_.lift_time) : 1.0;
      const double wanted = from_.z() + config_.lift * frac;
      lift_bias_ += config_.lift_gain * (wanted - (X_WP_measured * config_.grasp_point).z()) * dt;
      g_ = from_;
      g_.z() = wanted + lift_bias_;
      if (command_.phase == GraspPhase::kLift && frac >= 1.0) {
        command_.phase = GraspPhase::kHold;
        phase_t_ = t;
      } else if (command_.phase == GraspPhase::kHold && t - phase_t_ >= config_.hold_time) {
        command_.phase = GraspPhase::kDone;
      }
      break;
    }
    case GraspPhase::kDone: break;
  }
  if (close_t_ >= 0) {  // squeeze: close until stopped, then press with the finger's squeeze
    for (std::size_t f = 0; f < config_.fingers.size(); ++f) {
      const double limit = finger_angles[f] + config_.fingers[f].squeeze / config_.finger_stiffness;
      command_.actuated[f] = std::min({command_.actuated[f] + config_.close_speed * dt, limit, config_.closed});
      command_.coupled[f] = config_.fingers[f].coupling * std::max(0.0, command_.actuated[f]);
    }
  }
  command_.X_WP = PalmAt(g_);
  return command_;
}

}  // namespace contactfusion::grasp
