#include "contactfusion/server/reading_publisher.hpp"

#include <cstring>

#include "contactfusion/server/cycle_messages.hpp"

namespace contactfusion::server {
namespace {
namespace msg = dds::msg;
char kEmpty[] = "";
}  // namespace

struct ReadingPublisher::Impl {
  dds::Writer<msg::JointState> joints;
  dds::Writer<msg::WrenchStamped> wrench;
  dds::Writer<msg::TactileArray> tactile;
  dds::Writer<msg::Image> depth;
  std::map<std::string, dds::Writer<msg::PoseWithCovarianceStamped>> poses;
  std::vector<std::string> pad_names;
  // Storage the messages view.
  std::vector<char*> names;
  std::vector<msg::TactilePad> pads;
  std::vector<std::uint8_t> bytes;
  std::string encoding{"32FC1"};

  Impl(const dds::Participant& p, const std::string& ns, const std::vector<scene::TactilePad>& tactile_pads,
       const std::vector<std::string>& objects, const dds::Remappings& r)
      : joints(p, msg::Descriptor<msg::JointState>(), dds::TopicName(r.Resolve(ns, "joint_states")), dds::kSensorQos),
        wrench(p, msg::Descriptor<msg::WrenchStamped>(), dds::TopicName(r.Resolve(ns, "wrench")), dds::kSensorQos),
        tactile(p, msg::Descriptor<msg::TactileArray>(), dds::TopicName(r.Resolve(ns, "tactile")), dds::kSensorQos),
        depth(p, msg::Descriptor<msg::Image>(), dds::TopicName(r.Resolve(ns, "depth/image")), dds::kSensorQos) {
    for (const auto& pad : tactile_pads) pad_names.push_back(pad.name);
    for (const std::string& o : objects)
      poses.try_emplace(o, p, msg::Descriptor<msg::PoseWithCovarianceStamped>(),
                        dds::TopicName(r.Resolve(ns, "objects/" + o + "/pose")), dds::kSensorQos);
  }
};

ReadingPublisher::ReadingPublisher(const dds::Participant& p, const std::string& ns, const std::vector<scene::TactilePad>& pads,
                                   const std::vector<std::string>& objects, const dds::Remappings& remaps)
    : impl_(std::make_unique<Impl>(p, ns, pads, objects, remaps)) {}
ReadingPublisher::~ReadingPublisher() = default;

bool ReadingPublisher::Matched() const { return impl_->joints.Matched() > 0 && impl_->wrench.Matched() > 0; }

bool ReadingPublisher::Publish(const predictor::Reading& r) {
  Impl& s = *impl_;
  msg::Header header{msg::TimeFromNs(r.stamp.ns()), kEmpty};
  switch (r.kind) {
    case predictor::Reading::Kind::kJointState: {
      msg::JointState m{};
      m.header = header;
      s.names.clear();
      for (const std::string& n : r.names()) s.names.push_back(dds::View(n));
      dds::View(&m.name, s.names);
      auto& positions = const_cast<std::vector<double>&>(r.joint_positions);
      dds::View(&m.position, positions);
      return s.joints.Write(m);
    }
    case predictor::Reading::Kind::kWrench: {
      msg::WrenchStamped m{};
      m.header = header;
      const auto& f = r.wrench.force_S;
      const auto& t = r.wrench.torque_S;
      m.wrench.force = {f.x(), f.y(), f.z()};
      m.wrench.torque = {t.x(), t.y(), t.z()};
      return s.wrench.Write(m);
    }
    case predictor::Reading::Kind::kTactile: {
      msg::TactileArray m{};
      m.header = header;
      s.pads.resize(r.tactile.pads.size());
      for (std::size_t i = 0; i < r.tactile.pads.size(); ++i) {
        s.pads[i].name = i < s.pad_names.size() ? dds::View(s.pad_names[i]) : kEmpty;
        dds::View(&s.pads[i].values, const_cast<std::vector<double>&>(r.tactile.pads[i]));
      }
      dds::View(&m.pads, s.pads);
      return s.tactile.Write(m);
    }
    case predictor::Reading::Kind::kDepth: {
      if (!r.depth) return false;
      msg::Image m{};
      m.header = header;
      m.width = static_cast<std::uint32_t>(r.depth->width);
      m.height = static_cast<std::uint32_t>(r.depth->height);
      m.encoding = dds::View(s.encoding);
      m.step = m.width * 4;
      s.bytes.resize(r.depth->depth.size() * 4);
      std::memcpy(s.bytes.data(), r.depth->depth.data(), s.bytes.size());
      dds::View(&m.data, s.bytes);
      return s.depth.Write(m);
    }
    case predictor::Reading::Kind::kObjectPose: {
      auto it = s.poses.find(r.object);
      if (it == s.poses.end()) return false;
      msg::PoseWithCovarianceStamped m{};
      m.header = header;
      m.pose = PoseMessage(r.object_pose);
      return it->second.Write(m);
    }
    default: return false;
  }
}

}  // namespace contactfusion::server
