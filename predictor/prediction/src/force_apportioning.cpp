#include "contactfusion/prediction/force_apportioning.hpp"

#include <algorithm>

namespace contactfusion::predictor {

void ApportionForces(const fusion::HypothesisSpace& space, std::vector<AttributedContact>* contacts, ForceScratch* scratch) {
  auto& sources = scratch->sources;
  sources.clear();
  auto index_of = [&](fusion::SourceId id) -> std::size_t {
    for (std::size_t i = 0; i < sources.size(); ++i)
      if (sources[i].id == id) return i;
    sources.push_back({id, 0, Eigen::Vector3d::Zero(), 0});
    return sources.size() - 1;
  };
  // First the sources (their count fixes the share table's width), then the shares.
  for (const AttributedContact& a : *contacts)
    for (const fusion::VoxelKey& key : a.contact.voxels)
      if (const fusion::Voxel* v = space.Find(key))
        for (const fusion::Entry& e : v->entries)
          if (e.type == fusion::HypothesisType::kRegular && e.has_force()) index_of(e.source);
  const std::size_t n = sources.size();
  scratch->share.assign(contacts->size() * n, 0.0);
  for (std::size_t c = 0; c < contacts->size(); ++c)
    for (const fusion::VoxelKey& key : (*contacts)[c].contact.voxels)
      if (const fusion::Voxel* v = space.Find(key))
        for (const fusion::Entry& e : v->entries) {
          if (e.type != fusion::HypothesisType::kRegular || !e.has_force()) continue;
          const std::size_t s = index_of(e.source);
          scratch->share[c * n + s] += e.likelihood;
          sources[s].mass += e.likelihood;
          sources[s].f_sum += Eigen::Vector3d(e.f_sum[0], e.f_sum[1], e.f_sum[2]).cast<double>();
          sources[s].f_weight += e.f_weight;
        }
  for (std::size_t c = 0; c < contacts->size(); ++c) {
    AttributedContact& a = (*contacts)[c];
    a.force_W.reset();
    for (std::size_t s = 0; s < n; ++s) {
      const double m = scratch->share[c * n + s];
      if (m <= 0 || sources[s].mass <= 0 || sources[s].f_weight <= 0) continue;
      const Eigen::Vector3d F_s = sources[s].f_sum / sources[s].f_weight;
      a.force_W = a.force_W.value_or(Eigen::Vector3d::Zero()) + (m / sources[s].mass) * F_s;
    }
  }
}

}  // namespace contactfusion::predictor
