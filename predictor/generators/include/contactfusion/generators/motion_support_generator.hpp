#pragma once
/// @file
/// Motion-support generator (paper §V-F, Eq. 8; Support, binary): the joint velocity by least
/// squares over a short window (encoder noise makes a two-sample difference useless at
/// 1 kHz), the hand predicted at t + horizon, and Support on the hand surface at the
/// predicted pose where the surface faces the motion (n · v̂ ≥ cos 60°).

#include <optional>
#include <string>
#include <vector>

#include "contactfusion/common/refusal.hpp"
#include "contactfusion/common/timestamp.hpp"
#include "contactfusion/fusion/types.hpp"
#include "contactfusion/generators/batch_builder.hpp"
#include "contactfusion/generators/hand_model.hpp"

namespace contactfusion::generators {

struct MotionSupportConfig {
  double window{0.05};      ///< s, least-squares window
  double horizon{0.05};     ///< s, how far ahead the hand is predicted
  double likelihood{0.3};   ///< the paper's value
  double min_speed{0.002};  ///< m/s: slower surface points give no Support
  double max_angle_deg{60};
};

class MotionSupportGenerator {
 public:
  /// @pre `hand` outlives the generator.
  MotionSupportGenerator(HandModel* hand, const MotionSupportConfig& config, const fusion::VoxelGrid& grid);

  /// Records a joint state (configuration vector). Refused: wrong size, non-finite, or not
  /// newer than the previous one.
  std::optional<Refusal> AddJointState(Timestamp stamp, const Eigen::VectorXd& q);
  /// The same by joint names (the others keep their last value). Refused: unknown or
  /// position-less joints, non-finite values.
  std::optional<Refusal> AddJointState(Timestamp stamp, const std::vector<std::string>& names,
                                           const std::vector<double>& values);
  /// Support at the predicted pose for the newest state (empty with fewer than 3 states in
  /// the window or no motion).
  void Generate(fusion::HypothesisBatch* batch);
  /// The least-squares joint velocity over the window (rad/s, m/s); zero with fewer than
  /// three states. The reference stays valid until the next call.
  const Eigen::VectorXd& Velocity() const;

 private:
  HandModel* hand_;
  MotionSupportConfig config_;
  BatchBuilder builder_;
  struct State {
    Timestamp stamp;
    Eigen::VectorXd q;
  };
  // The window, oldest first, in history_[0, count_); the slots past count_ keep their
  // vectors' storage for the next states, so a steady 1 kHz stream does not allocate.
  std::vector<State> history_;
  std::size_t count_ = 0;
  scene::KinematicsData now_, ahead_;
  mutable Eigen::VectorXd velocity_, sum_q_, sum_tq_, q_now_, q_ahead_;  // reused: no allocation per call
};

}  // namespace contactfusion::generators
