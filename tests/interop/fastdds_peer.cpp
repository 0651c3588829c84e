// A third process on another vendor's DDS: Fast DDS (eProsima), with types fastddsgen
// generated from the same IDL. It publishes a JointState until the server's diagnostics say
// it was accepted, then writes every ContactArray it receives as JSON Lines (the format of
// `contactfusion simrobot --output`), until SIGINT or SIGTERM.
//
// fastdds_peer DOMAIN NAMESPACE OUTPUT JOINT=POSITION...
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "contactfusion_msgs.h"
#include "contactfusion_msgsPubSubTypes.h"
#include "ros2_common.h"
#include "ros2_commonPubSubTypes.h"

namespace {

using namespace eprosima::fastdds::dds;
namespace cf = contactfusion_msgs::msg::dds_;
using Json = nlohmann::ordered_json;

std::atomic<bool> g_stop{false};
extern "C" void OnSignal(int) { g_stop = true; }

template <class V>
Json Vec(const V& v) { return Json::array({v.x(), v.y(), v.z()}); }

// A received cycle exactly as simrobot writes one.
Json CycleJson(const cf::ContactArray_& m) {
  Json cycle;
  cycle["stamp_ns"] = static_cast<std::int64_t>(m.header().stamp().sec()) * 1000000000 + m.header().stamp().nanosec();
  Json contacts = Json::array();
  for (const cf::Contact_& c : m.contacts()) {
    Json o;
    o["id"] = c.id();
    o["link"] = c.link().empty() ? Json(nullptr) : Json(c.link());
    o["object"] = c.object_name().empty() ? Json(nullptr) : Json(c.object_name());
    o["centroid"] = Vec(c.point_world());
    o["point_in_link"] = Vec(c.point_link());
    o["normal"] = Vec(c.normal());
    o["sigma_m"] = c.sigma();
    o["peak_likelihood"] = c.peak_likelihood();
    o["total_likelihood"] = c.total_likelihood();
    o["confidence"] = c.confidence();
    o["force"] = c.has_force() ? Vec(c.force()) : Json(nullptr);
    o["sources"] = c.sources();
    contacts.push_back(std::move(o));
  }
  cycle["contacts"] = std::move(contacts);
  Json events = Json::array();
  for (const auto& e : m.events()) events.push_back({{"kind", e.kind() == 0 ? "made" : "broken"}, {"id", e.id()}});
  cycle["events"] = std::move(events);
  return cycle;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 5) {
    std::cerr << "usage: fastdds_peer DOMAIN NAMESPACE OUTPUT JOINT=POSITION...\n";
    return 2;
  }
  const int domain = std::stoi(argv[1]);
  const std::string ns = argv[2];
  std::ofstream output(argv[3], std::ios::trunc);
  std::vector<std::string> joints;
  std::vector<double> positions;
  for (int i = 4; i < argc; ++i) {
    const std::string a = argv[i];
    joints.push_back(a.substr(0, a.find('=')));
    positions.push_back(std::stod(a.substr(a.find('=') + 1)));
  }
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);

  // Loopback only, discovery by unicast to 127.0.0.1, as the Cyclone side is configured.
  DomainParticipantQos pqos;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.push_back("127.0.0.1");
  pqos.transport().user_transports.push_back(udp);
  pqos.transport().use_builtin_transports = false;
  eprosima::fastrtps::rtps::Locator_t peer;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(peer, 127, 0, 0, 1);
  pqos.wire_protocol().builtin.initialPeersList.push_back(peer);
  pqos.wire_protocol().builtin.discovery_config.leaseDuration = eprosima::fastrtps::Duration_t(10, 0);
  DomainParticipant* p = DomainParticipantFactory::get_instance()->create_participant(domain, pqos);
  if (!p) {
    std::cerr << "fastdds_peer: cannot create a participant on domain " << domain << "\n";
    return 1;
  }
  TypeSupport contact_type(new cf::ContactArray_PubSubType());
  TypeSupport diagnostic_type(new diagnostic_msgs::msg::dds_::DiagnosticArray_PubSubType());
  TypeSupport joint_type(new sensor_msgs::msg::dds_::JointState_PubSubType());
  contact_type.register_type(p);
  diagnostic_type.register_type(p);
  joint_type.register_type(p);
  Topic* contacts_topic = p->create_topic("rt" + ns + "/contacts", contact_type.get_type_name(), TOPIC_QOS_DEFAULT);
  Topic* diagnostics_topic = p->create_topic("rt" + ns + "/diagnostics", diagnostic_type.get_type_name(), TOPIC_QOS_DEFAULT);
  Topic* joints_topic = p->create_topic("rt" + ns + "/joint_states", joint_type.get_type_name(), TOPIC_QOS_DEFAULT);
  Subscriber* sub = p->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
  Publisher* pub = p->create_publisher(PUBLISHER_QOS_DEFAULT);
  DataReaderQos rq = DATAREADER_QOS_DEFAULT;  // ROS 2's default profile: reliable, keep last 10...
  rq.reliability().kind = RELIABLE_RELIABILITY_QOS;
  rq.history().kind = KEEP_ALL_HISTORY_QOS;     // ... but kept whole here: nothing may be missed
  DataReader* contacts = sub->create_datareader(contacts_topic, rq);
  DataReader* diagnostics = sub->create_datareader(diagnostics_topic, rq);
  DataWriterQos wq = DATAWRITER_QOS_DEFAULT;  // ROS 2's sensor profile
  wq.reliability().kind = BEST_EFFORT_RELIABILITY_QOS;
  wq.history().kind = KEEP_LAST_HISTORY_QOS;
  wq.history().depth = 5;
  DataWriter* joints_writer = pub->create_datawriter(joints_topic, wq);
  if (!contacts || !diagnostics || !joints_writer) {
    std::cerr << "fastdds_peer: cannot create the endpoints\n";
    return 1;
  }

  bool accepted = false;
  std::uint64_t cycles = 0, diagnostic_messages = 0, joint_states_sent = 0;
  std::int64_t stamp_ns = 100'000'000;  // 0.1 s: before the simulated robot's first stamp
  auto next_joint = std::chrono::steady_clock::now();
  while (!g_stop) {
    if (!accepted && std::chrono::steady_clock::now() >= next_joint) {
      sensor_msgs::msg::dds_::JointState_ j;
      j.header().stamp().sec(static_cast<std::int32_t>(stamp_ns / 1000000000));
      j.header().stamp().nanosec(static_cast<std::uint32_t>(stamp_ns % 1000000000));
      j.name(joints);
      j.position(positions);
      joints_writer->write(&j);
      ++joint_states_sent;
      stamp_ns += 1'000'000;
      next_joint += std::chrono::milliseconds(50);
    }
    diagnostic_msgs::msg::dds_::DiagnosticArray_ d;
    SampleInfo info;
    while (diagnostics->take_next_sample(&d, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      ++diagnostic_messages;
      for (const auto& s : d.status()) {
        if (s.name() != "contactfusion: input joint_states") continue;
        std::string received, refused;
        for (const auto& kv : s.values()) {
          if (kv.key() == "received") received = kv.value();
          if (kv.key() == "refused") refused = kv.value();
        }
        if (!accepted && !received.empty() && received != "0" && refused == "0") {
          accepted = true;
          std::cout << "fastdds_peer: joint state accepted (server received " << received << ", refused " << refused << ")" << std::endl;
        }
      }
    }
    cf::ContactArray_ c;
    while (contacts->take_next_sample(&c, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      ++cycles;
      output << CycleJson(c).dump() << '\n';
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  output.close();
  std::cout << "fastdds_peer: " << joint_states_sent << " joint states sent, " << diagnostic_messages << " diagnostics and "
            << cycles << " contact arrays received" << std::endl;
  p->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(p);
  return accepted && cycles > 0 && diagnostic_messages > 0 && output.good() ? 0 : 1;
}
