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
