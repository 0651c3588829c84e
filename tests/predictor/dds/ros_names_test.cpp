#include <gtest/gtest.h>

#include "contactfusion/dds/ros_names.hpp"

namespace contactfusion::dds {
namespace {

TEST(RosNamesTest, RmwCycloneddsPrefixes) {
  EXPECT_EQ(TopicName("/robot/joint_states"), "rt/robot/joint_states");
  EXPECT_EQ(RequestTopicName("/robot/tare"), "rq/robot/tareRequest");
  EXPECT_EQ(ReplyTopicName("/robot/tare"), "rr/robot/tareReply");
}

TEST(RosNamesTest, ResolvesUnderTheNamespace) {
  EXPECT_EQ(ResolveName("/", "wrench"), "/wrench");
  EXPECT_EQ(ResolveName("", "wrench"), "/wrench");
  EXPECT_EQ(ResolveName("robot", "depth/image"), "/robot/depth/image");
  EXPECT_EQ(ResolveName("/a/b", "contacts"), "/a/b/contacts");
  EXPECT_EQ(ResolveName("/a", "/abs/name"), "/abs/name");
}

TEST(RosNamesTest, RefusesInvalidNamesSayingWhy) {
  EXPECT_THROW(NormalizeNamespace("/a//b"), std::invalid_argument);
  EXPECT_THROW(NormalizeNamespace("/a/"), std::invalid_argument);
  EXPECT_THROW(NormalizeNamespace("/1robot"), std::invalid_argument);
  try {
    ResolveName("/r", "bad-name");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("character '-'"), std::string::npos) << e.what();
  }
}

TEST(RosNamesTest, RemappingsRenameBeforeResolving) {
  Remappings r;
  r.Add("joint_states:=/iiwa/joint_states");
  r.Add("wrench:=ft_sensor/wrench");
  EXPECT_EQ(r.Resolve("/robot", "joint_states"), "/iiwa/joint_states");
  EXPECT_EQ(r.Resolve("/robot", "wrench"), "/robot/ft_sensor/wrench");
  EXPECT_EQ(r.Resolve("/robot", "tactile"), "/robot/tactile");
  EXPECT_THROW(r.Add("joint_states=/x"), std::invalid_argument);
  EXPECT_THROW(r.Add(":=/x"), std::invalid_argument);
  EXPECT_THROW(r.Add("a:=b c"), std::invalid_argument);
}

}  // namespace
}  // namespace contactfusion::dds
