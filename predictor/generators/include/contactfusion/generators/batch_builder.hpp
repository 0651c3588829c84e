#pragma once
/// @file
/// Turns a generator's raw hypotheses into a batch on the integrator's grid: voxelised,
/// merged per voxel (sum for single-contact generators, max otherwise), normalised after
/// merging so Eq. (2) holds over voxels, and sorted by voxel key.

#include <Eigen/Core>

#include <optional>
#include <vector>

#include "contactfusion/fusion/internal/flat_key_map.hpp"
#include "contactfusion/fusion/types.hpp"
#include "contactfusion/fusion/voxel_key.hpp"

namespace contactfusion::generators {

class BatchBuilder {
 public:
  explicit BatchBuilder(const fusion::VoxelGrid& grid) : grid_(grid) {}

  void Clear();
  /// Adds a raw hypothesis (world frame). Non-finite input or points off the grid are ignored.
  void Add(const Eigen::Vector3d& p_W, double weight, const std::optional<Eigen::Vector3d>& f_W = std::nullopt);
  bool empty() const { return cells_.empty(); }

  /// Writes the batch's hypotheses (voxel centres). Single-contact: per-voxel sums scaled so
  /// Σ p = 1 (Eq. 2). Multi-contact: per-voxel max, clamped to [0, 1]; entries with
  /// p ≤ drop are left out.
  void Build(bool single_contact, double drop, std::vector<fusion::Hypothesis>* out) const;

 private:
  struct Cell {
    fusion::VoxelKey key;
    double sum{0}, max{0};
    Eigen::Vector3d f_sum{Eigen::Vector3d::Zero()};
    double f_weight{0};
  };
  fusion::VoxelGrid grid_;
  fusion::internal::FlatKeyMap index_;
  std::vector<Cell> cells_;
  mutable std::vector<const Cell*> sorted_;  // Build's scratch
};

}  // namespace contactfusion::generators
