#pragma once
/// @file
/// When a disagreement becomes a surprise: once it has held, cycle after cycle, for a set
/// time. The fusion's contacts change between the readings of its slower sensors (a contact
/// put 11–16 cm off for 1–5 ms, then gone); a disagreement that does not outlast one reading
/// period of the slowest felt sensor is the fusion changing its mind, not the world.

#include <optional>
#include <vector>

#include "contactfusion/common/timestamp.hpp"
#include "contactfusion/prediction/surprise_detector.hpp"

namespace contactfusion::predictor {

class SurpriseHold {
 public:
  /// `hold_s` ≥ 0 (0: every disagreement is a surprise at once).
  explicit SurpriseHold(double hold_s = 0.0) : hold_(DurationFromSeconds(hold_s)) {}

  /// Keeps of `events` (one cycle's disagreements, SurpriseDetector's) those whose kind and
  /// object have had a disagreement in every cycle since at least `hold` before `stamp`; the
  /// others wait. A cycle without one ends its run.
  void Filter(Timestamp stamp, std::vector<SurpriseEvent>* events);

 private:
  struct Run {
    SurpriseEvent::Kind kind;
    std::optional<scene::ObjectIndex> object;
    Timestamp since;
  };
  Duration hold_;
  std::vector<Run> runs_, next_;
};

}  // namespace contactfusion::predictor
