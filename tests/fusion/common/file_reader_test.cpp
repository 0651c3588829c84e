#include "contactfusion/common/file_reader.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include "contactfusion/common/error.hpp"
#include "test_utils.hpp"

namespace contactfusion {
namespace {

TEST(FileReaderTest, ReadsAFileWhole) {
  const std::string path = test::WriteTempFile("whole.txt", std::string("a\0b", 3));
  EXPECT_EQ(ReadWholeFile(path, "the test file"), std::string("a\0b", 3));
}

TEST(FileReaderTest, DevicesFoldersAndMissingFilesAreNamed) {
  // /dev/zero as a URDF hung, growing without bound.
  EXPECT_THROWS_MESSAGE(ReadWholeFile("/dev/zero", "the URDF file"), LoadError, "/dev/zero: is a device or socket, not the URDF file");
  EXPECT_THROWS_MESSAGE(ReadWholeFile(::testing::TempDir(), "the URDF file"), LoadError, "is a folder, not the URDF file");
  EXPECT_THROWS_MESSAGE(ReadWholeFile("/nonexistent/x.urdf", "the URDF file"), LoadError, "/nonexistent/x.urdf: cannot open the URDF file");
}

TEST(FileReaderTest, ALongerFileThanTheCapIsRefused) {
  const std::string path = test::WriteTempFile("long.txt", std::string(3 << 20, 'x'));
  EXPECT_THROWS_MESSAGE(ReadWholeFile(path, "the config", std::size_t{2} << 20), LoadError, "longer than 2 MiB");
}

TEST(FileReaderTest, APipeIsReadToItsEnd) {
  const std::string fifo = ::testing::TempDir() + "FileReaderTest.fifo";
  std::filesystem::remove(fifo);
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  std::thread writer([&] { std::ofstream(fifo) << "key: 1\n"; });
  EXPECT_EQ(ReadWholeFile(fifo, "the config"), "key: 1\n");
  writer.join();
}

}  // namespace
}  // namespace contactfusion
