#include "contactfusion/prediction/touch_episodes.hpp"

#include <algorithm>

namespace contactfusion::predictor {

bool TouchEpisodes::Felt(const AttributedContact& a) const {
  const auto& sources = a.contact.sources;  // sorted
  return std::any_of(touch_sources_.begin(), touch_sources_.end(),
                     [&](fusion::SourceId id) { return std::binary_search(sources.begin(), sources.end(), id); });
}

bool TouchEpisodes::Observe(const std::vector<AttributedContact>& contacts, double distinct,
                            const std::function<bool(int, const Eigen::Vector3d&)>& accept) {
  double strongest = 0.0;
  for (const AttributedContact& a : contacts)
    if (Felt(a)) strongest = std::max(strongest, a.contact.total_likelihood);
  if (strongest > 0.0) {
    ++episode_cycles_;
    for (const AttributedContact& a : contacts) {
      if (!a.object || !Felt(a) || a.contact.total_likelihood < 0.5 * strongest) continue;
      auto it = std::find_if(episode_.begin(), episode_.end(), [&](const EpisodeContact& e) { return e.id == a.id; });
      if (it == episode_.end()) {
        episode_.push_back({a.id, a.object->value(), Eigen::Vector3d::Zero(), 0});
        it = episode_.end() - 1;
      }
      it->sum += a.surface_W;
      ++it->cycles;
    }
    return false;
  }
  if (episode_cycles_ == 0) return false;
  bool added = false;
  for (const EpisodeContact& e : episode_) {
    if (2 * e.cycles < episode_cycles_) continue;  // a passing contact, not a place touched
    const Eigen::Vector3d point = e.sum / e.cycles;
    if (accept && !accept(e.object, point)) continue;
    auto& points = places_[e.object];
    if (std::all_of(points.begin(), points.end(), [&](const Eigen::Vector3d& p) { return (p - point).norm() > distinct; })) {
      points.push_back(point);
      added = true;
    }
  }
  episode_.clear();
  episode_cycles_ = 0;
  return added;
}

}  // namespace contactfusion::predictor
