#pragma once
/// @file
/// The one way runtime input is refused: a kind (for counting) and a detail (for people, naming
/// the field, joint, object or source). Generators, the scene mirror and the prediction
/// service return it; nothing in the 1 kHz loop throws. Setup errors (a file, a model) are
/// exceptions instead (error.hpp).

#include <array>
#include <cstdint>
#include <string>

#include "contactfusion/common/enum_names.hpp"

namespace contactfusion {

enum class RefusalKind : std::uint8_t {
  kNotFinite,      ///< a NaN or infinite value
  kWrongSize,      ///< an array of the wrong length (taxels, image, joint names vs values)
  kUnknownName,    ///< a joint, object or source the model does not have
  kOutOfRange,     ///< a value beyond its physical range (a joint beyond its limits)
  kStaleStamp,     ///< not newer than the source's previous reading
  kNotConfigured,  ///< a reading of a sensor the robot config does not describe
  kInvalid,        ///< any other value out of its domain (a mimic joint, a covariance, settings)
};
inline constexpr std::size_t kRefusalKinds = 7;

constexpr std::array<EnumName<RefusalKind>, kRefusalKinds> EnumNames(RefusalKind*) {
  return {{{RefusalKind::kNotFinite, "not_finite"},
           {RefusalKind::kWrongSize, "wrong_size"},
           {RefusalKind::kUnknownName, "unknown_name"},
           {RefusalKind::kOutOfRange, "out_of_range"},
           {RefusalKind::kStaleStamp, "stale_stamp"},
           {RefusalKind::kNotConfigured, "not_configured"},
           {RefusalKind::kInvalid, "invalid"}}};
}

/// Why an input was refused; nothing changed when it is returned.
struct Refusal {
  RefusalKind kind{RefusalKind::kInvalid};
  std::string detail;  ///< e.g. "unknown joint 'elbow'"
};

/// Refusals counted by kind (index: the kind's value).
struct RefusalCounts {
  std::array<std::uint64_t, kRefusalKinds> by_kind{};
  void Count(RefusalKind kind) { ++by_kind[static_cast<std::size_t>(kind)]; }
  std::uint64_t operator[](RefusalKind kind) const { return by_kind[static_cast<std::size_t>(kind)]; }
};

}  // namespace contactfusion
