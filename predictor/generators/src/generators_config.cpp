#include "contactfusion/generators/generators_config.hpp"

#include <sstream>

namespace contactfusion::generators {
namespace {

std::string Text(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

void Positive(ConfigProblems* p, const std::string& key, double v, const char* unit) {
  if (!(v > 0)) p->push_back({key, Text(v), std::string("a value > 0 ") + unit});
}

}  // namespace

ConfigProblems Validate(const GeneratorsConfig& c) {
  ConfigProblems p;
  Positive(&p, "force_torque.detection_threshold", c.force_torque.detection_threshold, "N");
  if (c.force_torque.force_noise < 0) p.push_back({"force_torque.force_noise", Text(c.force_torque.force_noise), "a value >= 0 N"});
  if (c.force_torque.torque_noise < 0)
    p.push_back({"force_torque.torque_noise", Text(c.force_torque.torque_noise), "a value >= 0 N·m"});
  Positive(&p, "force_torque.surface_distance", c.force_torque.surface_distance, "m");
  if (!(c.force_torque.filter_window >= 0 && c.force_torque.filter_window <= 1))
    p.push_back({"force_torque.filter_window", Text(c.force_torque.filter_window), "a window in [0, 1] s"});
  Positive(&p, "tactile.threshold", c.tactile.threshold, "(sensor units)");
  if (!(c.range.workspace_max.array() > c.range.workspace_min.array()).all())
    p.push_back({"range.workspace_max", "a box not larger than workspace_min", "workspace_max > workspace_min on every axis"});
  Positive(&p, "range.robot_margin", c.range.robot_margin, "m");
  if (!(c.range.near_distance > c.range.robot_margin))
    p.push_back({"range.near_distance", Text(c.range.near_distance), "a distance > range.robot_margin (m)"});
  Positive(&p, "range.lambda", c.range.lambda, "m");
  if (!(c.range.drop >= 0 && c.range.drop < 1)) p.push_back({"range.drop", Text(c.range.drop), "a likelihood in [0, 1)"});
  if (c.range.stride < 1) p.push_back({"range.stride", std::to_string(c.range.stride), "an integer >= 1"});
  if (c.range.scene_point_stride < 0)
    p.push_back({"range.scene_point_stride", std::to_string(c.range.scene_point_stride), "an integer >= 0 (0: none)"});
  Positive(&p, "range.motion_radius", c.range.motion_radius, "m");
  Positive(&p, "range.motion_threshold", c.range.motion_threshold, "m");
  if (!(c.range.motion_boost >= 0 && c.range.motion_boost <= 1))
    p.push_back({"range.motion_boost", Text(c.range.motion_boost), "a likelihood in [0, 1]"});
  Positive(&p, "finger_pose.deflection_threshold", c.finger_pose.deflection_threshold, "rad");
  if (!(c.finger_pose.reference_window >= 0 && c.finger_pose.reference_window <= 10))
    p.push_back({"finger_pose.reference_window", Text(c.finger_pose.reference_window), "a duration in [0, 10] s"});
  Positive(&p, "motion_support.window", c.motion_support.window, "s");
  Positive(&p, "motion_support.horizon", c.motion_support.horizon, "s");
  if (!(c.motion_support.likelihood > 0 && c.motion_support.likelihood <= 1))
    p.push_back({"motion_support.likelihood", Text(c.motion_support.likelihood), "a likelihood in (0, 1]"});
  if (c.motion_support.min_speed < 0) p.push_back({"motion_support.min_speed", Text(c.motion_support.min_speed), "a speed >= 0 m/s"});
  if (!(c.motion_support.max_angle_deg > 0 && c.motion_support.max_angle_deg <= 90))
    p.push_back({"motion_support.max_angle_deg", Text(c.motion_support.max_angle_deg), "an angle in (0, 90] degrees"});
  return p;
}

}  // namespace contactfusion::generators
