// The one writer of output files: atomic, through symbolic links, "-" and devices in place.
#include "contactfusion/common/output_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace contactfusion {
namespace {

namespace fs = std::filesystem;

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void WriteText(const std::string& path, const std::string& text) {
  WriteAtomically(path, ".txt", [&](const std::string& tmp) { std::ofstream(tmp) << text; });
}

TEST(OutputFileTest, DashIsStandardOutputWrittenInPlace) {
  const OutputTarget t = ResolveOutput("-");
  EXPECT_EQ(t.path, "/dev/stdout");
  EXPECT_TRUE(t.direct);
  EXPECT_TRUE(ResolveOutput("/dev/null").direct) << "a device is written, never renamed over";
}

TEST(OutputFileTest, AFailedWriteLeavesThePreviousFileAndNoTemporary) {
  const std::string dir = ::testing::TempDir() + "OutputFileTest.fail/";
  fs::create_directories(dir);
  WriteText(dir + "out.txt", "old");
  EXPECT_THROW(WriteAtomically(dir + "out.txt", ".txt",
                               [](const std::string& tmp) {
                                 std::ofstream(tmp) << "half";
                                 throw LoadError("the run failed");
                               }),
               LoadError);
  EXPECT_EQ(Read(dir + "out.txt"), "old");
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(files, 1) << "the temporary file is removed";
}

TEST(OutputFileTest, ASymbolicLinkIsWrittenThroughAndStaysALink) {
  const std::string dir = ::testing::TempDir() + "OutputFileTest.link/";
  fs::remove_all(dir);
  fs::create_directories(dir);
  WriteText(dir + "target.txt", "old");
  fs::create_symlink("target.txt", dir + "link.txt");
  WriteText(dir + "link.txt", "new");
  EXPECT_TRUE(fs::is_symlink(dir + "link.txt"));
  EXPECT_EQ(Read(dir + "target.txt"), "new");
}

TEST(OutputFileTest, PendingFilesAppearOnlyOnCommit) {
  const std::string dir = ::testing::TempDir() + "OutputFileTest.pending/";
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    PendingFiles pending;
    std::ofstream(pending.Add(dir + "a.txt")) << "a";
    EXPECT_FALSE(fs::exists(dir + "a.txt"));
  }  // not committed: removed
  EXPECT_TRUE(fs::is_empty(dir));
  PendingFiles pending;
  std::ofstream(pending.Add(dir + "a.txt")) << "a";
  EXPECT_FALSE(pending.Commit().has_value());
  EXPECT_EQ(Read(dir + "a.txt"), "a");
}

}  // namespace
}  // namespace contactfusion
