#pragma once
/// @file
/// The validation's per-touch and per-row metrics (predictor/validation/README.md "Metrics"):
/// contacts matched one to one with the ground-truth regions, the strongest contact as a
/// controller sees it, and the calibration of the contacts' confidence. Pure functions of the
/// positions and confidences, so results.json's figures can be recomputed from the file.

#include <Eigen/Core>

#include <utility>
#include <vector>

#include "contactfusion/validation/results.hpp"

namespace contactfusion::predictor {

/// One touch's matching at its measuring cycle.
struct TouchMatch {
  std::vector<std::pair<int, int>> pairs;  ///< [region, contact], sorted by region
  double distance_sum_m{0};                ///< over the pairs
  std::vector<bool> contact_matched;       ///< per contact
  int strongest{-1};                       ///< the contact with the highest total likelihood; -1 if none
  double strongest_distance_m{0};          ///< from it to the nearest region (∞ when no region)
};

/// Matches `contacts` with `regions` one to one: of the assignments whose pairs are all
/// closer than `max_distance`, the one with the most pairs and, among those, the least summed
/// distance (ties: the first found, regions in order, contacts in order). Exhaustive over the
/// regions (a touch has a handful), each contact at most once. Cost: O(contactsʳ) for r
/// regions, pruned by `max_distance`.
TouchMatch MatchContacts(const std::vector<Eigen::Vector3d>& regions, const std::vector<ReportedContact>& contacts,
                         double max_distance);

/// Fills `result`'s matching, strongest contact, detection, ε and σ from its `contacts`.
void ScoreTouch(const std::vector<Eigen::Vector3d>& regions, double max_distance, TouchRowResult* result);

/// A touch as a row saw it: its ground-truth region count and the row's result.
struct TouchOutcome {
  int regions{0};
  const TouchRowResult* result{nullptr};
};

/// The row's figures over its touches (dropped ones left out by the caller): detected, ε
/// (mean and sd over detected touches), σ, recall, precision (1 when no contact was
/// reported), spurious per touch, top-1 hit (strongest within `top_hit_radius`) and ε_top
/// (over touches where it is within `max_distance`), median delay, reliability diagram and
/// calibration error. Leaves the name, paper figures and false contacts alone.
void SummarizeTouches(const std::vector<TouchOutcome>& touches, double max_distance, double top_hit_radius,
                      RowResult* row);

/// `bins` equal-width confidence bins over [0, 1] (a confidence of 1 falls in the last).
std::vector<ReliabilityBin> ReliabilityDiagram(const std::vector<std::pair<double, bool>>& confidence_matched,
                                               int bins = 10);

/// The median (mean of the middle two for an even count); 0 for none.
double Median(std::vector<double> values);

/// Expected calibration error Σ_b n_b/n · |matched share_b − mean confidence_b| of a diagram;
/// 0 when it holds no contact.
double CalibrationError(const std::vector<ReliabilityBin>& diagram);

}  // namespace contactfusion::predictor
