#pragma once
/// @file
/// Forces a controller can add up. A single-contact source such as the wrist F/T spreads one
/// measured force over every voxel it could have come from; fusion reports, per contact, the
/// likelihood-weighted mean of its entries' forces — the whole force at each contact, so
/// three contacts of one 4 N push each say 4 N. Here each force-measuring source's force is
/// instead split over the contacts in proportion to its likelihood inside them:
///
///     F_c = Σ_s (m_cs / M_s) F_s,   m_cs = Σ p over s's force-carrying entries in c's voxels,
///                                   M_s = Σ_c m_cs,  F_s = Σ p f / Σ p over those entries,
///
/// so Σ_c F_c = Σ_s F_s: the contacts explaining one wrench sum to it.

#include <vector>

#include "contactfusion/fusion/hypothesis_space.hpp"
#include "contactfusion/prediction/contact_attribution.hpp"

namespace contactfusion::predictor {

/// Reusable buffers (no allocation after warm-up).
struct ForceScratch {
  struct Source {
    fusion::SourceId id;
    double mass{0};                                       // M_s
    Eigen::Vector3d f_sum{Eigen::Vector3d::Zero()};       // Σ p f
    double f_weight{0};                                   // Σ p
  };
  std::vector<Source> sources;
  std::vector<double> share;  // m_cs, contact-major
};

/// Sets `force_W` of every contact (std::nullopt where no force-measuring source has an entry).
void ApportionForces(const fusion::HypothesisSpace& space, std::vector<AttributedContact>* contacts, ForceScratch* scratch);

}  // namespace contactfusion::predictor
