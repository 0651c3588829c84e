#include "contactfusion/prediction/surprise_hold.hpp"

#include <algorithm>

namespace contactfusion::predictor {

void SurpriseHold::Filter(Timestamp stamp, std::vector<SurpriseEvent>* events) {
  auto unexpected = [](const SurpriseEvent& e) { return e.kind == SurpriseEvent::Kind::kUnexpected; };
  if (std::none_of(events->begin(), events->end(), unexpected)) {
    since_.reset();
    return;
  }
  if (!since_ || *since_ > stamp) since_ = stamp;  // begun now (also when time went back: a replay)
  if (!Elapsed(*since_, stamp, hold_)) events->erase(std::remove_if(events->begin(), events->end(), unexpected), events->end());
}

}  // namespace contactfusion::predictor
