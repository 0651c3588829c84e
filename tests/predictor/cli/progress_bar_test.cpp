#include "contactfusion/cli/progress_bar.hpp"

#include <gtest/gtest.h>

#include <sstream>

namespace contactfusion::predictor {
namespace {

TEST(ProgressBarTest, DrawsOnlyWhenEnabled) {
  std::ostringstream err;
  ProgressBar off(&err, false);
  EXPECT_FALSE(off.Callback());  // no callback: the runner reports nothing
  off.Finish();
  EXPECT_EQ(err.str(), "");
  ProgressBar on(&err, true);
  auto cb = on.Callback();
  ASSERT_TRUE(cb);
  cb(0.5, "seed 1");
  EXPECT_EQ(err.str().rfind("\r[###############...............] 50% seed 1", 0), 0u) << err.str();
  on.Finish();
  EXPECT_EQ(err.str().back(), '\n');
}

}  // namespace
}  // namespace contactfusion::predictor
