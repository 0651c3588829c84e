// Every fuzz harness over its committed corpus (seeds) and regressions (each a crash a fuzz
// run found, fixed since): none may end in anything but our own errors. With the sanitizer
// builds (scripts/check.sh) this replays them under ASan/UBSan as well.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz/harnesses.hpp"

namespace contactfusion::fuzz {

// Found by argument-dependent lookup: the test names say which harness, not its bytes.
void PrintTo(const Harness& h, std::ostream* os) { *os << h.name; }

namespace {

namespace fs = std::filesystem;

std::vector<fs::path> Inputs(const std::string& target) {
  std::vector<fs::path> out;
  for (const char* kind : {"corpus", "regressions"}) {
    const fs::path dir = fs::path(CONTACTFUSION_SOURCE_DIR) / "tests" / "fuzz" / kind / target;
    if (!fs::is_directory(dir)) continue;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file() && e.path().filename() != "README.md") out.push_back(e.path());
  }
  return out;
}

class CorpusReplayTest : public ::testing::TestWithParam<Harness> {};

TEST_P(CorpusReplayTest, EveryInputEndsInOurOwnErrorsAtWorst) {
  const Harness& h = GetParam();
  const std::vector<fs::path> inputs = Inputs(h.name);
  ASSERT_GE(inputs.size(), 3u) << "tests/fuzz/corpus/" << h.name << " holds the seeds scripts/fuzz.sh starts from";
  for (const fs::path& p : inputs) {
    std::ifstream in(p, std::ios::binary);
    const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NO_THROW(h.run(bytes.data(), bytes.size())) << p;
  }
}

INSTANTIATE_TEST_SUITE_P(Fuzz, CorpusReplayTest, ::testing::ValuesIn(AllHarnesses()),
                         [](const ::testing::TestParamInfo<Harness>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace contactfusion::fuzz
