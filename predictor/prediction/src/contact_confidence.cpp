#include "contactfusion/prediction/contact_confidence.hpp"

#include <algorithm>
#include <cmath>

#include "contactfusion/common/keep_storage.hpp"

namespace contactfusion::predictor {
namespace {

bool HasAny(const std::vector<fusion::SourceId>& in_contact, const std::vector<fusion::SourceId>& wanted) {
  for (fusion::SourceId id : wanted)
    if (std::binary_search(in_contact.begin(), in_contact.end(), id)) return true;
  return false;
}

}  // namespace

ConfigProblems Validate(const ConfidenceConfig& config) {
  ConfigProblems problems;
  if (!std::isfinite(config.bias)) problems.push_back({"bias", ValueText(config.bias), "a finite number"});
  for (std::size_t i = 0; i < kConfidenceFeatures; ++i)
    if (!std::isfinite(config.weights.w[i]))
      problems.push_back({"weights." + std::string(NameOfEnum(static_cast<ConfidenceFeature>(i))),
                          ValueText(config.weights.w[i]), "a finite number"});
  return problems;
}

void ComputeFeatures(const std::vector<fusion::Contact>& contacts, const ConfidenceSources& sources,
                     std::vector<ContactFeatures>* out) {
  out->resize(contacts.size());
  double strongest = 0.0;
  std::size_t first = 0;
  for (std::size_t i = 0; i < contacts.size(); ++i)
    if (contacts[i].total_likelihood > strongest) {
      strongest = contacts[i].total_likelihood;
      first = i;
    }
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const fusion::Contact& c = contacts[i];
    ContactFeatures& f = (*out)[i];
    auto set = [&f](ConfidenceFeature k, double v) { f[static_cast<std::size_t>(k)] = v; };
    const bool ft = HasAny(c.sources, sources.ft), tactile = HasAny(c.sources, sources.tactile),
               finger = HasAny(c.sources, sources.finger);
    set(ConfidenceFeature::kLogTotal, std::log1p(c.total_likelihood));
    set(ConfidenceFeature::kPeak, c.peak_likelihood);
    set(ConfidenceFeature::kRelative, strongest > 0 ? c.total_likelihood / strongest : 0.0);
    set(ConfidenceFeature::kFirst, i == first ? 1.0 : 0.0);
    set(ConfidenceFeature::kFelt, double(ft) + double(tactile) + double(finger));
    set(ConfidenceFeature::kForce, ft);
    set(ConfidenceFeature::kTactile, tactile);
    set(ConfidenceFeature::kFinger, finger);
    set(ConfidenceFeature::kRange, HasAny(c.sources, sources.range));
    set(ConfidenceFeature::kMotion, HasAny(c.sources, sources.motion));
    set(ConfidenceFeature::kSimulator, HasAny(c.sources, sources.simulator));
    set(ConfidenceFeature::kSigmaCm, 100.0 * c.sigma_m);
    set(ConfidenceFeature::kWithRange, !sources.range.empty());
    set(ConfidenceFeature::kWithSimulator, !sources.simulator.empty());
  }
}

double Confidence(const ConfidenceConfig& config, const ContactFeatures& features) {
  double z = config.bias;
  for (std::size_t i = 0; i < kConfidenceFeatures; ++i) z += config.weights.w[i] * features[i];
  return 1.0 / (1.0 + std::exp(-z));
}

void SelectContacts(const ConfidenceConfig& config, const SelectionRules& rules, const ConfidenceSources& sources,
                    std::vector<fusion::Contact>* contacts, SelectedContacts* selected,
                    std::vector<fusion::Contact>* spare) {
  SelectedContacts& s = *selected;
  if (spare == nullptr) spare = &s.spare;
  std::vector<fusion::Contact>& c = *contacts;
  auto keep_if = [&](auto keep) {  // stable, swapping so every contact keeps its storage
    std::size_t kept = 0;
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (!keep(i)) continue;
      if (kept != i) std::swap(c[kept], c[i]);
      ++kept;
    }
    return kept;
  };
  const bool can_feel = !sources.ft.empty() || !sources.tactile.empty() || !sources.finger.empty();
  if (rules.require_felt && can_feel) {
    const std::size_t kept = keep_if([&](std::size_t i) {
      return HasAny(c[i].sources, sources.ft) || HasAny(c[i].sources, sources.tactile) || HasAny(c[i].sources, sources.finger);
    });
    common::ResizeKeepingStorage(contacts, kept, spare);
  }
  ComputeFeatures(c, sources, &s.all_features);
  // Each contact's confidence once; then the threshold, or the strongest when none reaches it.
  s.confidence.resize(c.size());
  bool any = false;
  for (std::size_t i = 0; i < c.size(); ++i) {
    s.confidence[i] = Confidence(config, s.all_features[i]);
    any = any || s.confidence[i] >= rules.min_confidence;
  }
  const bool keep_one = rules.keep_strongest && !any;
  constexpr auto kFirst = static_cast<std::size_t>(ConfidenceFeature::kFirst);
  s.features.clear();
  std::size_t kept = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (s.confidence[i] < rules.min_confidence && !(keep_one && s.all_features[i][kFirst] == 1.0)) continue;
    s.confidence[kept] = s.confidence[i];
    s.features.push_back(s.all_features[i]);
    if (kept != i) std::swap(c[kept], c[i]);
    ++kept;
  }
  s.confidence.resize(kept);
  common::ResizeKeepingStorage(contacts, kept, spare);
}

}  // namespace contactfusion::predictor
