#include "contactfusion/server/cycle_messages.hpp"

#include "contactfusion/dds/entity.hpp"

namespace contactfusion::server {
namespace {

char kEmpty[] = "";
geometry_msgs_msg_dds__Point_ Point(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
geometry_msgs_msg_dds__Vector3_ Vector(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

geometry_msgs_msg_dds__PoseWithCovariance_ PoseMessage(const scene::PoseEstimate& e) {
  geometry_msgs_msg_dds__PoseWithCovariance_ m{};
  m.pose.position = Point(e.X_WO.translation());
  const Eigen::Quaterniond q(e.X_WO.linear());
  m.pose.orientation = {q.x(), q.y(), q.z(), q.w()};
  for (int k = 0; k < 36; ++k) m.covariance[k] = e.covariance(k / 6, k % 6);
  return m;
}

CycleMessages::CycleMessages(std::string frame_id) : frame_id_(std::move(frame_id)) {
  for (auto* header : {&contacts_.header, &surprises_.header, &refined_.header}) header->frame_id = dds::View(frame_id_);
}

const char* CycleMessages::SourceName(const predictor::PredictionService& service, fusion::SourceId id) {
  const std::size_t i = id.value();
  if (i >= source_names_.size()) source_names_.resize(i + 1);
  if (source_names_[i].empty()) source_names_[i] = std::string(service.SourceName(id));
  return source_names_[i].c_str();
}

void CycleMessages::Fill(const predictor::PredictionService& service, const predictor::CycleOutput& cycle) {
  const auto stamp = dds::msg::TimeFromNs(cycle.stamp.ns());
  const auto& links = service.mirror().model().links();
  const auto& objects = service.mirror().objects();
  contact_storage_.resize(cycle.contacts.size());
  if (contact_sources_.size() < cycle.contacts.size()) contact_sources_.resize(cycle.contacts.size());
  for (std::size_t i = 0; i < cycle.contacts.size(); ++i) {
    const predictor::AttributedContact& a = cycle.contacts[i];
    dds::msg::Contact& c = contact_storage_[i];
    c.id = a.id;
    c.link = a.link ? dds::View(links[static_cast<std::size_t>(a.link->value())].name) : kEmpty;
    c.point_link = Point(a.p_L);
    c.point_world = Point(a.contact.centroid_W);
    c.normal = Vector(a.n_W);
    c.has_force = a.force_W.has_value();
    c.force = Vector(a.force_W.value_or(Eigen::Vector3d::Zero()));
    c.sigma = a.contact.sigma_m;
    c.confidence = a.confidence;
    c.total_likelihood = a.contact.total_likelihood;
    c.peak_likelihood = a.contact.peak_likelihood;
    std::vector<char*>& sources = contact_sources_[i];
    sources.clear();
    for (fusion::SourceId id : a.contact.sources) sources.push_back(const_cast<char*>(SourceName(service, id)));
    dds::View(&c.sources, sources);
    c.object_name = a.object ? dds::View(objects[static_cast<std::size_t>(a.object->value())].name) : kEmpty;
  }
  contacts_.header.stamp = stamp;
  dds::View(&contacts_.contacts, contact_storage_);
  events_.resize(cycle.events.size());
  for (std::size_t i = 0; i < cycle.events.size(); ++i)
    events_[i] = {cycle.events[i].id, static_cast<std::uint8_t>(cycle.events[i].kind == predictor::ContactEvent::Kind::kMade ? 0 : 1)};
  dds::View(&contacts_.events, events_);

  surprises_.header.stamp = stamp;
  surprise_storage_.resize(cycle.surprises.size());
  for (std::size_t i = 0; i < cycle.surprises.size(); ++i) {
    const predictor::SurpriseEvent& s = cycle.surprises[i];
    surprise_storage_[i] = {static_cast<std::uint8_t>(s.kind == predictor::SurpriseEvent::Kind::kUnexpected ? 0 : 1), Point(s.p_W), s.magnitude};
  }
  dds::View(&surprises_.surprises, surprise_storage_);

  refined_.header.stamp = stamp;
  refined_storage_.resize(cycle.refined.size());
  for (std::size_t i = 0; i < cycle.refined.size(); ++i) {
    const auto& [object, estimate] = cycle.refined[i];
    refined_storage_[i].name = dds::View(objects[static_cast<std::size_t>(object.value())].name);
    refined_storage_[i].pose = PoseMessage(estimate);
  }
  dds::View(&refined_.objects, refined_storage_);
}

}  // namespace contactfusion::server
