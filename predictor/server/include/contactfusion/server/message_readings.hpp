#pragma once
/// @file
/// ROS 2 input messages to the service's readings (the same Reading type `replay` reads), each
/// conversion refusing what does not fit with a reason and never throwing: wrong array sizes,
/// an unknown tactile pad, a depth image of the wrong encoding or size, a quaternion that is
/// not a unit one. Values the service itself checks (NaN joints, NaN wrench) pass through to it.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "contactfusion/common/refusal.hpp"
#include "contactfusion/dds/messages.hpp"
#include "contactfusion/io/readings.hpp"
#include "contactfusion/scene/robot_config.hpp"

namespace contactfusion::server {

using predictor::Reading;

/// sensor_msgs/JointState: names and positions (velocity and effort are not used). Keeps the
/// last name list so a stream repeating the same names shares one copy (no allocation).
class JointStateReader {
 public:
  std::optional<Refusal> Read(const dds::msg::JointState& m, Reading* out);

 private:
  std::shared_ptr<const std::vector<std::string>> names_;
};

/// geometry_msgs/WrenchStamped: force and torque in the sensor frame.
std::optional<Refusal> ReadWrench(const dds::msg::WrenchStamped& m, Reading* out);

/// contactfusion_msgs/TactileArray: pads by name. A message may carry some pads only; the
/// others keep their last values (zero before their first), so every reading has all pads.
class TactileReader {
 public:
  explicit TactileReader(const std::vector<scene::TactilePad>& pads);
  std::optional<Refusal> Read(const dds::msg::TactileArray& m, Reading* out);

 private:
  std::vector<std::string> names_;
  std::vector<std::vector<double>> latest_;
};

/// sensor_msgs/Image: 16UC1 (millimetres) or 32FC1 (metres), little-endian, of the camera's
/// size; 0 and non-finite pixels (ROS's "no return") are invalid (0).
std::optional<Refusal> ReadDepthImage(const dds::msg::Image& m, const scene::DepthCamera& camera, Reading* out);

/// geometry_msgs/PoseWithCovarianceStamped (or one entry of an ObjectPoseArray) of `object`.
/// The pose goes through the readings codec: `line` is its line, which parsed gives `out`, so
/// a recording that writes `line` replays bit for bit (a rotation written back as a
/// quaternion would not).
std::optional<Refusal> ReadObjectPose(const std::string& object, const dds::msg::Header& header,
                                      const geometry_msgs_msg_dds__PoseWithCovariance_& pose, Reading* out,
                                      std::string* line);

/// contactfusion_msgs/HypothesisBatch of another robot's server: its generator `source` as
/// `prefix + source`, positions moved into this robot's world by X_WP.
std::optional<Refusal> ReadSharedBatch(const dds::msg::HypothesisBatch& m, const std::string& prefix,
                                       const Eigen::Isometry3d& X_WP, Reading* out);

}  // namespace contactfusion::server
