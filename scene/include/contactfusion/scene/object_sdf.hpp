#pragma once
/// @file
/// A signed distance field of an object, sampled once on a grid in the object frame and
/// interpolated trilinearly: the predictor's fast path (microseconds per robot sample instead
/// of FCL mesh–mesh queries) and the refiner's residual with its gradient.

#include <Eigen/Core>

#include <vector>

#include "contactfusion/scene/geometry.hpp"

namespace contactfusion::scene {

class ObjectSdf {
 public:
  /// Samples the shapes (object frame) on a grid of `resolution` (m) over their bounds
  /// grown by `margin` (m). Inside is negative: inside any shape — a primitive exactly, a mesh
  /// when rays from the point cross its triangles (every one counted, so two parts sharing a
  /// face count two) an odd number of times along three of five directions. The magnitude is
  /// the distance to the union's surface: a mesh's triangles with the union on both sides (a
  /// face two parts share, a cap buried in another part) are left out of it. Cost: one FCL
  /// distance and three to five ray casts per grid point, and three (a clean mesh) to forty per triangle.
  ObjectSdf(const std::vector<PlacedGeometry>& shapes, double resolution = 0.005, double margin = 0.03);

  /// Signed distance at p_O (object frame, m); outside the grid, the distance to the grid box
  /// plus the value at its nearest point (a lower bound). `gradient` (optional) receives ∇d.
  double Distance(const Eigen::Vector3d& p_O, Eigen::Vector3d* gradient = nullptr) const;

  double resolution() const { return h_; }
  /// A bound on |Distance(p) − Distance(q)| / |p − q| over all space (about √3 + 1 for a true
  /// distance field): a point that far from another changes its distance by at most that.
  double lipschitz() const { return lipschitz_; }

 private:
  double At(int x, int y, int z) const { return values_[static_cast<std::size_t>((x * n_.y() + y) * n_.z() + z)]; }
  Eigen::Vector3d origin_;
  Eigen::Vector3i n_;
  double h_;
  double lipschitz_{0};
  std::vector<float> values_;
};

}  // namespace contactfusion::scene
