#pragma once
/// @file
/// The validation experiment's protocol (predictor/validation/README.md "Protocol"): per touch, a
/// guarded move of the simulated robot toward where the mirror believes the object is,
/// stopped by the F/T generator's own detector on the noisy reading; the readings recorded;
/// then every row's PredictionService replays every touch, and the metrics are taken at
/// the first cycle at or after the stop. Deterministic for a seed, whatever the job count:
/// touches are simulated independently, and each row replays them in order.

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "contactfusion/io/readings.hpp"
#include "contactfusion/validation/results.hpp"
#include "contactfusion/validation/scenario.hpp"

namespace contactfusion::predictor {

struct ValidationOptions {
  std::vector<int> seeds{1};
  int jobs{1};
  /// Called from the calling thread with the fraction done and what is running.
  std::function<void(double fraction, const std::string& what)> progress;
  int max_views{4};  ///< touches drawn in the report's 3D view (first seed)
  /// Fitting the confidence model: every row keeps every contact (min_confidence 0), and the
  /// results carry each measuring-cycle contact's features and whether it matched.
  bool collect_confidence_samples{false};
};

/// Runs the scenario for every seed. The rows' figures are medians over the seeds; the
/// touches and views are the first seed's. @throws LoadError for a bad scenario.
/// Row `r` of the table from each seed's rows: the median of each figure; ε and σ over the
/// seeds in which the row detected a touch (0 when it never did).
RowResult MedianOverSeeds(const std::vector<std::vector<RowResult>>& per_seed, std::size_t r);

/// One touch of a seed as the simulated robot performed it: every reading its sensors
/// delivered, in delivery order (a tare where the F/T is tared), and what really happened.
struct SimulatedTouch {
  int index{0};                 ///< in the scenario's order of touches
  std::string object;           ///< the target
  bool dropped{false};          ///< not scored (unreachable, never detected, ...): drop_reason
  std::string drop_reason;
  double onset_s{0}, stop_s{0};  ///< first contact, the robot's stop (stamps, s)
  std::vector<Eigen::Vector3d> ground_truth_W;  ///< the contact regions at the stop
  std::vector<Reading> readings;
};
struct SimulatedRun {
  std::map<std::string, scene::PoseEstimate> mirror_poses;  ///< what the robot's perception believes
  std::vector<SimulatedTouch> touches;                      ///< the simulated ones (not the skipped)
};

/// The first `max_touches` touches of the scenario for `seed` (all for < 0), simulated on
/// `jobs` threads exactly as the validation does: what `contactfusion simrobot` publishes.
/// @throws LoadError for a bad scenario.
SimulatedRun SimulateTouches(const ScenarioConfig& scenario, int seed, int jobs, int max_touches = -1);

ValidationResults RunValidation(const ScenarioConfig& scenario, const ValidationOptions& options,
                                ValidationTiming* timing = nullptr);

}  // namespace contactfusion::predictor
