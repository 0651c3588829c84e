#pragma once
/// @file
/// `contactfusion simrobot`: the validation world's robot, live on DDS. It performs the
/// scenario's touches (simulated first, exactly as the validation does: the robot's own F/T
/// detector stops each guarded move), publishes what its sensors deliver on the server's
/// topics (joint states and wrench at 1 kHz, tactile at 100 Hz, depth at 30 Hz, noisy
/// object poses at 10 Hz), calls tare and reset where the protocol does, and prints the
/// contacts a running `contactfusion serve` returns, with their error against the truth.

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace contactfusion::predictor {

struct SimRobotOptions {
  std::string scenario;   ///< default: config/scenarios/builtin.yaml
  int seed{1};
  int touches{-1};        ///< the first N touches (< 0: all)
  int jobs{2};            ///< threads simulating the touches before they are published
  std::string ns{"/"};
  int domain{-1};
  std::string security_dir;  ///< DDS Security files (serve's --security)
  std::vector<std::string> remaps;
  /// Publish as fast as the server keeps up: each wrench waits for its cycle's contacts.
  bool fast{false};
  double wait_s{10};      ///< for the server to appear
  std::string output;     ///< write every cycle received here (JSON Lines), "" for none
  /// Measure each wrench's latency: from its publish to its cycle's contacts received.
  bool latency{false};
  double duration_s{0};   ///< stop publishing after this long (s of the published stream; 0: all touches)
  /// With `latency`: every wrench's latency (µs), in order, and how many cycles never came.
  std::vector<double>* latencies_us{nullptr};
  std::uint64_t* lost{nullptr};
  std::string latency_file;  ///< with `latency`: "stamp_ns latency_us" per cycle received, as they come
  int repeat{1};             ///< publish the touches this many times, stamps moved on each pass (a soak)
  double time_offset_s{0};   ///< added to every stamp (a restarted robot whose clock went on)
};

/// @return 0; 2 for a bad scenario or option; 4 when no server answered within wait_s;
///         1 when the output cannot be written.
int RunSimRobot(const SimRobotOptions& options, std::ostream& out, std::ostream& err);

}  // namespace contactfusion::predictor
