#pragma once
/// @file
/// The other end of the server's inputs: readings published as a robot's drivers would
/// (joint states, wrench, tactile, depth as 32FC1 metres, object poses), with ROS 2's sensor
/// QoS. `contactfusion simrobot`, the tests and the latency benchmark publish through it.

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "contactfusion/dds/entity.hpp"
#include "contactfusion/dds/messages.hpp"
#include "contactfusion/dds/ros_names.hpp"
#include "contactfusion/io/readings.hpp"
#include "contactfusion/scene/robot_config.hpp"

namespace contactfusion::server {

class ReadingPublisher {
 public:
  /// Topics under `ns` (names as the server's, remapped by `remaps`); `pads` names the tactile
  /// pads in reading order, `objects` the objects whose poses are published.
  ReadingPublisher(const dds::Participant& p, const std::string& ns, const std::vector<scene::TactilePad>& pads,
                   const std::vector<std::string>& objects, const dds::Remappings& remaps = {});
  ~ReadingPublisher();
  /// Publishes a joint state, wrench, tactile, depth or object pose reading (tare and reset
  /// are services: false). @return whether it was written.
  bool Publish(const predictor::Reading& r);
  /// Whether a server reads the joint states and the wrench.
  bool Matched() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace contactfusion::server
