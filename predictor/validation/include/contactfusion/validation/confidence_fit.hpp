#pragma once
/// @file
/// Fitting the contacts' confidence model (contact_confidence.hpp) on simulated touches: a
/// logistic regression of "this contact matched a ground-truth region" on its features,
/// by Newton's method on standardised features with a small ridge penalty (so a feature that
/// never varies, e.g. tactile when no pad was touched, gets weight 0 instead of diverging).

#include <utility>
#include <vector>

#include "contactfusion/prediction/contact_confidence.hpp"

namespace contactfusion::predictor {

struct ConfidenceSample {
  ContactFeatures features{};
  bool real{false};  ///< matched a ground-truth region
};

/// The maximum-a-posteriori model for `samples` (ridge `l2` on the standardised weights).
/// min_confidence and fitted_on are left at their defaults. @throws LoadError when there are
/// no samples, or all are of one class (nothing to learn from).
ConfidenceConfig FitConfidence(const std::vector<ConfidenceSample>& samples, double l2 = 1.0);

}  // namespace contactfusion::predictor
