#include "contactfusion/common/yaml_archive.hpp"

#include <gtest/gtest.h>

#include <array>

#include "contactfusion/common/yaml_file.hpp"
#include "contactfusion/common/error.hpp"
#include "test_utils.hpp"

namespace contactfusion {
namespace archive_test {

enum class Mode { kFast, kExact };
constexpr std::array<EnumName<Mode>, 2> EnumNames(Mode*) { return {{{Mode::kFast, "fast"}, {Mode::kExact, "exact"}}}; }

struct Inner {
  double gain{1.0};
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("gain", &gain);
  }
};

// One field of every kind the archive reads.
struct Everything {
  double number{0.5};
  bool flag{false};
  int count{3};
  std::string name{"a"};
  Duration ttl{std::chrono::milliseconds(10)};
  std::optional<double> maybe;
  Eigen::Vector3d point{1, 2, 3};
  std::vector<int> list{1, 2};
  std::map<std::string, Inner> named;
  Mode mode{Mode::kFast};
  Inner inner;
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("number", &number);
    a->Visit("flag", &flag);
    a->Visit("count", &count);
    a->Visit("name", &name);
    a->Visit("ttl", &ttl);
    a->Visit("maybe", &maybe);
    a->Visit("point", &point);
    a->Visit("list", &list);
    a->Visit("named", &named);
    a->Visit("mode", &mode);
    a->Visit("inner", &inner);
  }
};

}  // namespace archive_test
namespace {

using archive_test::Everything;

std::vector<std::string> Read(const std::string& yaml, Everything* e) {
  std::vector<std::string> errors;
  YamlReadArchive archive(YAML::Load(yaml), "f.yaml", "", &errors, nullptr);
  archive.Accept(e);
  return errors;
}

std::string Text(Everything e) {
  YAML::Emitter out;
  out << YamlWriteArchive::Write(e);
  return out.c_str();
}

TEST(YamlArchiveTest, ReadsEveryKindOfField) {
  Everything e;
  ASSERT_TRUE(Read("number: 2.5\nflag: true\ncount: 7\nname: b\nttl: .inf\nmaybe: 4\npoint: [4, 5, 6]\n"
                   "list: [9]\nnamed: {x: {gain: 2}}\nmode: exact\ninner: {gain: 3}\n", &e)
                  .empty());
  EXPECT_EQ(e.number, 2.5);
  EXPECT_TRUE(e.flag);
  EXPECT_EQ(e.count, 7);
  EXPECT_EQ(e.name, "b");
  EXPECT_EQ(e.ttl, Duration::max());
  EXPECT_EQ(e.maybe, 4.0);
  EXPECT_EQ(e.point, Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(e.list, std::vector<int>{9});
  EXPECT_EQ(e.named.at("x").gain, 2.0);
  EXPECT_EQ(e.mode, archive_test::Mode::kExact);
  EXPECT_EQ(e.inner.gain, 3.0);
}

TEST(YamlArchiveTest, CollectsEveryProblemWithLineAndKey) {
  Everything e;
  const auto errors = Read("number: x\nmode: slow\ninner: {gain: 1, gian: 2}\nttl: -1e12\n", &e);
  // In the order the struct visits its fields.
  ASSERT_EQ(errors.size(), 4u);
  EXPECT_EQ(errors[0], "f.yaml:1: number: got 'x', expected a number");
  EXPECT_EQ(errors[1], "f.yaml:4: ttl: got '-1e12', expected a duration in seconds (|d| < 9.2e9) or .inf");
  EXPECT_EQ(errors[2], "f.yaml:2: mode: got 'slow', expected \"fast\" or \"exact\"");
  EXPECT_EQ(errors[3], "f.yaml:3: inner.gian: unknown key (expected one of: gain)");
}

TEST(YamlArchiveTest, WriteThenReadGivesTheSameValues) {
  Everything a;
  ASSERT_TRUE(Read("number: 0.1\nflag: true\nmaybe: 0.3\nnamed: {k: {gain: 0.7}}\nmode: exact\nttl: 0.015\n", &a).empty());
  const std::string text = Text(a);
  Everything b;
  ASSERT_TRUE(Read(text, &b).empty()) << text;
  EXPECT_EQ(Text(b), text);
  EXPECT_EQ(b.number, 0.1);  // 17 digits: doubles survive exactly
  EXPECT_EQ(b.ttl, std::chrono::milliseconds(15));
  EXPECT_EQ(b.mode, archive_test::Mode::kExact);
}

TEST(YamlFileTest, AFolderGivenAsAConfigIsAnErrorNamingIt) {
  const std::string dir = ::testing::TempDir();
  EXPECT_THROWS_MESSAGE(LoadYamlFile(dir, "robot configuration"), LoadError,
                        "is a folder, not the robot configuration");  // it aborted with std::ios_failure
}

}  // namespace
}  // namespace contactfusion
