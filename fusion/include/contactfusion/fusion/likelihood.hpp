#pragma once
/// @file
/// Likelihood models of paper §IV, Eq. (2)–(5), as reusable functions for the generators.
/// Eq. (1), the fusion of independent sources, lives in one place only: the integrator
/// (HypothesisSpace::Likelihood over a voxel's live entries).

#include <cstddef>
#include <vector>

namespace contactfusion::fusion {

/// Eq. (2): scales `p` in place so that Σ p = 1 (single-contact generators). Returns false
/// and leaves `p` unchanged when Σ p is not positive and finite.
bool NormaliseSingleContact(std::vector<double>* p);

/// Eq. (3): a binary generator's constant likelihood; clamped into [0, 1].
double BinaryLikelihood(double weight);

/// Eq. (4) with a floor: v / max(max_value, full_scale_reference), clamped into [0, 1], so
/// one weak reading cannot saturate Eq. (1). With full_scale_reference = 0 it is the
/// paper's literal v / max(data). Returns 0 when the denominator is not positive.
double ValueLikelihood(double value, double max_value, double full_scale_reference);

/// Eq. (5): λ² / (λ² + d²); λ (m) is the distance at which p = 0.5. @pre lambda > 0.
double DistanceLikelihood(double distance, double lambda);

/// The paper's drop rule for distance hypotheses: keep only p > drop_threshold (0.01).
inline bool KeepLikelihood(double p, double drop_threshold = 0.01) { return p > drop_threshold; }

}  // namespace contactfusion::fusion
