#pragma once
/// @file
/// `contactfusion serve`: a PredictionService on live DDS topics, readable by ROS 2 nodes on
/// rmw_cyclonedds. One thread: it waits on the inputs, hands every message received to the
/// service in stamp order across topics (the fusion never reads the wall clock), publishes each cycle's
/// contacts at once, the markers and diagnostics at their rates, and answers the tare, reset,
/// plug and unplug services. Bad input is refused and counted, never fatal.

#include <atomic>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

namespace contactfusion::server {

struct ServerOptions {
  std::string config;              ///< service YAML
  std::string ns{"/"};             ///< ROS namespace of every topic and service
  int domain{-1};                  ///< DDS domain (< 0: CYCLONEDDS_URI's, else 0)
  std::string security_dir;        ///< DDS Security files (dds/security.hpp); "" for none
  std::string record;              ///< also record every delivered reading here ("" for none)
  double markers_rate{10};         ///< Hz (0: no markers)
  double diagnostics_rate{1};      ///< Hz
  std::string frame_id{"world"};   ///< the world frame's name in every header
  std::vector<std::string> remaps; ///< FROM:=TO, FROM one of the relative names of topics()
  /// Depth images are prepared on a thread of their own (false: on the fusion thread, where an
  /// image's milliseconds delay the F/T cycles behind it).
  bool depth_thread{true};
  /// Inputs are delivered in stamp order across topics, paced by the F/T: a reading waits for
  /// a wrench stamped at or after it, at most this long (ms; input_reorder.hpp says why).
  int reorder_hold_ms{50};
  /// Publish this server's own hypothesis batches on `hypotheses` (multi-robot sharing).
  bool share{false};
  /// Other servers whose `hypotheses` are fused here: "NS" or "NS=x,y,z,roll,pitch,yaw" — their
  /// world frame in this robot's (m, degrees; rotation about x, then y, then z, fixed axes).
  /// Their sources are plugged as "<ns without the leading />/<generator>".
  std::vector<std::string> share_from;
};


/// One topic or service of the server, as the README's table lists it.
struct TopicInfo {
  std::string name;   ///< ROS name, resolved
  std::string type;   ///< ROS type (package/msg/Name)
  std::string qos;    ///< "sensor" (best effort, keep last 5) or "reliable" (keep last 10)
  std::string role;   ///< "in", "out" or "service"
};

class PredictionServer {
 public:
  /// Loads the service and creates every topic. @throws LoadError for a bad config,
  /// std::invalid_argument for a bad name or remapping, dds::DdsError when DDS fails,
  /// std::runtime_error when the recording cannot be written.
  PredictionServer(const ServerOptions& options, std::ostream* log);
  ~PredictionServer();

  /// Serves until `stop` is true (looked at every 20 ms at least), then flushes the record.
  /// @return 0; 1 when the recording could not be written whole.
  int Run(const std::atomic<bool>& stop);
  const std::vector<TopicInfo>& topics() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace contactfusion::server
