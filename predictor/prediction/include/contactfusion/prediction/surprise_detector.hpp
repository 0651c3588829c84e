#pragma once
/// @file
/// Surprise detection (paper §VII): prediction against sensing. A sensed contact that the
/// simulator did not predict is *unexpected*; a contact the simulator predicts (the mirror's
/// robot moved into an object) that nothing senses is *missing*.

#include <Eigen/Core>

#include <vector>

#include "contactfusion/common/timestamp.hpp"
#include "contactfusion/fusion/types.hpp"
#include "contactfusion/generators/simulator_support_generator.hpp"
#include "contactfusion/prediction/contact_attribution.hpp"

namespace contactfusion::predictor {

struct SurpriseEvent {
  enum class Kind { kUnexpected, kMissing };
  Kind kind;
  Eigen::Vector3d p_W;
  std::optional<scene::LinkIndex> link;
  std::optional<scene::ObjectIndex> object;  ///< none when unknown
  Timestamp stamp;
  double magnitude;  ///< unexpected: total likelihood of the contact; missing: penetration depth (m)
};

/// `unexpected`: a sensed contact with no predicted Support within `radius`; `missing`: the
/// mirror has the robot surface moved past an object by more than `margin` with no sensed
/// contact within `radius`.
class SurpriseDetector {
 public:
  SurpriseDetector(double radius = 0.03, double margin = 0.01) : radius_(radius), margin_(margin) {}

  void Detect(Timestamp stamp, const std::vector<AttributedContact>& sensed, const fusion::HypothesisBatch& predicted_support,
              const std::vector<generators::SimulatorSupportGenerator::Penetration>& penetrations, std::vector<SurpriseEvent>* events) const;

  double margin() const { return margin_; }

 private:
  double radius_, margin_;
};

}  // namespace contactfusion::predictor
