#include "contactfusion/prediction/surprise_hold.hpp"

#include <algorithm>

namespace contactfusion::predictor {

void SurpriseHold::Filter(Timestamp stamp, std::vector<SurpriseEvent>* events) {
  auto run_of = [](std::vector<Run>& runs, const SurpriseEvent& e) {
    return std::find_if(runs.begin(), runs.end(), [&](const Run& r) { return r.kind == e.kind && r.object == e.object; });
  };
  next_.clear();
  for (const SurpriseEvent& e : *events) {
    if (run_of(next_, e) != next_.end()) continue;  // a second event of the same run
    const auto it = run_of(runs_, e);
    // Continued from the last cycle, or begun now (also when time went back: a replay).
    const bool continued = it != runs_.end() && it->since <= stamp;
    next_.push_back({e.kind, e.object, continued ? it->since : stamp});
  }
  runs_.swap(next_);
  events->erase(std::remove_if(events->begin(), events->end(),
                               [&](const SurpriseEvent& e) { return !Elapsed(run_of(runs_, e)->since, stamp, hold_); }),
                events->end());
}

}  // namespace contactfusion::predictor
