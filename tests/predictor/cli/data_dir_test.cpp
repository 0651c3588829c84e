#include "contactfusion/cli/data_dir.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "contactfusion/common/error.hpp"
#include "test_utils.hpp"

namespace contactfusion::predictor {
namespace {

namespace fs = std::filesystem;

// The test binary sits in build/tests; its ../share/contactfusion is the build tree's data,
// laid out as an install's.
TEST(DataDirTest, FindsTheDataBesideTheBinary) {
  unsetenv("CONTACTFUSION_DATA_DIR");
  const fs::path dir = DataDir();
  EXPECT_EQ(dir.filename(), "contactfusion");
  EXPECT_EQ(dir.parent_path().filename(), "share");
  EXPECT_TRUE(fs::exists(DataFile("config/service.yaml")));
  EXPECT_TRUE(fs::exists(DataFile("meshes/box.stl")));
}

TEST(DataDirTest, TheEnvironmentOverridesAndIsChecked) {
  const fs::path data = fs::path(::testing::TempDir()) / "DataDirTest_data";
  fs::create_directories(data / "config");
  setenv("CONTACTFUSION_DATA_DIR", data.c_str(), 1);
  EXPECT_EQ(DataFile("config/x.yaml"), (data / "config/x.yaml").string());
  setenv("CONTACTFUSION_DATA_DIR", "/nonexistent/contactfusion", 1);
  EXPECT_THROWS_MESSAGE(DataDir(), LoadError, "CONTACTFUSION_DATA_DIR=/nonexistent/contactfusion: expected a folder holding config/");
  unsetenv("CONTACTFUSION_DATA_DIR");
}

}  // namespace
}  // namespace contactfusion::predictor
