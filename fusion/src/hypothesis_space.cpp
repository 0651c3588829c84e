#include "contactfusion/fusion/hypothesis_space.hpp"

#include <algorithm>
#include <cmath>

#include "contactfusion/common/error.hpp"

namespace contactfusion::fusion {

HypothesisType Voxel::ShownType() const {
  if (HasNull()) return HypothesisType::kNull;
  if (IsEvidenced()) return HypothesisType::kRegular;
  return HypothesisType::kSupport;
}

double Voxel::Likelihood() const {
  bool evidenced = false;
  double none = 1.0;  // Π (1 − pᵢ): the probability that no source saw a contact here
  for (const Entry& e : entries) {
    if (e.type == HypothesisType::kNull) return 0.0;
    if (e.type == HypothesisType::kRegular) evidenced = true;
    none *= 1.0 - e.likelihood;
  }
  return evidenced ? 1.0 - none : 0.0;
}

std::optional<Eigen::Vector3d> Voxel::Force() const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double weight = 0.0;
  for (const Entry& e : entries) {
    if (e.type != HypothesisType::kRegular || !e.has_force()) continue;
    sum += e.likelihood * e.force();
    weight += e.likelihood;
  }
  if (weight <= 0.0) return std::nullopt;
  return Eigen::Vector3d(sum / weight);
}

const Entry* Voxel::EntryOf(SourceId source) const {
  for (const Entry& e : entries)
    if (e.source == source) return &e;
  return nullptr;
}

HypothesisSpace::HypothesisSpace(const HypothesisSpaceSpec& spec)
    : spec_(spec), grid_(spec.voxel_size > 0 ? spec.voxel_size : 1.0) {
  CF_THROW_UNLESS(std::isfinite(spec.voxel_size) && spec.voxel_size > 0,
                  "HypothesisSpace: voxel_size: got ", spec.voxel_size, ", expected a number > 0 (m)");
}

const Voxel* HypothesisSpace::Find(VoxelKey key) const {
  const std::uint32_t* index = map_.Find(key.Packed());
  return index != nullptr ? &pool_[*index].voxel : nullptr;
}

Voxel* HypothesisSpace::FindMutable(VoxelKey key) {
  std::uint32_t* index = map_.Find(key.Packed());
  return index != nullptr ? &pool_[*index].voxel : nullptr;
}

Voxel& HypothesisSpace::FindOrInsert(VoxelKey key) { return *FindOrInsertIndexed(key).first; }

std::pair<Voxel*, std::uint32_t> HypothesisSpace::FindOrInsertIndexed(VoxelKey key) {
  const std::uint32_t candidate =
      free_.empty() ? static_cast<std::uint32_t>(pool_.size()) : free_.back();
  auto [index, inserted] = map_.Insert(key.Packed(), candidate);
  if (!inserted) return {&pool_[*index].voxel, *index};
  if (free_.empty()) {
    pool_.emplace_back();
  } else {
    free_.pop_back();
  }
  Slot& slot = pool_[candidate];
  slot.live = true;
  slot.voxel.key = key;
  slot.voxel.entries.clear();  // keeps capacity from an earlier life
  return {&slot.voxel, candidate};
}

void HypothesisSpace::Erase(VoxelKey key) {
  const std::uint32_t* index = map_.Find(key.Packed());
  if (index == nullptr) return;
  const std::uint32_t i = *index;
  map_.Erase(key.Packed());
  pool_[i].live = false;
  pool_[i].voxel.entries.clear();
  free_.push_back(i);
}

void HypothesisSpace::Clear() {
  map_.Clear();
  free_.clear();
  for (std::uint32_t i = 0; i < pool_.size(); ++i) {
    pool_[i].live = false;
    pool_[i].voxel.entries.clear();
    free_.push_back(i);
  }
}

void HypothesisSpace::SortedKeys(std::vector<VoxelKey>* keys) const {
  keys->clear();
  keys->reserve(map_.size());
  map_.ForEach([&](std::uint64_t packed, std::uint32_t) { keys->push_back(VoxelKey::FromPacked(packed)); });
  std::sort(keys->begin(), keys->end());
}

ContactHypothesis HypothesisSpace::Describe(const Voxel& voxel) const {
  ContactHypothesis h;
  h.p_W = grid_.CenterOf(voxel.key);
  h.stamp = Timestamp::Min();
  for (const Entry& e : voxel.entries) {
    h.likelihoods.push_back({e.source, e.likelihood, e.stamp});
    h.stamp = std::max(h.stamp, e.stamp);
  }
  h.f_W = voxel.Force();
  h.type = voxel.ShownType();
  h.fused_likelihood = voxel.Likelihood();
  return h;
}

}  // namespace contactfusion::fusion
