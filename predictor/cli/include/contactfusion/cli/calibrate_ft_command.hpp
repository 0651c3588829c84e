#pragma once
/// @file
/// `contactfusion calibrate-ft READINGS.jsonl --robot ROBOT.yaml`: the hand's mass and centre
/// of mass behind the F/T sensor from still poses out of contact (joint states and wrenches in
/// the readings format), printed as the robot config's `force_torque` keys.

#include <iosfwd>
#include <string>

namespace contactfusion::predictor {

struct CalibrateFtOptions {
  std::string input;    ///< readings (JSON Lines), or "-"
  std::string robot;    ///< robot config or URDF (with its F/T sensor)
  int min_samples{50};  ///< wrenches a pose must be held for to count as still
  double still_tolerance{0.002};  ///< rad (m): joint motion allowed within a still pose
};

/// @return 0 with the estimate on `out`; 2 for a bad input or robot, or when the poses do not
///         determine the estimate (the reason on `err`).
int RunCalibrateFt(const CalibrateFtOptions& options, std::istream& stdin_stream, std::ostream& out, std::ostream& err);

}  // namespace contactfusion::predictor
