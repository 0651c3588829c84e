#pragma once
/// @file
/// Finger-pose hypothesis generator (paper §V-E; single-contact per finger): a compliant
/// finger joint deflected from its reference beyond a threshold puts uniform hypotheses on
/// the surface of the phalanx it carries, on the side a push must have come from.

#include <optional>
#include <string>
#include <vector>

#include "contactfusion/common/refusal.hpp"
#include "contactfusion/common/timestamp.hpp"
#include "contactfusion/fusion/types.hpp"
#include "contactfusion/generators/batch_builder.hpp"
#include "contactfusion/scene/kinematics.hpp"
#include "contactfusion/scene/robot_config.hpp"
#include "contactfusion/scene/surface_samples.hpp"

namespace contactfusion::generators {

struct FingerPoseConfig {
  double deflection_threshold{0.02};  ///< rad (or m)
  /// s: the reference is the mean of the readings over this long after Reset (the hand held
  /// still): one reading carries the encoder's noise into every deflection until the next
  /// Reset. 0: the first reading (the default: every measured table of the project is of it;
  /// 0.1 with a 5 mrad threshold was measured in predictor/generators/README.md).
  double reference_window{0.0};
};

class FingerPoseGenerator {
 public:
  /// Uses the robot config's compliant joints. @pre `robot` outlives the generator.
  FingerPoseGenerator(const scene::Robot& robot, const FingerPoseConfig& config, const fusion::VoxelGrid& grid);

  /// Captures the reference positions (call after commanding the fingers). Until the first
  /// Reset, the first Generate captures them, so fingers at rest are never "deflected".
  void Reset(const scene::KinematicsData& data);
  /// Hypotheses for the deflected joints of `data`; Σ p = 1 per deflected finger.
  /// @return a reason for non-finite joint values, with nothing emitted.
  std::optional<Refusal> Generate(Timestamp stamp, const scene::KinematicsData& data, fusion::HypothesisBatch* batch);

 private:
  struct Finger {
    int joint;
    int q_index;
    int link;  // the phalanx the joint carries
    std::vector<scene::SurfacePoint> samples;
    double reference{0};
    double reference_sum{0};
  };
  const scene::Robot* robot_;
  FingerPoseConfig config_;
  BatchBuilder builder_;
  std::vector<Finger> fingers_;
  std::vector<fusion::Hypothesis> scratch_;
  bool has_reference_{false};
  std::optional<Timestamp> reference_start_;  // the first Generate after Reset
  int reference_readings_{0};                 // averaged into the references so far
};

}  // namespace contactfusion::generators
