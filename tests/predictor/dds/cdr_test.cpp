// The bytes on the wire of each message, against CDR written out by hand from ROS 2's
// layouts (field order = wire order; little-endian; each primitive aligned to its size,
// counted from the end of the 4-byte encapsulation header; strings as length with the
// terminating NUL, then the bytes; sequences as a count then the elements).
#include <gtest/gtest.h>

#include <dds/ddsi/ddsi_serdata.h>

#include <atomic>
#include <cstring>
#include <string>
#include <vector>

#include "contactfusion/dds/entity.hpp"
#include "contactfusion/dds/messages.hpp"
#include "predictor/dds/dds_test_env.hpp"

namespace contactfusion::dds {
namespace {

namespace m = msg;

// CDR written by hand: each call appends one field.
class Bytes {
 public:
  Bytes() : b_{0x00, 0x01, 0x00, 0x00} {}  // CDR_LE, options 0
  Bytes& Align(std::size_t n) {
    while ((b_.size() - 4) % n) b_.push_back(0);
    return *this;
  }
  template <class T>
  Bytes& Put(T v) {
    Align(sizeof(T));
    std::uint8_t raw[sizeof(T)];
    std::memcpy(raw, &v, sizeof(T));  // the machine is little-endian, as CDR_LE
    b_.insert(b_.end(), raw, raw + sizeof(T));
    return *this;
  }
  Bytes& Str(const std::string& s) {
    Put<std::uint32_t>(static_cast<std::uint32_t>(s.size() + 1));
    b_.insert(b_.end(), s.begin(), s.end());
    b_.push_back(0);
    return *this;
  }
  Bytes& Header(std::int32_t sec, std::uint32_t nsec, const std::string& frame) { return Put(sec).Put(nsec).Str(frame); }
  std::vector<std::uint8_t> Done() {
    // Cyclone pads a sample to a multiple of 4 and says so in the options' last two bits.
    const std::size_t pad = (4 - (b_.size() % 4)) % 4;
    b_.insert(b_.end(), pad, 0);
    b_[3] = static_cast<std::uint8_t>(pad);
    return b_;
  }

 private:
  std::vector<std::uint8_t> b_;
};

// The serialized form Cyclone puts on the wire: written and taken back as CDR in-process.
template <class T>
std::vector<std::uint8_t> Serialize(const T& sample) {
  test::UseLoopbackDds();
  static Participant participant(41);
  static std::atomic<int> n{0};
  const std::string name = "cdr_test_" + std::to_string(n++);
  Writer<T> w(participant, m::Descriptor<T>(), name, kReliableQos);
  Reader<T> r(participant, m::Descriptor<T>(), name, kReliableQos);
  EXPECT_TRUE(w.Write(sample));
  ddsi_serdata* data = nullptr;
  dds_sample_info_t info;
  for (int i = 0; i < 1000 && dds_takecdr(r.get(), &data, 1, &info, DDS_ANY_STATE) != 1; ++i) dds_sleepfor(DDS_MSECS(1));
  if (!data) return {};
  std::vector<std::uint8_t> out(ddsi_serdata_size(data));
  ddsi_serdata_to_ser(data, 0, out.size(), out.data());
  ddsi_serdata_unref(data);
  return out;
}

char kFrame[] = "world";
char kEmpty[] = "";

TEST(CdrTest, TypeNamesAreRos2s) {
  EXPECT_STREQ(m::Descriptor<m::JointState>()->m_typename, "sensor_msgs::msg::dds_::JointState_");
  EXPECT_STREQ(m::Descriptor<m::WrenchStamped>()->m_typename, "geometry_msgs::msg::dds_::WrenchStamped_");
  EXPECT_STREQ(m::Descriptor<m::Image>()->m_typename, "sensor_msgs::msg::dds_::Image_");
  EXPECT_STREQ(m::Descriptor<m::PoseWithCovarianceStamped>()->m_typename, "geometry_msgs::msg::dds_::PoseWithCovarianceStamped_");
  EXPECT_STREQ(m::Descriptor<m::MarkerArray>()->m_typename, "visualization_msgs::msg::dds_::MarkerArray_");
  EXPECT_STREQ(m::Descriptor<m::DiagnosticArray>()->m_typename, "diagnostic_msgs::msg::dds_::DiagnosticArray_");
  EXPECT_STREQ(m::Descriptor<m::TriggerRequest>()->m_typename, "std_srvs::srv::dds_::Trigger_Request_");
  EXPECT_STREQ(m::Descriptor<m::TriggerResponse>()->m_typename, "std_srvs::srv::dds_::Trigger_Response_");
  EXPECT_STREQ(m::Descriptor<m::ContactArray>()->m_typename, "contactfusion_msgs::msg::dds_::ContactArray_");
  // Keyless, as ROS 2's topics.
  EXPECT_EQ(m::Descriptor<m::JointState>()->m_nkeys, 0u);
  EXPECT_EQ(m::Descriptor<m::ContactArray>()->m_nkeys, 0u);
}

TEST(CdrTest, WrenchStampedLiteralBytes) {
  m::WrenchStamped w{};
  w.header.stamp = {1, 2};
  w.header.frame_id = kEmpty;
  w.wrench.force = {1.0, 0, 0};
  const std::vector<std::uint8_t> got = Serialize(w);
  // Written out in full once: header (sec 1, nanosec 2, "" = length 1 + NUL), 3 pad bytes to
  // 8, then six doubles (1.0 = 00 .. f0 3f).
  std::vector<std::uint8_t> want = {0x00, 0x01, 0x00, 0x00,  // encapsulation: CDR little-endian
                                    1, 0, 0, 0, 2, 0, 0, 0,  // stamp
                                    1, 0, 0, 0, 0,           // frame_id "": length 1, NUL
                                    0, 0, 0,                 // to the next multiple of 8
                                    0, 0, 0, 0, 0, 0, 0xf0, 0x3f};  // force.x = 1.0
  want.insert(want.end(), 5 * 8, 0);
  EXPECT_EQ(got, want);
}

TEST(CdrTest, JointState) {
  std::vector<std::string> names{"a", "joint2"};
  std::vector<char*> name_ptrs{View(names[0]), View(names[1])};
  std::vector<double> position{0.5, -1.25};
  m::JointState j{};
  j.header.stamp = {7, 999};
  j.header.frame_id = kFrame;
  View(&j.name, name_ptrs);
  View(&j.position, position);
  const auto want = Bytes().Header(7, 999, "world").Put<std::uint32_t>(2).Str("a").Str("joint2").Put<std::uint32_t>(2)
                        .Put(0.5).Put(-1.25).Put<std::uint32_t>(0).Put<std::uint32_t>(0).Done();
  EXPECT_EQ(Serialize(j), want);
}

TEST(CdrTest, PoseWithCovarianceStamped) {
  m::PoseWithCovarianceStamped p{};
  p.header.stamp = {1, 0};
  p.header.frame_id = kFrame;
  p.pose.pose.position = {1, 2, 3};
  p.pose.pose.orientation = {0, 0, 0, 1};
  for (int i = 0; i < 36; ++i) p.pose.covariance[i] = i;
  Bytes b;
  b.Header(1, 0, "world");
  for (double v : {1.0, 2.0, 3.0, 0.0, 0.0, 0.0, 1.0}) b.Put(v);
  for (int i = 0; i < 36; ++i) b.Put(static_cast<double>(i));  // a fixed array: no count
  EXPECT_EQ(Serialize(p), b.Done());
}

TEST(CdrTest, Image) {
  std::vector<std::uint8_t> data{1, 2, 3, 4, 5, 6, 7, 8};
  char encoding[] = "16UC1";
  m::Image i{};
  i.header.stamp = {3, 4};
  i.header.frame_id = kFrame;
  i.height = 2;
  i.width = 2;
  i.encoding = encoding;
  i.is_bigendian = 0;
  i.step = 4;
  View(&i.data, data);
  Bytes b;
  b.Header(3, 4, "world").Put<std::uint32_t>(2).Put<std::uint32_t>(2).Str("16UC1").Put<std::uint8_t>(0).Put<std::uint32_t>(4)
      .Put<std::uint32_t>(8);
  for (auto v : data) b.Put(v);
  EXPECT_EQ(Serialize(i), b.Done());
}

TEST(CdrTest, TriggerRequestAndResponseCarryRmwCycloneddsPrefix) {
  m::TriggerRequest q{};
  q.client_guid = 0x0102030405060708ull;
  q.sequence_number = 42;
  EXPECT_EQ(Serialize(q), Bytes().Put<std::uint64_t>(0x0102030405060708ull).Put<std::int64_t>(42).Put<std::uint8_t>(0).Done());
  char message[] = "ok";
  m::TriggerResponse r{};
  r.client_guid = 9;
  r.sequence_number = 3;
  r.success = true;
  r.message = message;
  EXPECT_EQ(Serialize(r), Bytes().Put<std::uint64_t>(9).Put<std::int64_t>(3).Put<std::uint8_t>(1).Str("ok").Done());
}

TEST(CdrTest, ContactArray) {
  std::string ft = "ft", tactile = "tactile";
  std::vector<char*> sources{View(ft), View(tactile)};
  char link[] = "palm", object[] = "box";
  std::vector<m::Contact> contacts(1);
  m::Contact& c = contacts[0];
  c.id = 5;
  c.link = link;
  c.point_link = {0.1, 0.2, 0.3};
  c.point_world = {1, 2, 3};
  c.normal = {0, 0, 1};
  c.has_force = true;
  c.force = {4, 5, 6};
  c.sigma = 0.01;
  c.confidence = 0.9;
  c.total_likelihood = 7.5;
  c.peak_likelihood = 0.75;
  View(&c.sources, sources);
  c.object_name = object;
  std::vector<m::ContactEvent> events{{5, 0}};
  m::ContactArray a{};
  a.header.stamp = {2, 5};
  a.header.frame_id = kFrame;
  View(&a.contacts, contacts);
  View(&a.events, events);
  Bytes b;
  b.Header(2, 5, "world").Put<std::uint32_t>(1).Put<std::uint64_t>(5).Str("palm");
  for (double v : {0.1, 0.2, 0.3, 1.0, 2.0, 3.0, 0.0, 0.0, 1.0}) b.Put(v);
  b.Put<std::uint8_t>(1);
  for (double v : {4.0, 5.0, 6.0, 0.01, 0.9, 7.5, 0.75}) b.Put(v);
  b.Put<std::uint32_t>(2).Str("ft").Str("tactile").Str("box");
  b.Put<std::uint32_t>(1).Put<std::uint64_t>(5).Put<std::uint8_t>(0);
  EXPECT_EQ(Serialize(a), b.Done());
}

TEST(CdrTest, DiagnosticArray) {
  char name[] = "contactfusion: fusion", message[] = "cycling", hw[] = "contactfusion", key[] = "cycles", value[] = "10";
  std::vector<m::KeyValue> values{{key, value}};
  std::vector<m::DiagnosticStatus> status(1);
  status[0].level = 1;
  status[0].name = name;
  status[0].message = message;
  status[0].hardware_id = hw;
  View(&status[0].values, values);
  m::DiagnosticArray d{};
  d.header.stamp = {1, 1};
  d.header.frame_id = kEmpty;
  View(&d.status, status);
  const auto want = Bytes().Header(1, 1, "").Put<std::uint32_t>(1).Put<std::uint8_t>(1).Str("contactfusion: fusion").Str("cycling")
                        .Str("contactfusion").Put<std::uint32_t>(1).Str("cycles").Str("10").Done();
  EXPECT_EQ(Serialize(d), want);
}

TEST(CdrTest, MarkerArrayHumbleLayout) {
  char ns[] = "contacts";
  std::vector<geometry_msgs_msg_dds__Point_> points{{1, 2, 3}};
  std::vector<m::Marker> markers(1);
  m::Marker& k = markers[0];
  k.header.stamp = {1, 2};
  k.header.frame_id = kFrame;
  k.ns = ns;
  k.id = 3;
  k.type = 6;  // CUBE_LIST
  k.action = 0;
  k.pose.orientation.w = 1;
  k.scale = {0.005, 0.005, 0.005};
  k.color = {1.0f, 0.5f, 0.25f, 1.0f};
  k.lifetime = {0, 0};
  k.frame_locked = false;
  View(&k.points, points);
  k.texture_resource = k.text = k.mesh_resource = kEmpty;
  k.texture.header.frame_id = k.texture.format = kEmpty;
  k.mesh_file.filename = kEmpty;
  m::MarkerArray a{};
  View(&a.markers, markers);
  Bytes b;
  b.Put<std::uint32_t>(1).Header(1, 2, "world").Str("contacts").Put<std::int32_t>(3).Put<std::int32_t>(6).Put<std::int32_t>(0);
  for (double v : {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.005, 0.005, 0.005}) b.Put(v);
  for (float v : {1.0f, 0.5f, 0.25f, 1.0f}) b.Put(v);
  b.Put<std::int32_t>(0).Put<std::uint32_t>(0).Put<std::uint8_t>(0);               // lifetime, frame_locked
  b.Put<std::uint32_t>(1).Put(1.0).Put(2.0).Put(3.0);                                // points
  b.Put<std::uint32_t>(0);                                                           // colors
  b.Str("");                                                                         // texture_resource
  b.Header(0, 0, "").Str("").Put<std::uint32_t>(0);                                  // texture: header, format, data
  b.Put<std::uint32_t>(0);                                                           // uv_coordinates
  b.Str("").Str("");                                                                 // text, mesh_resource
  b.Str("").Put<std::uint32_t>(0);                                                   // mesh_file
  b.Put<std::uint8_t>(0);                                                            // mesh_use_embedded_materials
  EXPECT_EQ(Serialize(a), b.Done());
}

TEST(CdrTest, TimeFromNsSplitsSecondsAndNanoseconds) {
  EXPECT_EQ(m::TimeFromNs(1'500'000'001).sec, 1);
  EXPECT_EQ(m::TimeFromNs(1'500'000'001).nanosec, 500'000'001u);
  EXPECT_EQ(m::TimeFromNs(-1).sec, -1);  // rounds down: nanosec stays in [0, 1e9)
  EXPECT_EQ(m::TimeFromNs(-1).nanosec, 999'999'999u);
  EXPECT_EQ(m::NsFromTime(m::TimeFromNs(-123456789012)), -123456789012);
}

}  // namespace
}  // namespace contactfusion::dds
