#pragma once
/// @file
/// Null regions: predicates over space ("inside the robot", "seen through by the depth
/// camera", a configured box) equivalent to Null entries in every voxel they contain, applied
/// to incoming and stored entries without materialising those voxels (fusion/README.md, Null).

#include <Eigen/Core>

#include <cstdint>

namespace contactfusion::fusion {

/// A region where contact is impossible or benign. Implementations must be cheap: the
/// integrator asks once per arriving merged hypothesis, and once per stored voxel at the
/// first cycle after the region is set or its version() changes.
class NullRegion {
 public:
  virtual ~NullRegion() = default;
  /// True iff the voxel centred at p_W (world frame, m) lies in the region.
  virtual bool Contains(const Eigen::Vector3d& p_W) const = 0;
  /// Changes whenever Contains may answer differently (a region that moves). Stored voxels
  /// were checked when they arrived, so they are re-checked only after a change.
  virtual std::uint64_t version() const { return 0; }
};

/// An axis-aligned box in the world frame, e.g. a permanent benign contact.
class BoxNullRegion final : public NullRegion {
 public:
  /// @pre min_W ≤ max_W component-wise (m).
  BoxNullRegion(const Eigen::Vector3d& min_W, const Eigen::Vector3d& max_W) : min_(min_W), max_(max_W) {}
  bool Contains(const Eigen::Vector3d& p_W) const override {
    return (p_W.array() >= min_.array()).all() && (p_W.array() <= max_.array()).all();
  }

 private:
  Eigen::Vector3d min_, max_;
};

}  // namespace contactfusion::fusion
