#include "contactfusion/fusion/types.hpp"

#include "contactfusion/fusion/source_settings.hpp"

namespace contactfusion::fusion {

std::string_view TypeName(HypothesisType type) {
  switch (type) {
    case HypothesisType::kRegular: return "regular";
    case HypothesisType::kSupport: return "support";
    case HypothesisType::kNull: return "null";
  }
  return "?";
}

std::optional<HypothesisType> ParseType(std::string_view name) {
  if (name == "regular") return HypothesisType::kRegular;
  if (name == "support") return HypothesisType::kSupport;
  if (name == "null") return HypothesisType::kNull;
  return std::nullopt;
}

std::string_view RetentionName(Retention r) {
  return r == Retention::kReplace ? "replace" : "accumulate";
}

std::optional<Retention> ParseRetention(std::string_view name) {
  if (name == "replace") return Retention::kReplace;
  if (name == "accumulate") return Retention::kAccumulate;
  return std::nullopt;
}

}  // namespace contactfusion::fusion
