#include "contactfusion/fusion/rejection.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace contactfusion::fusion {
namespace {

TEST(RejectionTest, PublishedNamesAreUniqueAndParse) {
  std::set<std::string> names;
  for (RejectReason r : kAllRejectReasons) {
    const std::string name(ReasonName(r));
    EXPECT_TRUE(names.insert(name).second) << name;
    EXPECT_EQ(ParseReason(name), r);
  }
  EXPECT_EQ(names.size(), kRejectReasonCount);
  for (const char* required : {"nan", "likelihood_range", "unknown_source", "stale_stamp", "superseded", "nulled", "in_null",
                               "too_many_sources", "batch_too_large", "space_full"})
    EXPECT_EQ(names.count(required), 1u) << required;
  EXPECT_FALSE(ParseReason("bogus"));
}

TEST(RejectionTest, RuleReasonsAreNotInvalidInput) {
  EXPECT_TRUE(IsInvalidInput(RejectReason::kNan));
  EXPECT_TRUE(IsInvalidInput(RejectReason::kUnknownSource));
  EXPECT_FALSE(IsInvalidInput(RejectReason::kSuperseded));
  EXPECT_FALSE(IsInvalidInput(RejectReason::kNulled));
  EXPECT_FALSE(IsInvalidInput(RejectReason::kInNull));
  RejectionCounts c;
  c[RejectReason::kNan] = 2;
  c[RejectReason::kNulled] = 5;
  EXPECT_EQ(c.Total(), 7u);
  EXPECT_EQ(c.InvalidTotal(), 2u);
}

}  // namespace
}  // namespace contactfusion::fusion
