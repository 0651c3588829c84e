#pragma once
// The built-in robot pushed at a fingertip with 4 N, as the prediction service sees it: a
// joint state and a wrench per millisecond, with a little motion so motion support works.
// Shared by the service benchmark (timing, allocations) and the allocation test.
#include <Eigen/Geometry>

#include <string>
#include <vector>

#include "contactfusion/generators/hand_model.hpp"
#include "contactfusion/prediction/prediction_service.hpp"

namespace contactfusion::testing {

class ServiceInContact {
 public:
  /// `service` loaded from config/service.yaml; tares it on the first wrench.
  explicit ServiceInContact(predictor::PredictionService* service) : service_(service) {
    service_->OnJointState(Timestamp(1'000'000), names_, q_);
    const generators::HandModel hand(service_->mirror().robot(), 0.005);
    const scene::KinematicsData& d = service_->mirror().kinematics();
    const Eigen::Isometry3d X_WS = hand.SensorPose(d);
    g_S_ = X_WS.linear().transpose() * (hand.total_mass() * Eigen::Vector3d(0, 0, -9.81));
    weight_torque_S_ = hand.CenterOfMassInSensor(d).cross(g_S_);
    const int tip = *service_->mirror().model().FindLink("finger1_distal");
    const Eigen::Vector3d p_W = d.X_WL[tip] * Eigen::Vector3d(0.009, 0, 0.03);
    push_S_ = X_WS.linear().transpose() * (d.X_WL[tip].linear() * Eigen::Vector3d(-4, 0, 0));
    push_torque_S_ = (X_WS.inverse() * p_W).cross(push_S_);
    service_->Tare();
  }

  /// Cycle i's joint state (stamped half a millisecond before its wrench).
  void JointState(int i) {
    q_[0] = 1e-5 * (i % 50);
    service_->OnJointState(Timestamp(Stamp(i) - 500'000), names_, q_);
  }
  /// Cycle i's wrench: the hand's weight, and from cycle 6 on the push (this fires the cycle).
  void Wrench(int i) {
    reading_.stamp = Timestamp(Stamp(i));
    reading_.force_S = g_S_ + (i > 5 ? push_S_ : Eigen::Vector3d::Zero());
    reading_.torque_S = weight_torque_S_ + (i > 5 ? push_torque_S_ : Eigen::Vector3d::Zero());
    service_->OnWrench(reading_);
  }

 private:
  static std::int64_t Stamp(int i) { return (2 + static_cast<std::int64_t>(i)) * 1'000'000LL; }

  predictor::PredictionService* service_;
  const std::vector<std::string> names_{"joint2", "joint4", "joint6", "joint7"};
  std::vector<double> q_{0.75, 1.45, 0.4, 0.6};
  Eigen::Vector3d g_S_, weight_torque_S_, push_S_, push_torque_S_;
  generators::WrenchReading reading_;
};

}  // namespace contactfusion::testing
