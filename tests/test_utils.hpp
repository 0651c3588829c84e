#pragma once
// Shared test helpers.

#include <gtest/gtest.h>

#include <regex>
#include <string>

/// Expects `statement` to throw `exception_type` whose what() matches `pattern` (ECMAScript,
/// searched anywhere in the message).
#define EXPECT_THROWS_MESSAGE(statement, exception_type, pattern)                           \
  do {                                                                                    \
    try {                                                                                 \
      statement;                                                                          \
      ADD_FAILURE() << "expected " #exception_type " matching /" << (pattern) << "/";      \
    } catch (const exception_type& e) {                                                   \
      EXPECT_TRUE(std::regex_search(std::string(e.what()), std::regex(pattern)))            \
          << "message: " << e.what() << "\n  regex: " << (pattern);                         \
    }                                                                                     \
  } while (0)

#include <cstdlib>
#include <fstream>
#include <filesystem>

namespace contactfusion::test {

/// True in a build under AddressSanitizer or ThreadSanitizer (GCC's __SANITIZE_*__ macros,
/// clang's __has_feature). Their instrumentation makes code several times slower: what a test
/// asserts about keeping up in real time (every cycle at 1 kHz under a flood) holds only
/// without them; what it asserts about correctness holds in every build.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif
#else
inline constexpr bool kSanitized = false;
#endif

/// Writes `text` to a file `name` in the temporary folder and returns its path. The name is
/// prefixed with the running test's, because CTest runs tests in parallel processes that
/// share the folder.
inline std::string WriteTempFile(const std::string& name, const std::string& text) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string prefix = info != nullptr ? std::string(info->test_suite_name()) + "." + info->name() + "." : "";
  const std::string path = ::testing::TempDir() + prefix + name;
  std::ofstream(path) << text;
  return path;
}

/// The path of a third-party robot model file under CONTACTFUSION_ROBOTS_DIR (CMake option,
/// the CMake default is a folder beside the clone), or empty when it is absent.
inline std::string FindRobotModel(const std::string& relative) {
  const std::filesystem::path path = std::filesystem::path(CONTACTFUSION_ROBOTS_DIR) / relative;
  return std::filesystem::exists(path) ? path.string() : std::string();
}

inline bool ModelsRequired() {
  const char* require = std::getenv("CONTACTFUSION_REQUIRE_MODELS");
  return require != nullptr && std::string(require) == "1";
}

}  // namespace contactfusion::test

/// Declares `var` as the path of a robot model file; where the models folder is absent the
/// test is skipped with a message, or fails under CONTACTFUSION_REQUIRE_MODELS=1.
#define CF_ROBOT_MODEL(var, relative)                                                         \
  const std::string var = ::contactfusion::test::FindRobotModel(relative);                   \
  if (var.empty()) {                                                                          \
    if (::contactfusion::test::ModelsRequired()) {                                           \
      FAIL() << "robot model " << CONTACTFUSION_ROBOTS_DIR << "/" << (relative)               \
             << " is missing and CONTACTFUSION_REQUIRE_MODELS=1";                             \
    } else {                                                                                  \
      GTEST_SKIP() << "robot model " << CONTACTFUSION_ROBOTS_DIR << "/" << (relative)         \
                   << " not found (configure with -DCONTACTFUSION_ROBOTS_DIR=...)";           \
    }                                                                                         \
  }
