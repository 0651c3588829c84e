// The PNG writer and the 16-bit reader: a round trip, and hostile files refused before they
// cost memory.
#include "contactfusion/scene/png_writer.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "contactfusion/common/error.hpp"
#include "test_utils.hpp"

namespace contactfusion::scene {
namespace {

TEST(PngWriterTest, Gray16RoundTrips) {
  const std::string path = ::testing::TempDir() + "PngWriterTest.round.png";
  WritePngGray16(path, 3, 2, {0, 1, 1000, 65535, 7, 40000});
  int w = 0, h = 0;
  EXPECT_EQ(ReadPngGray16(path, &w, &h), (std::vector<std::uint16_t>{0, 1, 1000, 65535, 7, 40000}));
  EXPECT_EQ(w, 3);
  EXPECT_EQ(h, 2);
}

TEST(PngWriterTest, AHeaderClaimingABillionRowsIsRefusedBeforeAllocating) {
  // 68 bytes found by fuzz_png claiming 1 x 973,078,529 pixels: ~2.9 GB allocated, then the
  // data found short. Now refused from the header.
  int w = 0, h = 0;
  EXPECT_THROWS_MESSAGE(ReadPngGray16(CONTACTFUSION_SOURCE_DIR "/tests/fuzz/regressions/png/oom_billion_rows.png", &w, &h),
                        LoadError, "PNG of 1 x 973078529 pixels; at most 4096 a side is read");
}

TEST(PngWriterTest, AShortHeaderChunkIsRefused) {
  // IHDR of length 0 at the end of the file: its fields would be read beyond the chunk.
  const std::string bytes = std::string("\x89PNG\r\n\x1a\n", 8) + std::string("\0\0\0\0IHDR\0\0\0\0", 12) + std::string(12, '\0');
  const std::string path = test::WriteTempFile("short_ihdr.png", bytes);
  int w = 0, h = 0;
  EXPECT_THROWS_MESSAGE(ReadPngGray16(path, &w, &h), LoadError, "IHDR chunk of 0 bytes");
}

}  // namespace
}  // namespace contactfusion::scene
