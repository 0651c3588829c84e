#include "contactfusion/prediction/surprise_detector.hpp"

#include <algorithm>

namespace contactfusion::predictor {

void SurpriseDetector::Detect(Timestamp stamp, const std::vector<AttributedContact>& sensed,
                              const fusion::HypothesisBatch& predicted_support,
                              const std::vector<generators::SimulatorSupportGenerator::Penetration>& penetrations,
                              std::vector<SurpriseEvent>* events) const {
  events->clear();
  for (const AttributedContact& a : sensed) {
    bool predicted = false;
    for (const auto& h : predicted_support.hypotheses)
      if ((h.p_W - a.contact.centroid_W).norm() <= radius_) {
        predicted = true;
        break;
      }
    if (!predicted)
      events->push_back({SurpriseEvent::Kind::kUnexpected, a.contact.centroid_W, a.link, a.object, stamp, a.contact.total_likelihood});
  }
  // One `missing` event per object: its deepest unexplained penetration.
  std::vector<const generators::SimulatorSupportGenerator::Penetration*> deepest;
  for (const auto& p : penetrations) {
    if (p.depth <= margin_) continue;
    bool sensed_here = false;
    for (const AttributedContact& a : sensed)
      if ((a.contact.centroid_W - p.p_W).norm() <= radius_) {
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
