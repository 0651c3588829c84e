#include "contactfusion/server/marker_messages.hpp"

#include <algorithm>

#include "contactfusion/dds/entity.hpp"

namespace contactfusion::server {
namespace {

char kEmpty[] = "";
char kContactsNs[] = "contacts";
char kForcesNs[] = "forces";
char kVoxelsNs[] = "voxels";
constexpr int kArrow = 0, kSphere = 2, kCubeList = 6;
constexpr int kAdd = 0, kDeleteAll = 3;
constexpr double kNewtonsPerMetre = 0.02;  // arrow length per newton of force
constexpr std::size_t kMaxCubes = 20000;  // RViz stays responsive below this

}  // namespace

MarkerMessages::MarkerMessages(std::string frame_id) : frame_id_(std::move(frame_id)) {}

dds::msg::Marker MarkerMessages::Blank(const char* ns, int id, int type, Timestamp stamp) const {
  dds::msg::Marker m{};
  m.header.stamp = dds::msg::TimeFromNs(stamp.ns());
  m.header.frame_id = dds::View(frame_id_);
  m.ns = const_cast<char*>(ns);
  m.id = id;
  m.type = type;
  m.action = kAdd;
  m.pose.orientation.w = 1;
  m.color.a = 1;
  // Every string must be a valid pointer on the wire, even the unused ones.
  m.texture_resource = m.text = m.mesh_resource = kEmpty;
  m.texture.header.frame_id = m.texture.format = kEmpty;
  m.mesh_file.filename = kEmpty;
  return m;
}

void MarkerMessages::Fill(const predictor::PredictionService& service, const std::vector<predictor::AttributedContact>& contacts,
                          Timestamp stamp) {
  markers_.clear();
  points_.resize(contacts.size());
  dds::msg::Marker clear = Blank(kContactsNs, 0, kSphere, stamp);
  clear.action = kDeleteAll;
  markers_.push_back(clear);
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const predictor::AttributedContact& a = contacts[i];
    const Eigen::Vector3d& p = a.contact.centroid_W;
    dds::msg::Marker s = Blank(kContactsNs, static_cast<int>(i), kSphere, stamp);
    s.pose.position = {p.x(), p.y(), p.z()};
    const double d = 2 * std::max(a.contact.sigma_m, 0.005);
    s.scale = {d, d, d};
    // Red when confident, grey when not.
    const float c = static_cast<float>(std::clamp(a.confidence, 0.0, 1.0));
    s.color = {0.5f + 0.5f * c, 0.5f - 0.4f * c, 0.5f - 0.4f * c, 0.8f};
    markers_.push_back(s);
    if (a.force_W && a.force_W->norm() > 0) {
      dds::msg::Marker f = Blank(kForcesNs, static_cast<int>(i), kArrow, stamp);
      const Eigen::Vector3d tip = p + kNewtonsPerMetre * *a.force_W;
      points_[i] = {{p.x(), p.y(), p.z()}, {tip.x(), tip.y(), tip.z()}};
      dds::View(&f.points, points_[i]);
      f.scale = {0.003, 0.006, 0.01};  // shaft and head diameter, head length
      f.color = {1.0f, 0.8f, 0.0f, 1.0f};
      markers_.push_back(f);
    }
  }
  cubes_.clear();
  cube_colors_.clear();
  const fusion::VoxelGrid& grid = service.space().grid();
  const double t_low = service.condenser().t_low;
  service.space().ForEachVoxel([&](const fusion::Voxel& voxel) {
    const double l = voxel.Likelihood();
    if (l < t_low || cubes_.size() >= kMaxCubes) return;
    const Eigen::Vector3d c = grid.CenterOf(voxel.key);
    cubes_.push_back({c.x(), c.y(), c.z()});
    cube_colors_.push_back({static_cast<float>(l), 0.2f, static_cast<float>(1 - l), 0.5f});
  });
  dds::msg::Marker v = Blank(kVoxelsNs, 0, kCubeList, stamp);
  const double size = grid.voxel_size();
  v.scale = {size, size, size};
  dds::View(&v.points, cubes_);
  dds::View(&v.colors, cube_colors_);
  markers_.push_back(v);
  dds::View(&array_.markers, markers_);
}

}  // namespace contactfusion::server
