#pragma once
// Shared set-up for generator tests: the built-in robot in a pose with the hand above the table.

#include <random>

#include "contactfusion/generators/hand_model.hpp"
#include "contactfusion/io/robot_config_yaml.hpp"
#include "contactfusion/scene/kinematics.hpp"

namespace contactfusion::generators::test {

inline const scene::Robot& BuiltinRobot() {
  static const scene::Robot robot = predictor::LoadRobot(std::string(CONTACTFUSION_SOURCE_DIR) + "/config/robots/builtin.yaml");
  return robot;
}

inline Eigen::VectorXd ReadyPose(const scene::RobotModel& m) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.num_positions());
  std::vector<std::string> names{"joint2", "joint4", "joint6", "joint7", "finger1_spread", "finger1_proximal_joint",
                                 "finger2_proximal_joint", "finger3_proximal_joint", "finger1_distal_joint",
                                 "finger2_distal_joint", "finger3_distal_joint"};
  std::vector<double> values{0.75, 1.45, 0.4, 0.6, 0.35, 0.4, 0.4, 0.4, 0.3, 0.3, 0.3};
  scene::SetJointPositions(m, names, values, &q);
  return q;
}

inline Eigen::Vector3d Centroid(const fusion::HypothesisBatch& b) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  double w = 0;
  for (const auto& h : b.hypotheses) {
    c += h.likelihood * h.p_W;
    w += h.likelihood;
  }
  return w > 0 ? Eigen::Vector3d(c / w) : c;
}

inline double Sum(const fusion::HypothesisBatch& b) {
  double s = 0;
  for (const auto& h : b.hypotheses) s += h.likelihood;
  return s;
}

}  // namespace contactfusion::generators::test
