#pragma once
/// @file
/// The validation experiment's protocol (predictor/validation/README.md "Protocol"): per touch, a
/// guarded move of the simulated robot toward where the mirror believes the object is,
/// stopped by the F/T generator's own detector on the noisy reading; the readings recorded;
/// then every row's PredictionService replays every touch, and the metrics are taken at
/// the first cycle at or after the stop. Deterministic for a seed, whatever the job count:
/// touches are simulated independently, and each row replays them in order.

#include <functional>
#include <string>
#include <vector>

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

ValidationResults RunValidation(const ScenarioConfig& scenario, const ValidationOptions& options,
                                ValidationTiming* timing = nullptr);

}  // namespace contactfusion::predictor
