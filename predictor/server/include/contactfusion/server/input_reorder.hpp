#pragma once
/// @file
/// The server's inputs put back in stamp order across topics before the fusion sees them.
///
/// DDS keeps the order of one writer's samples, not across topics: a tactile array or a joint
/// state can be taken before a wrench stamped earlier (seen in the soak: after a 20 ms hiccup
/// the tactile arrays of two later stamps came before 19 wrenches). Delivered as taken, the
/// newer stamp moves the fusion's clock on and the wrenches' cycles all carry it instead of
/// their own — 38 cycles with one stamp, and a controller waiting for its wrench's cycle never
/// sees it.
///
/// The rule: the F/T paces the cycles, so a reading is released once a wrench stamped at or
/// after it has been taken (the *pace*); what is released goes out in stamp order (at equal
/// stamps the joint state, then the wrench, then the rest, then by arrival). A reading held
/// for `max_hold` of wall time is released anyway, with everything stamped before it, so a
/// late or dead F/T holds the other inputs back by at most that. Without an F/T (`paced`
/// false) nothing is held: each batch taken is released at once, sorted.

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "contactfusion/io/readings.hpp"

namespace contactfusion::server {

/// One reading taken from a topic, waiting for its turn.
struct TakenReading {
  predictor::Reading reading;
  std::string line;          ///< its codec line when it came through the codec (object poses)
  int input{0};              ///< the monitor's input it counts for
  std::int64_t sent_ns{0};   ///< the writer's clock when written (DDS source timestamp); 0: unknown
  std::int64_t taken_ns{0};  ///< ours when taken (DDS clock)
};

class InputReorder {
 public:
  using Clock = std::chrono::steady_clock;

  /// `paced`: the robot has an F/T whose wrenches pace the cycles.
  InputReorder(bool paced, std::chrono::nanoseconds max_hold);

  /// A reading taken at `now` (wall clock).
  void Add(TakenReading&& r, Clock::time_point now);
  /// Appends to `out`, in delivery order, what may be delivered at `now`.
  void Release(Clock::time_point now, std::vector<TakenReading>* out);
  /// Everything held, in order (at shutdown).
  void ReleaseAll(std::vector<TakenReading>* out);
  /// When the oldest held reading must go out at the latest (none: nothing is held).
  std::optional<Clock::time_point> NextDeadline() const;
  std::size_t held() const { return held_.size(); }

 private:
  struct Held {
    TakenReading r;
    Clock::time_point deadline;
    std::uint64_t arrival;
  };
  void ReleaseUpTo(std::optional<Timestamp> bound, std::vector<TakenReading>* out);

  bool paced_;
  std::chrono::nanoseconds max_hold_;
  std::vector<Held> held_;
  std::optional<Timestamp> pace_;  // the newest wrench stamp taken
  std::uint64_t arrivals_{0};
};

}  // namespace contactfusion::server
