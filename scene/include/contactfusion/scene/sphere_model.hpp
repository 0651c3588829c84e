#pragma once
/// @file
/// The spherical model of the robot (paper §V-D, Fig. 5): each link's collision geometry
/// decomposed into spheres whose union deviates from the true surface by at most a set
/// distance; distances from points to the robot surface, and the robot's interior as the
/// same spheres shrunk by a margin.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <limits>
#include <unordered_map>
#include <vector>

#include "contactfusion/scene/kinematics.hpp"
#include "contactfusion/scene/robot_model.hpp"

namespace contactfusion::scene {

struct SphereModelSpec {
  /// Largest distance between the true surface and the union of spheres (m).
  double max_deviation{0.005};
  /// Side of the per-link lookup grid cells (m).
  double grid_cell{0.02};
};

/// A sphere in a link frame.
struct LinkSphere {
  Eigen::Vector3d c_L{Eigen::Vector3d::Zero()};
  double radius{0.0};
};

class SphereModel {
 public:
  /// Decomposes every collision shape of `model`. Boxes, cylinders and spheres get a shell of
  /// small spheres just under the surface (radius 1.366 × max_deviation, so edges and corners
  /// stay within the bound) and an interior filled with inscribed spheres (an octree over the
  /// shape) plus medial spheres; meshes get the shell only (radius max_deviation / 2), from
  /// samples on their triangles (inner side from the winding): a mesh's deep interior is not
  /// modelled. @throws LoadError for an invalid spec.
  SphereModel(const RobotModel& model, const SphereModelSpec& spec = {});
  /// The same for a subset of links only (e.g. the hand); other links have no spheres.
  SphereModel(const RobotModel& model, const std::vector<int>& links, const SphereModelSpec& spec = {});

  const SphereModelSpec& spec() const { return spec_; }
  /// Spheres of one link, in its frame.
  const std::vector<LinkSphere>& spheres(int link) const { return links_.at(link).spheres; }
  std::size_t num_spheres() const;

  /// Moves the model to the link poses of `data`. O(links).
  void Update(const KinematicsData& data);

  /// Distance from p_W to the robot surface: positive outside, negative inside; capped at
  /// `max_distance`. Links made of primitives (boxes, cylinders, spheres) answer exactly and
  /// in closed form — the spheres' union is within max_deviation of it, and a query among
  /// thousands of spheres costs 100× more; mesh links answer from their spheres (only those
  /// within `max_distance` are examined).
  /// `link` receives the nearest link (−1 when none lies within max_distance).
  double SignedDistance(const Eigen::Vector3d& p_W, double max_distance = 0.1, int* link = nullptr) const;
  /// SignedDistance for a batch; `out` is resized.
  void SignedDistances(const std::vector<Eigen::Vector3d>& points_W, double max_distance, std::vector<double>* out) const;
  /// True iff p_W lies in the robot's interior: inside some sphere shrunk by `margin` (m);
  /// for a link of primitives, deeper than `margin` inside one of them (exact).
  bool Contains(const Eigen::Vector3d& p_W, double margin) const;

 private:
  struct Primitive {
    Geometry::Kind kind;
    Eigen::Vector3d half_extents;  // box: half sizes; cylinder: (radius, radius, half length); sphere: radius
    Eigen::Isometry3d X_SL;        // link frame → shape frame
  };
  struct LinkModel {
    std::vector<LinkSphere> spheres;
    std::vector<Primitive> primitives;  // all of the link's shapes, when none is a mesh
    Eigen::AlignedBox3d bounds_L;                           // of the union
    double max_radius{0};
    std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid;  // cell -> spheres overlapping it
    Eigen::Isometry3d X_WL{Eigen::Isometry3d::Identity()};
    Eigen::Isometry3d X_LW{Eigen::Isometry3d::Identity()};
    Eigen::AlignedBox3d bounds_W;  // world box of bounds_L at the last Update (a cheap first test)
  };
  std::uint64_t CellKey(int x, int y, int z) const;
  static double PrimitiveDistance(const LinkModel& link, const Eigen::Vector3d& p_L);
  void BuildGrid(LinkModel* link) const;
  template <class Visit>
  void VisitNear(const LinkModel& link, const Eigen::Vector3d& p_L, double reach, Visit&& visit) const;

  SphereModelSpec spec_;
  std::vector<LinkModel> links_;
};

}  // namespace contactfusion::scene
