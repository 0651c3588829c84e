#include "contactfusion/cli/data_dir.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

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

TEST(DataDirTest, AnOutputIsNeitherAnInputNorNamedTwice) {
  const std::string dir = ::testing::TempDir() + "DataDirTest.outputs/";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "in.jsonl") << "{}\n";
  std::filesystem::create_hard_link(dir + "in.jsonl", dir + "hard.jsonl");
  EXPECT_EQ(OutputThatIsTheInput(dir + "in.jsonl", {dir + "out.json", dir + "hard.jsonl"}), dir + "hard.jsonl");
  EXPECT_EQ(OutputThatIsTheInput(dir + "in.jsonl", {dir + "./in.jsonl"}), dir + "./in.jsonl");
  EXPECT_EQ(OutputThatIsTheInput("-", {dir + "in.jsonl"}), "");
  // replay --output X --record X wrote one, then failed to rename the other onto it.
  EXPECT_EQ(OutputNamedTwice({dir + "a.json", dir + "b.json"}), "");
  EXPECT_EQ(OutputNamedTwice({dir + "a.json", "", dir + "./a.json"}), dir + "./a.json");
  EXPECT_EQ(OutputNamedTwice({"-", "-"}), "") << "standard output may be named by several";
}

}  // namespace
}  // namespace contactfusion::predictor
