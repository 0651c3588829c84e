#include "contactfusion/server/message_readings.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "contactfusion/dds/entity.hpp"

namespace contactfusion::server {
namespace {

namespace msg = dds::msg;
char kEmpty[] = "";

msg::Header HeaderAt(std::int64_t ns) { return msg::Header{msg::TimeFromNs(ns), kEmpty}; }

TEST(MessageReadingsTest, JointStateNeedsAPositionPerNameAndSharesRepeatedNames) {
  std::vector<std::string> names{"joint2", "joint4"};
  std::vector<char*> ptrs{dds::View(names[0]), dds::View(names[1])};
  std::vector<double> q{0.5, 1.5};
  msg::JointState m{};
  m.header = HeaderAt(1'000'000'123);
  dds::View(&m.name, ptrs);
  dds::View(&m.position, q);
  JointStateReader reader;
  Reading a, b;
  ASSERT_FALSE(reader.Read(m, &a));
  ASSERT_FALSE(reader.Read(m, &b));
  EXPECT_EQ(a.stamp.ns(), 1'000'000'123);
  EXPECT_EQ(a.names(), names);
  EXPECT_EQ(a.joint_positions, q);
  EXPECT_EQ(a.joint_names.get(), b.joint_names.get());  // one copy for a repeated list
  q.pop_back();
  dds::View(&m.position, q);
  const auto why = reader.Read(m, &a);
  ASSERT_TRUE(why);
  EXPECT_EQ(why->kind, RefusalKind::kWrongSize);
  EXPECT_NE(why->detail.find("2 names but 1 positions"), std::string::npos);
}

TEST(MessageReadingsTest, TactileByPadNameKeepsTheOthersLastValues) {
  std::vector<scene::TactilePad> pads(2);
  pads[0].name = "left";
  pads[0].rows = 1;
  pads[0].cols = 2;
  pads[1].name = "right";
  pads[1].rows = 1;
  pads[1].cols = 3;
  TactileReader reader(pads);
  std::string right = "right", nobody = "nobody";
  std::vector<double> values{0.1, 0.2, 0.3};
  std::vector<msg::TactilePad> in(1);
  in[0].name = dds::View(right);
  dds::View(&in[0].values, values);
  msg::TactileArray m{};
  m.header = HeaderAt(5);
  dds::View(&m.pads, in);
  Reading r;
  ASSERT_FALSE(reader.Read(m, &r));
  ASSERT_EQ(r.tactile.pads.size(), 2u);
  EXPECT_EQ(r.tactile.pads[0], (std::vector<double>{0, 0}));  // not sent yet: zero
  EXPECT_EQ(r.tactile.pads[1], values);
  in[0].name = dds::View(nobody);
  auto why = reader.Read(m, &r);
  ASSERT_TRUE(why);
  EXPECT_EQ(why->kind, RefusalKind::kUnknownName);
  in[0].name = dds::View(right);
  values.pop_back();
  dds::View(&in[0].values, values);
  why = reader.Read(m, &r);
  ASSERT_TRUE(why);
  EXPECT_EQ(why->kind, RefusalKind::kWrongSize);
  EXPECT_FALSE(TactileReader({}).Read(m, &r) == std::nullopt);  // no pads configured
}

msg::Image Image(const char* encoding, std::uint32_t w, std::uint32_t h, std::uint32_t step, std::vector<std::uint8_t>* data) {
  msg::Image m{};
  m.header = HeaderAt(7);
  m.encoding = const_cast<char*>(encoding);
  m.width = w;
  m.height = h;
  m.step = step;
  dds::View(&m.data, *data);
  return m;
}

TEST(MessageReadingsTest, DepthImagesIn16UC1MillimetresOr32FC1Metres) {
  scene::DepthCamera camera;
  camera.width = 2;
  camera.height = 1;
  std::vector<std::uint8_t> mm(4);
  const std::uint16_t a = 1500, b = 0;
  std::memcpy(mm.data(), &a, 2);
  std::memcpy(mm.data() + 2, &b, 2);
  Reading r;
  ASSERT_FALSE(ReadDepthImage(Image("16UC1", 2, 1, 4, &mm), camera, &r));
  ASSERT_TRUE(r.depth);
  EXPECT_FLOAT_EQ(r.depth->depth[0], 1.5f);
  EXPECT_EQ(r.depth->depth[1], 0.0f);
  std::vector<std::uint8_t> metres(12);  // a row step of 12 bytes for 2 pixels: padding skipped
  const float x = 0.75f, nan = std::nanf("");
  std::memcpy(metres.data(), &x, 4);
  std::memcpy(metres.data() + 4, &nan, 4);
  ASSERT_FALSE(ReadDepthImage(Image("32FC1", 2, 1, 12, &metres), camera, &r));
  EXPECT_EQ(r.depth->depth[0], 0.75f);
  EXPECT_EQ(r.depth->depth[1], 0.0f);  // NaN: no return
  auto why = ReadDepthImage(Image("rgb8", 2, 1, 6, &metres), camera, &r);
  ASSERT_TRUE(why);
  EXPECT_NE(why->detail.find("encoding 'rgb8'"), std::string::npos);
  why = ReadDepthImage(Image("32FC1", 3, 1, 12, &metres), camera, &r);
  ASSERT_TRUE(why);
  EXPECT_EQ(why->kind, RefusalKind::kWrongSize);
  why = ReadDepthImage(Image("32FC1", 2, 1, 16, &metres), camera, &r);  // 16-byte rows in 12 bytes
  ASSERT_TRUE(why);
  EXPECT_EQ(why->kind, RefusalKind::kWrongSize);
  msg::Image big = Image("32FC1", 2, 1, 8, &metres);
  big.is_bigendian = 1;
  EXPECT_TRUE(ReadDepthImage(big, camera, &r));
}

TEST(MessageReadingsTest, ObjectPoseThroughTheCodecSoItsLineReplaysExactly) {
  geometry_msgs_msg_dds__PoseWithCovariance_ pose{};
  pose.pose.position = {0.7, 0.1, 0.9};
  const double s = std::sqrt(0.5);
  pose.pose.orientation = {0, 0, s, s};
  pose.covariance[0] = pose.covariance[7] = pose.covariance[14] = 4e-4;
  Reading r;
  std::string line;
  ASSERT_FALSE(ReadObjectPose("box", HeaderAt(9), pose, &r, &line));
  EXPECT_EQ(r.kind, Reading::Kind::kObjectPose);
  EXPECT_EQ(r.object, "box");
  EXPECT_DOUBLE_EQ(r.object_pose.X_WO.translation().x(), 0.7);
  EXPECT_NEAR(r.object_pose.X_WO.linear()(1, 0), 1.0, 1e-12);  // 90° about z
  EXPECT_EQ(r.object_pose.covariance(1, 1), 4e-4);
  const auto again = predictor::ParseReading(line, "test", ".");
  ASSERT_TRUE(again);
  EXPECT_TRUE(again->object_pose.X_WO.matrix() == r.object_pose.X_WO.matrix());  // bit for bit
  pose.pose.orientation = {0, 0, 0, 2};
  auto why = ReadObjectPose("box", HeaderAt(9), pose, &r, &line);
  ASSERT_TRUE(why);
  EXPECT_NE(why->detail.find("unit quaternion"), std::string::npos);
  pose.pose.orientation = {0, 0, 0, 1};
  pose.covariance[3] = std::nan("");
  why = ReadObjectPose("box", HeaderAt(9), pose, &r, &line);
  ASSERT_TRUE(why);
  EXPECT_EQ(why->kind, RefusalKind::kNotFinite);
  // A name that is not UTF-8 (fuzzing the server's messages): refused, not a json exception
  // out of the server's loop.
  pose.covariance[3] = 0;
  why = ReadObjectPose("b\x86x", HeaderAt(9), pose, &r, &line);
  ASSERT_TRUE(why);
  EXPECT_NE(why->detail.find("not UTF-8"), std::string::npos);
}

// The recorder's line of a reading whose name is not UTF-8 (a plug request's source) is
// written, not thrown: the recorder must never stop the server.
TEST(MessageReadingsTest, AReadingWithANameNotUtf8IsStillFormatted) {
  Reading r;
  r.kind = Reading::Kind::kPlug;
  r.source = "ft\xff";
  r.settings_text = "{}";
  std::string line;
  ASSERT_NO_THROW(line = predictor::FormatReading(r, ""));
  EXPECT_NE(line.find("\"plug\""), std::string::npos);
}

}  // namespace
}  // namespace contactfusion::server
