#pragma once
/// @file
/// Contact attribution and events: each condensed contact gets the robot link it lies on,
/// the point in that link's frame, the surface normal, the object it touches (the nearest
/// mirror object within 3σ of its pose estimate) and an id stable across cycles, so a
/// contact-driven controller sees contacts made and broken.

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <vector>

#include "contactfusion/common/timestamp.hpp"
#include "contactfusion/fusion/condenser.hpp"
#include "contactfusion/prediction/contact_confidence.hpp"
#include "contactfusion/scene/indices.hpp"
#include "contactfusion/scene/scene_mirror.hpp"
#include "contactfusion/scene/sphere_model.hpp"

namespace contactfusion::predictor {

struct AttributedContact {
  fusion::Contact contact;
  std::optional<scene::LinkIndex> link;          ///< the robot link it is on; none when no link is near
  Eigen::Vector3d p_L{Eigen::Vector3d::Zero()};  ///< centroid in the link frame (m)
  Eigen::Vector3d n_W{Eigen::Vector3d::UnitZ()};  ///< outward robot surface normal
  /// The robot surface point nearest the centroid (the centroid moved along n_W onto the
  /// mirror's surface): where on the robot the contact is; the centroid when no link is near.
  Eigen::Vector3d surface_W{Eigen::Vector3d::Zero()};
  std::optional<scene::ObjectIndex> object;       ///< none: no mirror object within 3σ
  std::uint64_t id{0};                            ///< stable across cycles
  /// This contact's share of the measured force (world frame, N): each force-measuring source's
  /// force split over the contacts in proportion to its likelihood in them, so the contacts
  /// that explain one wrench sum to it (force_apportioning.hpp). `contact.f_W` is the
  /// fusion's likelihood-weighted mean instead, the whole force at every contact.
  std::optional<Eigen::Vector3d> force_W;
  /// The probability that this contact is real, in [0, 1] (contact_confidence.hpp): the
  /// service's calibrated estimate from what evidences it.
  double confidence{1.0};
  /// What the confidence was computed from (for refitting the model on one's own robot).
  ContactFeatures features{};
};

struct ContactEvent {
  enum class Kind { kMade, kBroken };
  Kind kind;
  std::uint64_t id;
  Timestamp stamp;
  std::optional<scene::LinkIndex> link;
  std::optional<scene::ObjectIndex> object;
  Eigen::Vector3d p_W;
};

class ContactAttributor {
 public:
  /// `match_radius`: a contact on the same link within this of last cycle's keeps its id (m).
  ContactAttributor(const scene::SceneMirror* mirror, double match_radius = 0.02);

  void Attribute(Timestamp stamp, const std::vector<fusion::Contact>& contacts, const scene::KinematicsData& data,
                 std::vector<AttributedContact>* out, std::vector<ContactEvent>* events);

  /// Points of the robot's surface (as of the last Attribute) within about `radius` of
  /// `center_W`, `spacing` apart: a disc in the tangent plane there, each point moved along
  /// the robot's distance gradient onto its surface, the whole then moved to pass through
  /// `center_W` (a place on the robot's surface when it was touched). The touch model of
  /// scene refinement (scene::TouchPatch). Empty where no robot surface is near.
  void SurfacePatch(const Eigen::Vector3d& center_W, double radius, double spacing, std::vector<Eigen::Vector3d>* out) const;

 private:
  Eigen::Vector3d Gradient(const Eigen::Vector3d& p_W) const;  // of the robot's distance, unnormalised

  const scene::SceneMirror* mirror_;
  double match_radius_;
  scene::SphereModel spheres_;
  std::vector<AttributedContact> previous_;
  std::vector<AttributedContact> spare_, spare_previous_;  // surplus contacts, kept with their storage
  std::uint64_t next_id_{1};
  scene::MirrorSnapshot snapshot_;
  std::vector<scene::PoseEstimate> previous_objects_;  // the estimates previous_ was attributed with
  std::vector<bool> matched_;
  std::vector<double> object_sigma_;  // PositionSigma per object, this cycle
};

}  // namespace contactfusion::predictor
