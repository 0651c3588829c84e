#pragma once
/// @file
/// Voxel keys on OctoMap's discretisation, so OctoMap's ray and key tools apply to them.
/// OctoMap's float types stay behind this seam.

// OcTreeKey.h uses uint16_t, size_t and std::vector without including their headers
// (OctoMap 1.9.7): include them first.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include <octomap/OcTreeKey.h>

#include <Eigen/Core>

namespace contactfusion::fusion {

/// A voxel address: OctoMap's 16-bit-per-axis key at the finest depth, packable to 48 bits.
struct VoxelKey {
  std::uint16_t k[3]{0, 0, 0};

  constexpr std::uint64_t Packed() const {
    return (std::uint64_t{k[0]} << 32) | (std::uint64_t{k[1]} << 16) | std::uint64_t{k[2]};
  }
  static constexpr VoxelKey FromPacked(std::uint64_t v) {
    VoxelKey key;
    key.k[0] = static_cast<std::uint16_t>(v >> 32);
    key.k[1] = static_cast<std::uint16_t>(v >> 16);
    key.k[2] = static_cast<std::uint16_t>(v);
    return key;
  }
  octomap::OcTreeKey ToOcTreeKey() const { return octomap::OcTreeKey(k[0], k[1], k[2]); }
  static VoxelKey FromOcTreeKey(const octomap::OcTreeKey& o) {
    VoxelKey key;
    key.k[0] = o[0];
    key.k[1] = o[1];
    key.k[2] = o[2];
    return key;
  }

  /// Order used for every sorted output: by x, then y, then z key.
  friend constexpr bool operator<(const VoxelKey& a, const VoxelKey& b) { return a.Packed() < b.Packed(); }
  friend constexpr bool operator==(const VoxelKey& a, const VoxelKey& b) { return a.Packed() == b.Packed(); }
  friend constexpr bool operator!=(const VoxelKey& a, const VoxelKey& b) { return !(a == b); }
};

/// The grid: voxel size and the conversions, bit-identical to octomap::OcTree of the same
/// resolution at tree depth 16 (tests compare them).
class VoxelGrid {
 public:
  /// @pre voxel_size > 0 (m).
  explicit VoxelGrid(double voxel_size)
      : resolution_(voxel_size), resolution_factor_(1.0 / voxel_size) {}

  double voxel_size() const { return resolution_; }

  /// The key of the voxel containing p_W; std::nullopt when p_W is not finite or lies
  /// outside the ±32768-voxel range of the tree (OctoMap's coordToKeyChecked).
  std::optional<VoxelKey> KeyOf(const Eigen::Vector3d& p_W) const {
    VoxelKey key;
    for (int i = 0; i < 3; ++i) {
      const double scaled = std::floor(resolution_factor_ * p_W[i]);
      // The comparison is false for NaN, so NaN is rejected too.
      if (!(scaled >= -kMaxVal && scaled < kMaxVal)) return std::nullopt;
      key.k[i] = static_cast<std::uint16_t>(static_cast<int>(scaled) + kMaxVal);
    }
    return key;
  }

  /// Centre of the voxel, world frame (m), as OcTree::keyToCoord computes it in double.
  Eigen::Vector3d CenterOf(const VoxelKey& key) const {
    return {Coord(key.k[0]), Coord(key.k[1]), Coord(key.k[2])};
  }

 private:
  static constexpr int kMaxVal = 32768;
  double Coord(std::uint16_t k) const { return (double(int(k) - kMaxVal) + 0.5) * resolution_; }

  double resolution_;
  double resolution_factor_;
};

}  // namespace contactfusion::fusion
