#include "contactfusion/io/json_line.hpp"

#include <limits>

#include "contactfusion/io/fuse_records.hpp"

namespace contactfusion::predictor {

nlohmann::json ParseJsonLine(const std::string& line, const std::string& where) {
  // The callback sees every value's depth as it is parsed; returning false there would only
  // drop the value, so the parse is stopped by an exception and reported after it.
  struct TooDeep {};
  const auto guard = [](int depth, nlohmann::json::parse_event_t, nlohmann::json&) {
    if (depth > kMaxJsonDepth) throw TooDeep{};
    return true;
  };
  try {
    return nlohmann::json::parse(line, guard);
  } catch (const TooDeep&) {
  } catch (const nlohmann::json::exception& e) {
    throw InputError(where + ": not valid JSON (" + e.what() + ")");
  }
  throw InputError(where + ": nested deeper than " + std::to_string(kMaxJsonDepth) + " levels (no record needs more)");
}

std::optional<std::int64_t> AsInt64(const nlohmann::json& value) {
  if (value.is_number_unsigned()) {
    const auto v = value.get<std::uint64_t>();
    if (v > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) return std::nullopt;
    return static_cast<std::int64_t>(v);
  }
  if (value.is_number_integer()) return value.get<std::int64_t>();
  return std::nullopt;
}

}  // namespace contactfusion::predictor
