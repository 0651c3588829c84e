#pragma once
/// @file
/// The published list of reasons why input is rejected or discarded, and their counters.
/// The update calls never throw: they count one of these instead.

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace contactfusion::fusion {

/// Why input did not (or no longer does) contribute. "Invalid" reasons are bad input;
/// the others are the fusion rules at work. Unit: hypotheses unless noted.
enum class RejectReason : std::uint8_t {
  kNan = 0,          ///< invalid: a non-finite location, likelihood or force
  kLikelihoodRange,  ///< invalid: likelihood outside [0, 1]
  kOutOfBounds,      ///< invalid: location outside the voxel grid's range
  kUnknownSource,    ///< invalid: batch or event for a source that is not plugged (batches/events)
  kStaleStamp,       ///< invalid: a batch not newer than its source's last one (batches)
  kTypeMismatch,     ///< invalid: batch type differs from the source's fixed type (batches)
  kAlreadyPlugged,   ///< invalid: plug of a source that is plugged (events)
  kInvalidSettings,  ///< invalid: plug with an empty name or invalid settings (events)
  kSuperseded,       ///< rule: a buffered batch replaced by a newer one before fusion (batches)
  kNulled,           ///< rule: a stored entry deleted by a Null entry or region (entries)
  kInNull,           ///< rule: an arriving entry dropped inside a live Null (entries)
  kTooManySources,   ///< invalid: plug beyond limits.max_sources (events)
  kBatchTooLarge,    ///< invalid: a batch of more than limits.max_hypotheses_per_batch (batches)
  kSpaceFull,        ///< limit: an entry for a new voxel while the space holds limits.max_voxels (entries)
  kCount
};

inline constexpr std::size_t kRejectReasonCount = static_cast<std::size_t>(RejectReason::kCount);

/// Every reason in published order.
inline constexpr std::array<RejectReason, kRejectReasonCount> kAllRejectReasons{
    RejectReason::kNan,         RejectReason::kLikelihoodRange, RejectReason::kOutOfBounds,
    RejectReason::kUnknownSource, RejectReason::kStaleStamp,    RejectReason::kTypeMismatch,
    RejectReason::kAlreadyPlugged, RejectReason::kInvalidSettings, RejectReason::kSuperseded,   RejectReason::kNulled,
    RejectReason::kInNull,      RejectReason::kTooManySources,  RejectReason::kBatchTooLarge,
    RejectReason::kSpaceFull};

/// The published name ("nan", "likelihood_range", …).
std::string_view ReasonName(RejectReason reason);
std::optional<RejectReason> ParseReason(std::string_view name);
/// True for reasons that mean bad input (fatal under `fuse --strict`).
bool IsInvalidInput(RejectReason reason);

/// Counters per reason.
struct RejectionCounts {
  std::array<std::uint64_t, kRejectReasonCount> count{};

  std::uint64_t& operator[](RejectReason r) { return count[static_cast<std::size_t>(r)]; }
  std::uint64_t operator[](RejectReason r) const { return count[static_cast<std::size_t>(r)]; }
  RejectionCounts& operator+=(const RejectionCounts& o) {
    for (std::size_t i = 0; i < kRejectReasonCount; ++i) count[i] += o.count[i];
    return *this;
  }
  std::uint64_t Total() const {
    std::uint64_t t = 0;
    for (auto c : count) t += c;
    return t;
  }
  /// Sum over the invalid-input reasons only.
  std::uint64_t InvalidTotal() const;
};

}  // namespace contactfusion::fusion
