#pragma once
/// @file
/// Error macros for load-time checks and invariants (after Drake's DRAKE_THROW_UNLESS and
/// DRAKE_DEMAND). Runtime input in the 1 kHz loop never goes through these: it is rejected
/// with a counted reason instead.

#include <sstream>
#include <stdexcept>
#include <string>

namespace contactfusion {

/// Thrown for configuration, model and file errors found at load time. The message names
/// the file, field, value and what was expected.
class LoadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace internal {

inline void AppendValues(std::ostream&) {}
template <typename T, typename... Rest>
void AppendValues(std::ostream& os, const T& first, const Rest&... rest) {
  os << first;
  AppendValues(os, rest...);
}

template <typename... Values>
[[noreturn]] void ThrowLoadError(const Values&... values) {
  std::ostringstream os;
  AppendValues(os, values...);
  throw LoadError(os.str());
}

[[noreturn]] void AbortOnDemand(const char* condition, const char* file, int line);

}  // namespace internal
}  // namespace contactfusion

/// Throws contactfusion::LoadError with the streamed values unless `cond` holds.
#define CF_THROW_UNLESS(cond, ...)                                  \
  do {                                                              \
    if (!(cond)) ::contactfusion::internal::ThrowLoadError(__VA_ARGS__); \
  } while (0)

/// Always-on invariant: aborts with the condition, file and line if it fails.
#define CF_DEMAND(cond)                                                          \
  do {                                                                           \
    if (!(cond)) ::contactfusion::internal::AbortOnDemand(#cond, __FILE__, __LINE__); \
  } while (0)

/// Debug-only invariant.
#ifdef NDEBUG
#define CF_ASSERT(cond) ((void)0)
#else
#define CF_ASSERT(cond) CF_DEMAND(cond)
#endif
