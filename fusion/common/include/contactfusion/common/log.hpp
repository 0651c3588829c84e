#pragma once
/// @file
/// The single logger of the library. Applications choose its level and sinks; library code
/// never prints to stderr directly. Repeated conditions are logged once through WarnOnce().

#include <spdlog/spdlog.h>

#include <string_view>

namespace contactfusion {

/// The library's logger ("contactfusion"), created on first use with a stderr sink at
/// level warn. Thread-safe.
spdlog::logger& log();

/// Logs `message` at warn level the first time `key` is seen in this process and at debug
/// level afterwards, so a condition repeating at 1 kHz does not flood the log.
void WarnOnce(std::string_view key, std::string_view message);

}  // namespace contactfusion
