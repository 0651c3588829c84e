#include "contactfusion/fusion/rejection.hpp"

namespace contactfusion::fusion {

std::string_view ReasonName(RejectReason reason) {
  switch (reason) {
    case RejectReason::kNan: return "nan";
    case RejectReason::kLikelihoodRange: return "likelihood_range";
    case RejectReason::kOutOfBounds: return "out_of_bounds";
    case RejectReason::kUnknownSource: return "unknown_source";
    case RejectReason::kStaleStamp: return "stale_stamp";
    case RejectReason::kTypeMismatch: return "type_mismatch";
    case RejectReason::kAlreadyPlugged: return "already_plugged";
    case RejectReason::kInvalidSettings: return "invalid_settings";
    case RejectReason::kSuperseded: return "superseded";
    case RejectReason::kNulled: return "nulled";
    case RejectReason::kInNull: return "in_null";
    case RejectReason::kTooManySources: return "too_many_sources";
    case RejectReason::kBatchTooLarge: return "batch_too_large";
    case RejectReason::kSpaceFull: return "space_full";
    case RejectReason::kCount: break;
  }
  return "?";
}

std::optional<RejectReason> ParseReason(std::string_view name) {
  for (RejectReason r : kAllRejectReasons)
    if (ReasonName(r) == name) return r;
  return std::nullopt;
}

bool IsInvalidInput(RejectReason reason) {
  switch (reason) {
    case RejectReason::kSuperseded:
    case RejectReason::kNulled:
    case RejectReason::kInNull:
    case RejectReason::kSpaceFull:  // the input may be fine: the space is at its configured size
    case RejectReason::kCount: return false;
    default: return true;
  }
}

std::uint64_t RejectionCounts::InvalidTotal() const {
  std::uint64_t t = 0;
  for (RejectReason r : kAllRejectReasons)
    if (IsInvalidInput(r)) t += (*this)[r];
  return t;
}

}  // namespace contactfusion::fusion
