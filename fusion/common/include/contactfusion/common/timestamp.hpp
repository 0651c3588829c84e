#pragma once
/// @file
/// Time as int64 nanoseconds. Stamps come from the input, never from the wall clock, so a
/// replay is bit-identical.

#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>

namespace contactfusion {

/// A duration in nanoseconds; Duration::max() stands for "infinite".
using Duration = std::chrono::nanoseconds;

/// An instant: nanoseconds since an epoch chosen by the input.
class Timestamp {
 public:
  constexpr Timestamp() = default;
  constexpr explicit Timestamp(std::int64_t ns) : ns_(ns) {}

  constexpr std::int64_t ns() const { return ns_; }
  static constexpr Timestamp Min() { return Timestamp(std::numeric_limits<std::int64_t>::min()); }

  friend constexpr bool operator==(Timestamp a, Timestamp b) { return a.ns_ == b.ns_; }
  friend constexpr bool operator!=(Timestamp a, Timestamp b) { return a.ns_ != b.ns_; }
  friend constexpr bool operator<(Timestamp a, Timestamp b) { return a.ns_ < b.ns_; }
  friend constexpr bool operator<=(Timestamp a, Timestamp b) { return a.ns_ <= b.ns_; }
  friend constexpr bool operator>(Timestamp a, Timestamp b) { return a.ns_ > b.ns_; }
  friend constexpr bool operator>=(Timestamp a, Timestamp b) { return a.ns_ >= b.ns_; }

 private:
  std::int64_t ns_ = 0;
};

/// The one conversion between seconds (double) and nanoseconds: rounded to the nearest
/// nanosecond everywhere. @pre |seconds| < 9.2e9 and finite (callers validate first).
inline Duration DurationFromSeconds(double seconds) { return Duration(std::llround(seconds * 1e9)); }
inline Timestamp TimestampFromSeconds(double seconds) { return Timestamp(std::llround(seconds * 1e9)); }
constexpr double ToSeconds(Duration d) { return static_cast<double>(d.count()) * 1e-9; }
constexpr double ToSeconds(Timestamp t) { return static_cast<double>(t.ns()) * 1e-9; }

/// True iff at least `d` has elapsed from `from` to `to` (`to − from ≥ d`), without overflow.
/// An infinite duration (Duration::max()) never elapses.
constexpr bool Elapsed(Timestamp from, Timestamp to, Duration d) {
  if (d == Duration::max()) return false;
  return static_cast<__int128>(to.ns()) - static_cast<__int128>(from.ns()) >=
         static_cast<__int128>(d.count());
}

}  // namespace contactfusion
