#include "contactfusion/prediction/contact_attribution.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "contactfusion/common/keep_storage.hpp"

namespace contactfusion::predictor {

ContactAttributor::ContactAttributor(const scene::SceneMirror* mirror, double match_radius)
    : mirror_(mirror), match_radius_(match_radius), spheres_(mirror->model()) {}

void ContactAttributor::Attribute(Timestamp stamp, const std::vector<fusion::Contact>& contacts, const scene::KinematicsData& data,
                                  std::vector<AttributedContact>* out, std::vector<ContactEvent>* events) {
  events->clear();
  common::ResizeKeepingStorage(out, contacts.size(), &spare_);  // overwritten in place, storage reused
  spheres_.Update(data);
  mirror_->Snapshot(&snapshot_);
  const scene::MirrorSnapshot& snapshot = snapshot_;
  bool estimates_unchanged = previous_objects_.size() == snapshot.objects.size();
  for (std::size_t o = 0; estimates_unchanged && o < snapshot.objects.size(); ++o)
    estimates_unchanged = snapshot.objects[o].X_WO.matrix() == previous_objects_[o].X_WO.matrix() &&
                          snapshot.objects[o].covariance == previous_objects_[o].covariance;
  object_sigma_.resize(snapshot.objects.size());  // once per cycle, not per contact
  for (std::size_t o = 0; o < snapshot.objects.size(); ++o) object_sigma_[o] = scene::PositionSigma(snapshot.objects[o]);
  std::vector<bool>& matched = matched_;
  matched.assign(previous_.size(), false);
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    const fusion::Contact& c = contacts[k];
    AttributedContact& a = (*out)[k];
    a.contact = c;
    a.link.reset();
    a.p_L.setZero();
    a.n_W = Eigen::Vector3d::UnitZ();
    a.surface_W = c.centroid_W;
    a.object.reset();
    int nearest_link = -1;
    const double distance = spheres_.SignedDistance(c.centroid_W, 0.1, &nearest_link);
    if (nearest_link >= 0) {
      a.link = scene::LinkIndex(nearest_link);
      a.p_L = data.X_WL[static_cast<std::size_t>(nearest_link)].inverse() * c.centroid_W;
      // The outward normal: the gradient of the robot's distance field at the contact.
      const Eigen::Vector3d g = Gradient(c.centroid_W);
      if (g.norm() > 0) {
        a.n_W = g.normalized();
        a.surface_W = c.centroid_W - distance * a.n_W;
      }
    }
    // The object: nearest mirror object whose surface is within 3σ of its position estimate.
    // A contact that has not moved (0.5 mm) since last cycle, with the same estimates, keeps
    // its object: the exact distances cost microseconds per object, every cycle.
    const AttributedContact* same = nullptr;
    if (estimates_unchanged)
      for (const AttributedContact& p : previous_)
        if ((p.contact.centroid_W - c.centroid_W).squaredNorm() < 0.0005 * 0.0005) same = &p;
    if (same != nullptr) a.object = same->object;
    double best = std::numeric_limits<double>::infinity();
    for (int o = 0; same == nullptr && o < static_cast<int>(mirror_->objects().size()); ++o) {
      if (mirror_->objects()[o].environment) continue;
      const double within = 3 * object_sigma_[static_cast<std::size_t>(o)] + c.sigma_m + 0.01;  // 1 cm: the grid and the contact's own spread
      const double d = mirror_->collision().DistanceToObject(c.centroid_W, o, within);
      if (d <= within && d < best) {
        best = d;
        a.object = scene::ObjectIndex(o);
      }
    }
    // Identity: the nearest unmatched contact of last cycle on the same link.
    double nearest = match_radius_;
    int match = -1;
    for (std::size_t i = 0; i < previous_.size(); ++i) {
      if (matched[i] || previous_[i].link != a.link) continue;
      const double d = (previous_[i].contact.centroid_W - c.centroid_W).norm();
      if (d < nearest) {
        nearest = d;
        match = static_cast<int>(i);
      }
    }
    if (match >= 0) {
      matched[static_cast<std::size_t>(match)] = true;
      a.id = previous_[static_cast<std::size_t>(match)].id;
    } else {
      a.id = next_id_++;
      events->push_back({ContactEvent::Kind::kMade, a.id, stamp, a.link, a.object, c.centroid_W});
    }
  }
  for (std::size_t i = 0; i < previous_.size(); ++i)
    if (!matched[i])
      events->push_back({ContactEvent::Kind::kBroken, previous_[i].id, stamp, previous_[i].link, previous_[i].object,
                         previous_[i].contact.centroid_W});
  common::ResizeKeepingStorage(&previous_, out->size(), &spare_previous_);
  std::copy(out->begin(), out->end(), previous_.begin());  // element-wise: their storage is reused
  previous_objects_ = snapshot.objects;
}

Eigen::Vector3d ContactAttributor::Gradient(const Eigen::Vector3d& p_W) const {
  const double h = 0.002;
  Eigen::Vector3d g;
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d[i] = h;
    g[i] = spheres_.SignedDistance(p_W + d, 0.1) - spheres_.SignedDistance(p_W - d, 0.1);
  }
  return g;
}

// The disc's points go onto the surface by three Newton steps along the distance gradient;
// the patch is then moved by the place's own offset from that surface, so that it passes
// through the place: the place was on the robot's surface when touched, and the robot may
// have moved off since (a touch's episode ends a few cycles into the retreat).
void ContactAttributor::SurfacePatch(const Eigen::Vector3d& center_W, double radius, double spacing,
                                     std::vector<Eigen::Vector3d>* out) const {
  out->clear();
  const auto onto_surface = [&](Eigen::Vector3d q) {
    for (int it = 0; it < 3; ++it) {
      const Eigen::Vector3d gq = Gradient(q);
      if (!(gq.norm() > 0)) break;
      q -= spheres_.SignedDistance(q, 0.1) * gq.normalized();
    }
    return q;
  };
  const Eigen::Vector3d g = Gradient(center_W);
  if (!(g.norm() > 0) || !(spacing > 0) || !center_W.allFinite()) return;
  const Eigen::Vector3d on = onto_surface(center_W);
  if (std::abs(spheres_.SignedDistance(on, 0.1)) >= 0.001) return;
  const Eigen::Vector3d shift = center_W - on;
  const Eigen::Vector3d n = g.normalized();
  const Eigen::Vector3d t1 = n.unitOrthogonal(), t2 = n.cross(t1);
  const int k = static_cast<int>(radius / spacing);
  for (int i = -k; i <= k; ++i)
    for (int j = -k; j <= k; ++j) {
      if (i * i + j * j > k * k) continue;
      const Eigen::Vector3d q = onto_surface(on + spacing * (i * t1 + j * t2));
      if (std::abs(spheres_.SignedDistance(q, 0.1)) < 0.001) out->push_back(q + shift);
    }
}

}  // namespace contactfusion::predictor
