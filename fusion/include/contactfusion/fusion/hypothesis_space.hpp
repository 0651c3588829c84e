#pragma once
/// @file
/// The hypothesis space HS of paper §III-A: voxels of a fixed size, each holding one entry
/// per source that contributed to it. The live store is a flat hash map keyed by the
/// OctoMap key (fusion/README.md); export to OctoMap lives in space_export.hpp.

#include <Eigen/Core>

#include <optional>
#include <vector>

#include "contactfusion/common/timestamp.hpp"
#include "contactfusion/fusion/internal/flat_key_map.hpp"
#include "contactfusion/fusion/internal/small_vector.hpp"
#include "contactfusion/fusion/types.hpp"
#include "contactfusion/fusion/voxel_key.hpp"

namespace contactfusion::fusion {

/// The immutable description of a space.
struct HypothesisSpaceSpec {
  double voxel_size{0.005};  ///< edge length of a voxel (m), > 0

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("voxel_size", &voxel_size);
  }
};

/// One source's contribution to one voxel.
struct Entry {
  Timestamp stamp;           ///< stamp of the batch it came from (expiry runs from it)
  double likelihood{0};      ///< p in [0, 1], after in-batch merging
  float f_sum[3]{0, 0, 0};  ///< Σ p f over the batch's hypotheses here that carry a force (N)
  float f_weight{0};        ///< Σ p over those hypotheses; 0: no force (float: 40-byte entries)
  SourceId source;
  HypothesisType type{HypothesisType::kRegular};

  bool has_force() const { return f_weight > 0.0; }
  /// The entry's force fᵢ: likelihood-weighted mean of its hypotheses' forces (N).
  Eigen::Vector3d force() const {
    return Eigen::Vector3d(f_sum[0], f_sum[1], f_sum[2]) / static_cast<double>(f_weight);
  }
  /// Sets a single force (tests, generators that fill entries directly).
  void SetForce(const Eigen::Vector3d& f_W) {
    for (int i = 0; i < 3; ++i) f_sum[i] = static_cast<float>(f_W[i]);
    f_weight = 1.0f;
  }
};

/// A voxel: its key and its entries, at most one per source, sorted by source id. Up to
/// four entries are stored inline.
struct Voxel {
  VoxelKey key;
  internal::SmallVector<Entry, 6> entries;

  /// Evidenced iff it holds a (live) Regular entry (fusion/README.md, Eq. 1).
  bool IsEvidenced() const {
    for (const Entry& e : entries)
      if (e.type == HypothesisType::kRegular) return true;
    return false;
  }
  bool HasNull() const {
    for (const Entry& e : entries)
      if (e.type == HypothesisType::kNull) return true;
    return false;
  }
  /// The type shown for the voxel: null > regular > support.
  HypothesisType ShownType() const;
  /// Eq. (1): H = 1 − Π(1 − pᵢ) over Regular and Support entries if evidenced; else 0
  /// (Null voxels have H = 0).
  double Likelihood() const;
  /// Σ pᵢ fᵢ / Σ pᵢ over Regular entries that carry a force; nullopt when none does.
  std::optional<Eigen::Vector3d> Force() const;
  /// The entry of `source`, or nullptr.
  const Entry* EntryOf(SourceId source) const;
};

/// The live store. Mutated by the Integrator (and tests); read by condensation and export.
class HypothesisSpace {
 public:
  /// @throws LoadError if spec.voxel_size is not a positive finite number.
  explicit HypothesisSpace(const HypothesisSpaceSpec& spec);

  const HypothesisSpaceSpec& spec() const { return spec_; }
  const VoxelGrid& grid() const { return grid_; }
  /// Number of stored voxels (of any type). O(1).
  std::size_t size() const { return map_.size(); }

  /// The voxel at `key`, or nullptr. O(1). Pointers and references into the space are
  /// invalidated by any mutation (FindOrInsert, Erase, an integrator update).
  const Voxel* Find(VoxelKey key) const;
  Voxel* FindMutable(VoxelKey key);
  /// The voxel at `key`, created empty if absent. Reuses freed voxels' storage, so a
  /// steady state allocates nothing.
  Voxel& FindOrInsert(VoxelKey key);
  /// The voxel at `key` and its storage index, created empty if absent. The index stays
  /// valid for AtIndex() until the voxel is erased.
  std::pair<Voxel*, std::uint32_t> FindOrInsertIndexed(VoxelKey key);
  /// The voxel at `key` and its storage index; {nullptr, 0} if absent.
  std::pair<Voxel*, std::uint32_t> FindIndexed(VoxelKey key) {
    const std::uint32_t* index = map_.Find(key.Packed());
    if (index == nullptr) return {nullptr, 0};
    return {&pool_[*index].voxel, *index};
  }
  /// The voxel stored at `index` if it is live and has `key`, else nullptr. O(1), no hashing:
  /// the integrator remembers indices to revisit its entries cheaply.
  Voxel* AtIndex(std::uint32_t index, VoxelKey key) {
    if (index >= pool_.size()) return nullptr;
    Slot& s = pool_[index];
    return s.live && s.voxel.key == key ? &s.voxel : nullptr;
  }
  /// Removes the voxel at `key` (no-op if absent).
  void Erase(VoxelKey key);
  /// Removes every voxel.
  void Clear();

  /// Calls f(const Voxel&) for every stored voxel, in unspecified order.
  template <class F>
  void ForEachVoxel(F&& f) const {
    for (const Slot& s : pool_)
      if (s.live) f(s.voxel);
  }
  /// Keys of every stored voxel, sorted (the order of every deterministic output).
  void SortedKeys(std::vector<VoxelKey>* keys) const;

  /// The voxel as a §III-A hypothesis (centre, per-source likelihoods, force, type, H).
  ContactHypothesis Describe(const Voxel& voxel) const;

 private:
  struct Slot {
    Voxel voxel;
    bool live{false};
  };

  HypothesisSpaceSpec spec_;
  VoxelGrid grid_;
  internal::FlatKeyMap map_;       // packed key -> index into pool_
  std::vector<Slot> pool_;         // voxel storage; freed slots keep their capacity
  std::vector<std::uint32_t> free_;
};

}  // namespace contactfusion::fusion
