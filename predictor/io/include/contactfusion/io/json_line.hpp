#pragma once
/// @file
/// The one parser for a JSON Lines record (fuse records, readings): nesting capped, every
/// library exception turned into an InputError naming the line, and a stamp's int64 rule.

#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace contactfusion::predictor {

/// Deeper than this is refused while parsing: no record of ours nests more than four levels,
/// and a deeper document would cost stack when it is printed or destroyed.
inline constexpr int kMaxJsonDepth = 32;

/// Parses one line. @throws InputError "where: not valid JSON (…)" (a syntax error, a number
/// beyond double range such as 1e400) or "where: nested deeper than 32 levels".
nlohmann::json ParseJsonLine(const std::string& line, const std::string& where);

/// The value as an int64, if it is an integer that fits (2^63 and above, parsed as unsigned,
/// do not: read as int64 they would wrap to a negative stamp).
std::optional<std::int64_t> AsInt64(const nlohmann::json& value);

}  // namespace contactfusion::predictor
