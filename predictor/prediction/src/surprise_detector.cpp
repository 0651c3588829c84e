#include "contactfusion/prediction/surprise_detector.hpp"

#include <algorithm>

namespace contactfusion::predictor {

void SurpriseDetector::Detect(Timestamp stamp, const std::vector<AttributedContact>& sensed,
                              const fusion::HypothesisBatch& predicted_support,
                              const std::vector<generators::SimulatorSupportGenerator::Penetration>& penetrations,
                              const Beliefs& beliefs, std::vector<SurpriseEvent>* events) const {
  events->clear();
  auto sigma = [&](int object) {
    return object >= 0 && static_cast<std::size_t>(object) < beliefs.sigma.size() ? beliefs.sigma[object] : 0.0;
  };
  auto flag = [](const std::vector<bool>& flags, int object) {
    return object >= 0 && static_cast<std::size_t>(object) < flags.size() && flags[object];
  };
  // How deep the robot must be inside object o's belief before its missing contact is a surprise.
  auto deeper_than = [&](int o) {
    if (flag(beliefs.absent_never_found, o)) return 0.0;
    return flag(beliefs.absent, o) ? margin_ : margin_ + 3 * sigma(o);
  };
  const double largest = beliefs.sigma.empty() ? 0.0 : *std::max_element(beliefs.sigma.begin(), beliefs.sigma.end());
  const double unexpected_radius = radius_ + 3 * largest;
  for (const AttributedContact& a : sensed) {
    if (a.object) continue;  // attributed to a mirror object within 3σ of its estimate: explained
    bool predicted = false;
    for (const auto& h : predicted_support.hypotheses)
      if ((h.p_W - a.contact.centroid_W).norm() <= unexpected_radius) {
        predicted = true;
        break;
      }
    if (!predicted)
      events->push_back({SurpriseEvent::Kind::kUnexpected, a.contact.centroid_W, a.link, a.object, stamp, a.contact.total_likelihood});
  }
  // One `missing` event per object: its deepest unexplained penetration.
  std::vector<const generators::SimulatorSupportGenerator::Penetration*> deepest;
  for (const auto& p : penetrations) {
    const int o = p.object.value();
    const double s = flag(beliefs.absent, o) ? 0.0 : sigma(o);
    if (p.depth <= deeper_than(o)) continue;
    bool sensed_here = false;
    for (const AttributedContact& a : sensed)
      if ((a.contact.centroid_W - p.p_W).norm() <= radius_ + 3 * s) {
        sensed_here = true;
        break;
      }
    if (sensed_here) continue;
    auto it = std::find_if(deepest.begin(), deepest.end(), [&](const auto* d) { return d->object == p.object; });
    if (it == deepest.end()) {
      deepest.push_back(&p);
    } else if (p.depth > (*it)->depth) {
      *it = &p;
    }
  }
  for (const auto* p : deepest) events->push_back({SurpriseEvent::Kind::kMissing, p->p_W, p->link, p->object, stamp, p->depth});
}

}  // namespace contactfusion::predictor
