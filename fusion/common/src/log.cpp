#include "contactfusion/common/log.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

#include <mutex>
#include <set>
#include <string>

namespace contactfusion {

spdlog::logger& log() {
  static std::shared_ptr<spdlog::logger> logger = [] {
    auto existing = spdlog::get("contactfusion");
    if (existing) return existing;
    auto created = spdlog::stderr_color_mt("contactfusion");
    created->set_level(spdlog::level::warn);
    return created;
  }();
  return *logger;
}

void WarnOnce(std::string_view key, std::string_view message) {
  static std::mutex mutex;
  static std::set<std::string, std::less<>> seen;
  bool first = false;
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (seen.find(key) == seen.end()) {
      seen.emplace(key);
      first = true;
    }
  }
  if (first) {
    log().warn("{} (further occurrences are logged at debug level)", message);
  } else {
    log().debug("{}", message);
  }
}

}  // namespace contactfusion
