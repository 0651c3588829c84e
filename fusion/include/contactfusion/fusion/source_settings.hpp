#pragma once
/// @file
/// Per-source settings (fusion/README.md "Sources").

#include <array>
#include <optional>
#include <string_view>

#include "contactfusion/common/timestamp.hpp"
#include "contactfusion/fusion/types.hpp"

namespace contactfusion::fusion {

/// What a new batch does to the source's earlier entries.
enum class Retention : std::uint8_t {
  kReplace = 0,     ///< a new batch first removes the source's previous entries (default)
  kAccumulate = 1,  ///< the paper's literal variant: entries stay until their ttl
};

constexpr std::array<EnumName<Retention>, 2> EnumNames(Retention*) {
  return {{{Retention::kReplace, "replace"}, {Retention::kAccumulate, "accumulate"}}};
}
inline std::string_view RetentionName(Retention r) { return NameOfEnum(r); }
inline std::optional<Retention> ParseRetention(std::string_view name) { return ParseEnumName<Retention>(name); }

/// Settings of one source. Durations are stored in ns; Duration::max() is infinite.
struct SourceSettings {
  /// Fixed type; unset means "taken from the first batch" (until then the source gates).
  std::optional<HypothesisType> type;
  /// Lifetime of an entry: it expires when now − stamp ≥ ttl.
  Duration ttl{std::chrono::milliseconds(100)};
  /// The source goes inactive when now − last stamp ≥ silence_timeout.
  Duration silence_timeout{std::chrono::milliseconds(50)};
  /// Whether cycles wait for this source; unset: Regular gates, Support and Null do not.
  std::optional<bool> gating;
  Retention retention{Retention::kReplace};
  /// Single-contact sources (Eq. 2) merge in-batch hypotheses by sum, others by max.
  bool single_contact{false};

  /// The gating in force for a source whose type is `known_type` (unset: not yet known).
  bool Gates(std::optional<HypothesisType> known_type) const {
    if (gating) return *gating;
    return !known_type || *known_type == HypothesisType::kRegular;
  }

  /// Visits the fields in declaration order (the YAML archive reads them in this order).
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("type", &type);
    a->Visit("ttl", &ttl);
    a->Visit("silence_timeout", &silence_timeout);
    a->Visit("gating", &gating);
    a->Visit("retention", &retention);
    a->Visit("single_contact", &single_contact);
  }
};

}  // namespace contactfusion::fusion
