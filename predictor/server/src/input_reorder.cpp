#include "contactfusion/server/input_reorder.hpp"

#include <algorithm>

namespace contactfusion::server {
namespace {

using predictor::Reading;

// At equal stamps the joint state first (a wrench's cycle uses the posture of its own instant,
// as the validation delivers them), then the wrench that fires the cycle, then the rest.
int KindRank(Reading::Kind k) {
  switch (k) {
    case Reading::Kind::kJointState: return 0;
    case Reading::Kind::kWrench: return 1;
    case Reading::Kind::kTactile: return 2;
    case Reading::Kind::kDepth: return 3;
    default: return 4;
  }
}

}  // namespace

InputReorder::InputReorder(bool paced, std::chrono::nanoseconds max_hold) : paced_(paced), max_hold_(max_hold) {}

void InputReorder::Add(TakenReading&& r, Clock::time_point now) {
  // Only a wrench the service will take paces: a NaN one (refused there) stamped far ahead
  // would otherwise release everything early from then on.
  if (r.reading.kind == Reading::Kind::kWrench && r.reading.wrench.finite() && (!pace_ || r.reading.stamp > *pace_))
    pace_ = r.reading.stamp;
  held_.push_back(Held{std::move(r), now + max_hold_, arrivals_++});
}

void InputReorder::Release(Clock::time_point now, std::vector<TakenReading>* out) {
  if (!paced_) return ReleaseAll(out);
  // What has waited its longest goes out, and with it everything stamped no later.
  std::optional<Timestamp> bound = pace_;
  for (const Held& h : held_)
    if (h.deadline <= now && (!bound || h.r.reading.stamp > *bound)) bound = h.r.reading.stamp;
  ReleaseUpTo(bound, out);
}

void InputReorder::ReleaseAll(std::vector<TakenReading>* out) {
  if (held_.empty()) return;
  Timestamp bound = held_.front().r.reading.stamp;
  for (const Held& h : held_) bound = std::max(bound, h.r.reading.stamp);
  ReleaseUpTo(bound, out);
}

void InputReorder::ReleaseUpTo(std::optional<Timestamp> bound, std::vector<TakenReading>* out) {
  if (!bound) return;
  // Partitioned stably, so what stays keeps its arrival order.
  const auto stays = std::stable_partition(held_.begin(), held_.end(), [&](const Held& h) { return h.r.reading.stamp <= *bound; });
  std::sort(held_.begin(), stays, [](const Held& x, const Held& y) {
    if (x.r.reading.stamp != y.r.reading.stamp) return x.r.reading.stamp < y.r.reading.stamp;
    if (KindRank(x.r.reading.kind) != KindRank(y.r.reading.kind)) return KindRank(x.r.reading.kind) < KindRank(y.r.reading.kind);
    return x.arrival < y.arrival;
  });
  for (auto it = held_.begin(); it != stays; ++it) out->push_back(std::move(it->r));
  held_.erase(held_.begin(), stays);
}

std::optional<InputReorder::Clock::time_point> InputReorder::NextDeadline() const {
  if (held_.empty()) return std::nullopt;
  Clock::time_point first = held_.front().deadline;
  for (const Held& h : held_) first = std::min(first, h.deadline);
  return first;
}

}  // namespace contactfusion::server
