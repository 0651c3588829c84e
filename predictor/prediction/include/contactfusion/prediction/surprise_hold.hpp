#pragma once
/// @file
/// When a contact the mirror does not explain becomes a surprise: once the disagreement has
/// held, cycle after cycle, for a set time. The fusion's contacts change between the readings
/// of its slower sensors (a contact put 11–16 cm off for 1–5 ms, then gone); a disagreement
/// that does not outlast one reading period of the slowest felt sensor is the fusion changing
/// its mind, not the world. Missing contacts pass at once: they are about no contact being
/// reported, which that flicker cannot make, and their margin already waits for what a present
/// object would take to be felt.

#include <optional>
#include <vector>

#include "contactfusion/common/timestamp.hpp"
#include "contactfusion/prediction/surprise_detector.hpp"

namespace contactfusion::predictor {

class SurpriseHold {
 public:
  /// `hold_s` ≥ 0 (0: every disagreement is a surprise at once).
  explicit SurpriseHold(double hold_s = 0.0) : hold_(DurationFromSeconds(hold_s)) {}

  /// Of `events` (one cycle's disagreements, SurpriseDetector's), keeps the unexpected ones
  /// once some unexpected disagreement has been in every cycle since at least `hold` before
  /// `stamp`, and every missing one; a cycle without an unexpected one ends the run.
  void Filter(Timestamp stamp, std::vector<SurpriseEvent>* events);

 private:
  Duration hold_;
  std::optional<Timestamp> since_;  // the run of cycles with an unexpected disagreement
};

}  // namespace contactfusion::predictor
