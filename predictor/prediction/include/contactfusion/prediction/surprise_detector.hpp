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

/// The rules, each a disagreement beyond what the mirror claims (3σ, σ per object as the
/// caller gives it: the service takes the estimate perception sent, or the belief's when
/// larger), so a mirror right within what it claims raises nothing:
/// - `unexpected`: a sensed contact that no mirror object explains: not attributed to one
///   (ContactAttributor: within 3σ of its estimate) and no predicted Support within `radius`
///   + 3σ_b, σ_b the largest position σ of the objects' beliefs;
/// - `missing`: the mirror has a robot surface point inside object o (at its belief's mean)
///   deeper than `margin` + 3σ_o, and no sensed contact within `radius` + 3σ_o of it; for an
///   object the camera found absent where believed (SimulatorSupportGenerator::Absent), deeper
///   than `margin` alone; for one it found absent and has not found since its estimate came
///   (the belief is that estimate, the very volume the camera saw through), at any depth.
///   `margin` is how deep the hand goes before its sensors feel a contact: what a present
///   object may take to be felt, which the camera's verdict on the same volume rules out.
class SurpriseDetector {
 public:
  SurpriseDetector(double radius = 0.03, double margin = 0.005) : radius_(radius), margin_(margin) {}

  /// What the mirror believes, per object index (objects without an entry: σ = 0, present).
  struct Beliefs {
    std::vector<double> sigma;   ///< m, the belief's position σ (PositionSigma)
    std::vector<bool> absent;    ///< the camera found it absent where believed
    std::vector<bool> absent_never_found;  ///< ... and no image has found it since its estimate came
  };

  void Detect(Timestamp stamp, const std::vector<AttributedContact>& sensed, const fusion::HypothesisBatch& predicted_support,
              const std::vector<generators::SimulatorSupportGenerator::Penetration>& penetrations, const Beliefs& beliefs,
              std::vector<SurpriseEvent>* events) const;
  /// With no beliefs: every object σ = 0, present (the rules at their bare radius and margin).
  void Detect(Timestamp stamp, const std::vector<AttributedContact>& sensed, const fusion::HypothesisBatch& predicted_support,
              const std::vector<generators::SimulatorSupportGenerator::Penetration>& penetrations,
              std::vector<SurpriseEvent>* events) const {
    Detect(stamp, sensed, predicted_support, penetrations, Beliefs{}, events);
  }

  double margin() const { return margin_; }
  double radius() const { return radius_; }

 private:
  double radius_, margin_;
};

}  // namespace contactfusion::predictor
