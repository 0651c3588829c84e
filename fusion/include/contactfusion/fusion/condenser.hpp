#pragma once
/// @file
/// Contact condensation (paper §III-C): from the fused space to a short list of contacts.

#include <Eigen/Core>

#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "contactfusion/common/config_problem.hpp"
#include "contactfusion/common/enum_names.hpp"
#include "contactfusion/fusion/hypothesis_space.hpp"
#include "contactfusion/fusion/internal/flat_key_map.hpp"

namespace contactfusion::fusion {

enum class CondenseMethod : std::uint8_t {
  kThreshold = 0,  ///< one contact per evidenced voxel with H ≥ t_high, σ = 0
  kCluster = 1,    ///< threshold at t_low, Euclidean clusters, likelihood-weighted centroid
};

constexpr std::array<EnumName<CondenseMethod>, 2> EnumNames(CondenseMethod*) {
  return {{{CondenseMethod::kThreshold, "threshold"}, {CondenseMethod::kCluster, "cluster"}}};
}
inline std::string_view MethodName(CondenseMethod m) { return NameOfEnum(m); }
inline std::optional<CondenseMethod> ParseMethod(std::string_view name) { return ParseEnumName<CondenseMethod>(name); }

struct CondenserSpec {
  CondenseMethod method{CondenseMethod::kCluster};
  double t_low{0.1};   ///< cluster: voxels with H ≥ t_low take part
  double t_high{0.6};  ///< threshold: voxels with H ≥ t_high are contacts
  /// cluster: voxels are connected when their centres are at most this many voxel sizes
  /// apart; 1.5 connects faces and edges, not corners.
  double connect_distance{1.5};
  /// cluster: the centroid and σ use only the voxels with H ≥ peak_fraction × the
  /// cluster's peak (0: every voxel, the paper's centroid). A broad weak tail — e.g. range
  /// evidence over the object surface near the hand — then no longer drags the contact
  /// away from where the sources agree.
  double peak_fraction{0.0};
  /// cluster: split each cluster where its likelihood dips below peak_fraction × its peak:
  /// the voxels above form connected parts, each its own contact (the weaker voxels join
  /// the nearest part). Without it, two contacts whose evidence touches become one centroid
  /// between them. With peak_fraction 0 it changes nothing.
  bool split{false};

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("method", &method);
    a->Visit("t_low", &t_low);
    a->Visit("t_high", &t_high);
    a->Visit("connect_distance", &connect_distance);
    a->Visit("peak_fraction", &peak_fraction);
    a->Visit("split", &split);
  }
};

ConfigProblems Validate(const CondenserSpec& spec);

/// A condensed contact. Frames: world (W); units: m, N.
struct Contact {
  Eigen::Vector3d centroid_W{Eigen::Vector3d::Zero()};  ///< c = Σ H x / Σ H
  double sigma_m{0.0};           ///< √(Σ H ‖x − c‖² / Σ H)
  double peak_likelihood{0.0};   ///< max H
  double total_likelihood{0.0};  ///< Σ H
  std::size_t voxel_count{0};
  std::vector<SourceId> sources;     ///< every source with an entry in its voxels, sorted
  std::optional<Eigen::Vector3d> f_W;  ///< Σ pᵢ fᵢ / Σ pᵢ over its Regular entries with force
  std::vector<VoxelKey> voxels;      ///< its voxels, sorted
};

/// Reusable buffers of Condense (no allocation after warm-up).
struct CondenseScratch {
  struct Selected {
    VoxelKey key;
    double likelihood;
    const Voxel* voxel;
  };
  std::vector<Selected> selected;   // voxels above threshold, sorted by key
  std::vector<std::uint32_t> parent;  // union-find over `selected`
  std::vector<std::uint32_t> grid;    // dense neighbour lookup (index + 1; kept zeroed)
  internal::FlatKeyMap index;         // sparse neighbour lookup
  std::vector<int> label;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;  // neighbour pairs (split only)
  std::vector<double> peak, floor;                                // per cluster; per voxel
  std::vector<int> cluster, cluster_part;                         // split: voxel → cluster → part
  std::vector<std::uint32_t> adjacency_start, adjacency, cursor;  // split: neighbour lists
  std::vector<std::uint32_t> cluster_start, queue, ordered, members;
  struct Offset {
    int d[3];
  };
  std::vector<Offset> offsets;  // neighbour offsets for offsets_for
  std::vector<Contact> spare;   // contacts beyond this cycle's count, kept with their storage
  double offsets_for{-1.0};
};

/// Condenses `space` into `contacts` (cleared first), sorted by total likelihood (highest
/// first) then centroid, so equal input gives equal bytes. Support-only and Null voxels are
/// invisible. Cost: O(n log n) in the number of selected voxels.
/// @pre Validate(spec) is empty.
void Condense(const CondenserSpec& spec, const HypothesisSpace& space, CondenseScratch* scratch,
              std::vector<Contact>* contacts);

}  // namespace contactfusion::fusion
