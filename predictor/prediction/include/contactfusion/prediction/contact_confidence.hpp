#pragma once
/// @file
/// How much a controller may trust a condensed contact: a confidence in [0, 1], meant as the
/// probability that a real contact lies there, from what evidences it. A logistic model over
/// a few features of the contact and its cycle, whose weights are fitted on simulated touches
/// (`contactfusion validate --fit-confidence`) and stored in the configuration, never in code.
/// Contacts below `min_confidence` are left out of the service's output.
///
/// Why these features: a depth camera sees closeness, not contact, so evidence from the sources
/// that feel (F/T, tactile, finger deflection) weighs differently from range; a weak cluster
/// beside a strong one is most often the strong one's tail; Support only says a contact is
/// possible there; and the same likelihood means more when more sources are fused (the
/// configuration features), so one model stays calibrated across sensor sets. The fit decides
/// how much each counts.

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "contactfusion/common/config_problem.hpp"
#include "contactfusion/fusion/condenser.hpp"

namespace contactfusion::predictor {

/// The features, in the order of ContactFeatures::values.
enum class ConfidenceFeature : std::uint8_t {
  kLogTotal,   ///< ln(1 + Σ H)
  kPeak,       ///< max H
  kRelative,   ///< Σ H / the cycle's strongest Σ H
  kFirst,      ///< 1 for the cycle's strongest contact
  kFelt,       ///< how many of ft, tactile, finger have evidence in it (0–3)
  kForce,      ///< 1 when the F/T has evidence in it
  kTactile,    ///< 1 when tactile has
  kFinger,     ///< 1 when finger deflection has
  kRange,      ///< 1 when range has
  kMotion,     ///< 1 when motion Support covers it
  kSimulator,  ///< 1 when the simulator's Support covers it
  kSigmaCm,    ///< σ in cm
  kWithRange,      ///< 1 when range is fused at all (the service's configuration, not the contact)
  kWithSimulator,  ///< 1 when the simulator is fused at all
};
inline constexpr std::size_t kConfidenceFeatures = 14;

constexpr std::array<EnumName<ConfidenceFeature>, kConfidenceFeatures> EnumNames(ConfidenceFeature*) {
  return {{{ConfidenceFeature::kLogTotal, "log_total"},
           {ConfidenceFeature::kPeak, "peak"},
           {ConfidenceFeature::kRelative, "relative"},
           {ConfidenceFeature::kFirst, "first"},
           {ConfidenceFeature::kFelt, "felt"},
           {ConfidenceFeature::kForce, "ft"},
           {ConfidenceFeature::kTactile, "tactile"},
           {ConfidenceFeature::kFinger, "finger"},
           {ConfidenceFeature::kRange, "range"},
           {ConfidenceFeature::kMotion, "motion"},
           {ConfidenceFeature::kSimulator, "simulator"},
           {ConfidenceFeature::kSigmaCm, "sigma_cm"},
           {ConfidenceFeature::kWithRange, "with_range"},
           {ConfidenceFeature::kWithSimulator, "with_simulator"}}};
}

using ContactFeatures = std::array<double, kConfidenceFeatures>;

/// The model's weights, one per feature, under the feature's name.
struct ConfidenceWeights {
  std::array<double, kConfidenceFeatures> w{};

  template <class Archive>
  void Serialize(Archive* a) {
    // The names are string literals of the table above (null-terminated).
    for (std::size_t i = 0; i < kConfidenceFeatures; ++i) a->Visit(NameOfEnum(static_cast<ConfidenceFeature>(i)).data(), &w[i]);
  }
};

/// The `confidence:` section of the service config.
struct ConfidenceConfig {
  /// p = 1 / (1 + exp(−(bias + Σ weightᵢ featureᵢ))). All zero (the default, uncalibrated):
  /// every contact 0.5.
  double bias{0.0};
  ConfidenceWeights weights;
  std::string fitted_on;       ///< what the weights were fitted on (documentation only)

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("bias", &bias);
    a->Visit("weights", &weights);
    a->Visit("fitted_on", &fitted_on);
  }
};

ConfigProblems Validate(const ConfidenceConfig& config);

/// Which source ids count as which feature (from the integrator's plugged names).
struct ConfidenceSources {
  std::vector<fusion::SourceId> ft, tactile, finger, range, motion, simulator;
};

/// The features of every contact of a cycle, into `out` (resized; no allocation once warm).
void ComputeFeatures(const std::vector<fusion::Contact>& contacts, const ConfidenceSources& sources,
                     std::vector<ContactFeatures>* out);

/// The model's probability for one contact's features.
double Confidence(const ConfidenceConfig& config, const ContactFeatures& features);

/// What SelectContacts leaves: per kept contact, its confidence and features.
struct SelectedContacts {
  std::vector<double> confidence;
  std::vector<ContactFeatures> features;
  std::vector<ContactFeatures> all_features;  // scratch: every condensed contact's
  std::vector<fusion::Contact> spare;         // dropped contacts, kept with their storage
};

/// The service's rules for which contacts it reports (the `min_confidence` and `require_felt`
/// keys of the service config).
struct SelectionRules {
  double min_confidence{0.0};  ///< contacts below are left out (0: keep all)
  /// Leave out every contact that no feeling source (F/T, tactile, finger deflection) has
  /// evidence in, when one of them is fused: a depth camera sees closeness, not contact, and
  /// Support only says where contact is possible.
  bool require_felt{true};
  /// When no contact reaches min_confidence but some are left after the felt rule, report the
  /// strongest anyway (with its low confidence): something is being felt, and a controller
  /// should see where it most likely is rather than nothing.
  bool keep_strongest{true};
};

/// Applies `rules` to a cycle's contacts, keeping the kept ones' order: first the felt rule,
/// then the features over what is left (so "the cycle's strongest" is a felt contact), the
/// confidence threshold, and keep_strongest. No allocation once warm.
/// Dropped contacts go to `spare` (with their storage) — give it the condenser's
/// `CondenseScratch::spare`, so the next cycle's condensation reuses them instead of
/// allocating; nullptr: `selected->spare`.
void SelectContacts(const ConfidenceConfig& config, const SelectionRules& rules, const ConfidenceSources& sources,
                    std::vector<fusion::Contact>* contacts, SelectedContacts* selected,
                    std::vector<fusion::Contact>* spare = nullptr);

}  // namespace contactfusion::predictor
