#include "contactfusion/io/fuse_records.hpp"

#include <gtest/gtest.h>

#include "test_utils.hpp"

namespace contactfusion::predictor {
namespace {

TEST(FuseRecordsTest, ParsesBatchWithOptionalForce) {
  const auto r = ParseFuseRecord(
      R"({"source": "ft", "type": "regular", "stamp_ns": 1000000, "hypotheses": [{"p": [1, 2, 3.5], "l": 0.3, "force": [0, 0, -4]}, {"p": [0, 0, 0], "l": 1}]})",
      "f:1");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->kind, FuseRecord::Kind::kBatch);
  EXPECT_EQ(r->source, "ft");
  EXPECT_EQ(r->stamp, Timestamp(1000000));
  ASSERT_EQ(r->hypotheses.size(), 2u);
  EXPECT_EQ(r->hypotheses[0].p_W, Eigen::Vector3d(1, 2, 3.5));
  ASSERT_TRUE(r->hypotheses[0].f_W);
  EXPECT_EQ(r->hypotheses[0].f_W->z(), -4);
  EXPECT_FALSE(r->hypotheses[1].f_W);
}

TEST(FuseRecordsTest, StampsAreExactInt64) {
  const auto r = ParseFuseRecord(R"({"event": "tick", "stamp_ns": 9223372036854775807})", "f:1");
  EXPECT_EQ(r->stamp.ns(), 9223372036854775807LL);
  const auto n = ParseFuseRecord(R"({"event": "tick", "stamp_ns": -5})", "f:1");
  EXPECT_EQ(n->stamp.ns(), -5);
  EXPECT_THROWS_MESSAGE(ParseFuseRecord(R"({"event": "tick", "stamp_ns": 9223372036854775808})", "f:1"), InputError,
                        "f:1: stamp_ns: got 9223372036854775808, expected an integer that fits in int64");
  EXPECT_THROWS_MESSAGE(ParseFuseRecord(R"({"event": "tick", "stamp_ns": 1.5})", "f:1"), InputError,
                        "f:1: stamp_ns: got 1.5, expected an integer");
  EXPECT_THROWS_MESSAGE(ParseFuseRecord(R"({"event": "tick", "stamp_ns": 1e6})", "f:1"), InputError,
                        "stamp_ns: got 1000000.0, expected an integer");
}

TEST(FuseRecordsTest, ParsesEvents) {
  auto plug = ParseFuseRecord(R"({"event": "plug", "source": "cam", "stamp_ns": 5, "settings": {"ttl": 0.1}})", "f:2");
  EXPECT_EQ(plug->kind, FuseRecord::Kind::kPlug);
  ASSERT_TRUE(plug->settings_json);
  EXPECT_EQ(*plug->settings_json, R"({"ttl":0.1})");
  auto unplug = ParseFuseRecord(R"({"event": "unplug", "source": "cam", "stamp_ns": 6})", "f:3");
  EXPECT_EQ(unplug->kind, FuseRecord::Kind::kUnplug);
  EXPECT_FALSE(ParseFuseRecord("   ", "f:4"));  // blank lines are skipped
}

struct BadCase {
  const char* line;
  const char* message;
};

TEST(FuseRecordsTest, MalformedRecordsNameLineFieldAndExpectation) {
  const BadCase cases[] = {
      {"not json", "f:7: not valid JSON"},
      {"[1, 2]", "f:7: \\(record\\): got \\[1,2\\], expected a JSON object"},
      {R"({"type": "regular", "stamp_ns": 1, "hypotheses": []})", "f:7: source: missing \\(expected a string\\)"},
      {R"({"source": 3, "type": "regular", "stamp_ns": 1, "hypotheses": []})", "f:7: source: got 3, expected a string"},
      {R"({"source": "a", "type": "maybe", "stamp_ns": 1, "hypotheses": []})", "f:7: type: got \"maybe\", expected \"regular\", \"support\" or \"null\""},
      {R"({"source": "a", "type": "regular", "hypotheses": []})", "f:7: stamp_ns: missing \\(expected an integer, nanoseconds\\)"},
      {R"({"source": "a", "type": "regular", "stamp_ns": "1", "hypotheses": []})", "f:7: stamp_ns: got \"1\", expected an integer"},
      {R"({"source": "a", "type": "regular", "stamp_ns": 1})", "f:7: hypotheses: missing"},
      {R"({"source": "a", "type": "regular", "stamp_ns": 1, "hypotheses": {}})", "f:7: hypotheses: got \\{\\}, expected an array"},
      {R"({"source": "a", "type": "regular", "stamp_ns": 1, "hypotheses": [{"p": [1, 2], "l": 0.5}]})", "f:7: hypotheses\\[0\\]\\.p: got \\[1,2\\], expected an array of three numbers"},
      {R"({"source": "a", "type": "regular", "stamp_ns": 1, "hypotheses": [{"p": [1, 2, "x"], "l": 0.5}]})", "hypotheses\\[0\\]\\.p: got \\[1,2,\"x\"\\], expected an array of three numbers"},
      {R"({"source": "a", "type": "regular", "stamp_ns": 1, "hypotheses": [{"l": 0.5}]})", "hypotheses\\[0\\]\\.p: missing"},
      {R"({"source": "a", "type": "regular", "stamp_ns": 1, "hypotheses": [{"p": [1, 2, 3], "l": "high"}]})", "hypotheses\\[0\\]\\.l: got \"high\", expected a number"},
      {R"({"source": "a", "type": "regular", "stamp_ns": 1, "hypotheses": [{"p": [1, 2, 3], "l": 1, "force": 3}]})", "hypotheses\\[0\\]\\.force: got 3, expected an array of three numbers"},
      {R"({"source": "a", "type": "regular", "stamp_ns": 1, "hypotheses": [{"p": [1, 2, 3], "l": 1, "w": 3}]})", "hypotheses\\[0\\]\\.w: unknown field"},
      {R"({"source": "a", "type": "regular", "stamp_ns": 1, "hypotheses": [], "extra": 1})", "f:7: extra: unknown field"},
      {R"({"event": "explode", "stamp_ns": 1})", "f:7: event: got \"explode\", expected \"plug\", \"unplug\" or \"tick\""},
      {R"({"event": "plug", "stamp_ns": 1})", "f:7: source: missing"},
      {R"({"event": "plug", "source": "x", "stamp_ns": 1, "settings": 4})", "f:7: settings: got 4, expected an object"},
      {R"({"event": "tick"})", "f:7: stamp_ns: missing"},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.line);
    EXPECT_THROWS_MESSAGE(ParseFuseRecord(c.line, "f:7"), InputError, c.message);
  }
}

TEST(FuseRecordsTest, ANumberBeyondDoubleRangeIsAnErrorNotACrash) {
  EXPECT_THROWS_MESSAGE(ParseFuseRecord(R"({"event": "tick", "stamp_ns": 1e400})", "f:7"), InputError,
                        "f:7: not valid JSON .*number overflow");
}

TEST(FuseRecordsTest, DeepNestingIsAnErrorNotAStackOverflow) {
  // 100,000 balanced levels crashed while the error message printed the value.
  const std::string deep = std::string(R"({"event": "tick", "stamp_ns": )") + std::string(100000, '[') + std::string(100000, ']') + "}";
  EXPECT_THROWS_MESSAGE(ParseFuseRecord(deep, "f:2"), InputError, "f:2: nested deeper than 32 levels");
  EXPECT_THROWS_MESSAGE(ParseFuseRecord(std::string(100000, '['), "f:3"), InputError, "f:3: nested deeper than 32");
}

TEST(FuseRecordsTest, FormatBatchRecordParsesBack) {
  fusion::HypothesisBatch b;
  b.stamp = Timestamp(123456789);
  b.type = fusion::HypothesisType::kSupport;
  b.hypotheses.push_back({Eigen::Vector3d(0.1, 0.2, 0.30000000000000004), 0.3, Eigen::Vector3d(1, 2, 3)});
  const std::string line = FormatBatchRecord("sim", b);
  const auto r = ParseFuseRecord(line, "f:1");
  EXPECT_EQ(r->source, "sim");
  EXPECT_EQ(r->type, fusion::HypothesisType::kSupport);
  EXPECT_EQ(r->stamp, b.stamp);
  EXPECT_EQ(r->hypotheses[0].p_W, b.hypotheses[0].p_W);  // round-trip exact
  EXPECT_EQ(*r->hypotheses[0].f_W, *b.hypotheses[0].f_W);
}

}  // namespace
}  // namespace contactfusion::predictor
