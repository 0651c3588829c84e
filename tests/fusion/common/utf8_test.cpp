#include "contactfusion/common/utf8.hpp"

#include <gtest/gtest.h>

namespace contactfusion {
namespace {

TEST(Utf8Test, AcceptsWellFormedText) {
  EXPECT_TRUE(IsValidUtf8(""));
  EXPECT_TRUE(IsValidUtf8("panda_link8"));
  EXPECT_TRUE(IsValidUtf8("Gelenk_\xc3\xbc"));             // ü
  EXPECT_TRUE(IsValidUtf8("\xe2\x82\xac"));                // €
  EXPECT_TRUE(IsValidUtf8("\xf0\x9f\xa4\x96"));            // U+1F916
}

TEST(Utf8Test, RefusesMalformedText) {
  EXPECT_FALSE(IsValidUtf8("ba\xff" "se"));                // never in UTF-8
  EXPECT_FALSE(IsValidUtf8("\xc3"));                       // cut off
  EXPECT_FALSE(IsValidUtf8("\xe2\x82"));                   // cut off
  EXPECT_FALSE(IsValidUtf8("\xc0\xaf"));                   // overlong '/'
  EXPECT_FALSE(IsValidUtf8("\xed\xa0\x80"));               // a surrogate
  EXPECT_FALSE(IsValidUtf8("\xf4\x90\x80\x80"));           // beyond U+10FFFF
  EXPECT_FALSE(IsValidUtf8("a\x80z"));                     // a lone continuation byte
}

}  // namespace
}  // namespace contactfusion
