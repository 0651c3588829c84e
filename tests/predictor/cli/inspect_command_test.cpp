// `contactfusion inspect` on hostile robot files: a clear error or a valid document, never an abort.
#include "contactfusion/cli/inspect_command.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>

namespace contactfusion::predictor {
namespace {

TEST(InspectCommandTest, InvalidUtf8InALinkNameIsAnErrorNamingTheLink) {
  // It aborted while writing the JSON (nlohmann's strict UTF-8 check). Names go into JSON and
  // DDS strings (UTF-8 by definition) and must match the driver's: refused where they enter.
  const std::string urdf = ::testing::TempDir() + "InspectCommandTest.bad_utf8.urdf";
  std::ofstream(urdf) << "<robot name=\"r\"><link name=\"ba\xff" "se\"/></robot>";
  InspectOptions o;
  o.robot = urdf;
  std::ostringstream out, err;
  ASSERT_EQ(RunInspect(o, out, err), 2);
  EXPECT_NE(err.str().find("link 'ba"), std::string::npos) << err.str();
  EXPECT_NE(err.str().find("not valid UTF-8"), std::string::npos) << err.str();
  EXPECT_TRUE(out.str().empty());
}

TEST(InspectCommandTest, AFolderIsAnErrorNamingIt) {
  InspectOptions o;
  o.robot = ::testing::TempDir();
  std::ostringstream out, err;
  EXPECT_EQ(RunInspect(o, out, err), 2);
  EXPECT_NE(err.str().find("is a folder"), std::string::npos) << err.str();
}

}  // namespace
}  // namespace contactfusion::predictor
