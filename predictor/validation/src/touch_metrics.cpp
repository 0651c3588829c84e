#include "contactfusion/validation/touch_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace contactfusion::predictor {
namespace {

// Depth-first over the regions: each takes one free contact within reach, or none.
struct Search {
  const std::vector<Eigen::Vector3d>& regions;
  const std::vector<ReportedContact>& contacts;
  double max_distance;
  std::vector<int> choice, best;  // per region: contact index or -1
  std::vector<bool> used;
  int best_pairs{-1};
  double best_sum{0};

  void Visit(std::size_t region, int pairs, double sum) {
    if (region == regions.size()) {
      if (pairs > best_pairs || (pairs == best_pairs && sum < best_sum)) {
        best_pairs = pairs;
        best_sum = sum;
        best = choice;
      }
      return;
    }
    // The remaining regions can add at most one pair each: prune when even that cannot win.
    if (pairs + static_cast<int>(regions.size() - region) < best_pairs) return;
    for (std::size_t c = 0; c < contacts.size(); ++c) {
      if (used[c]) continue;
      const double d = (contacts[c].centroid_W - regions[region]).norm();
      if (!(d < max_distance)) continue;
      used[c] = true;
      choice[region] = static_cast<int>(c);
      Visit(region + 1, pairs + 1, sum + d);
      used[c] = false;
    }
    choice[region] = -1;
    Visit(region + 1, pairs, sum);
  }
};

}  // namespace

TouchMatch MatchContacts(const std::vector<Eigen::Vector3d>& regions, const std::vector<ReportedContact>& contacts,
                         double max_distance) {
  TouchMatch m;
  m.contact_matched.assign(contacts.size(), false);
  Search s{regions, contacts, max_distance, std::vector<int>(regions.size(), -1), {}, std::vector<bool>(contacts.size(), false)};
  s.Visit(0, 0, 0.0);
  for (std::size_t r = 0; r < regions.size(); ++r) {
    const int c = s.best[r];
    if (c < 0) continue;
    m.pairs.emplace_back(static_cast<int>(r), c);
    m.distance_sum_m += (contacts[static_cast<std::size_t>(c)].centroid_W - regions[r]).norm();
    m.contact_matched[static_cast<std::size_t>(c)] = true;
  }
  for (std::size_t c = 0; c < contacts.size(); ++c)
    if (m.strongest < 0 || contacts[c].total_likelihood > contacts[static_cast<std::size_t>(m.strongest)].total_likelihood)
      m.strongest = static_cast<int>(c);
  if (m.strongest >= 0) {
    m.strongest_distance_m = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& g : regions)
      m.strongest_distance_m = std::min(m.strongest_distance_m, (contacts[static_cast<std::size_t>(m.strongest)].centroid_W - g).norm());
  }
  return m;
}

std::vector<ReliabilityBin> ReliabilityDiagram(const std::vector<std::pair<double, bool>>& confidence_matched, int bins) {
  std::vector<ReliabilityBin> out(static_cast<std::size_t>(std::max(1, bins)));
  const int n = static_cast<int>(out.size());
  std::vector<double> matched(out.size(), 0.0);
  for (const auto& [confidence, is_matched] : confidence_matched) {
    const double c = std::clamp(std::isfinite(confidence) ? confidence : 0.0, 0.0, 1.0);
    const auto b = static_cast<std::size_t>(std::min(n - 1, static_cast<int>(c * n)));
    ++out[b].count;
    out[b].mean_confidence += c;
    matched[b] += is_matched ? 1.0 : 0.0;
  }
  for (std::size_t b = 0; b < out.size(); ++b)
    if (out[b].count > 0) {
      out[b].mean_confidence /= out[b].count;
      out[b].matched_share = matched[b] / out[b].count;
    }
  return out;
}

double CalibrationError(const std::vector<ReliabilityBin>& diagram) {
  double total = 0, weighted = 0;
  for (const ReliabilityBin& b : diagram) {
    total += b.count;
    weighted += b.count * std::abs(b.matched_share - b.mean_confidence);
  }
  return total > 0 ? weighted / total : 0.0;
}

void ScoreTouch(const std::vector<Eigen::Vector3d>& regions, double max_distance, TouchRowResult* result) {
  const TouchMatch m = MatchContacts(regions, result->contacts, max_distance);
  result->match = m.pairs;
  result->strongest = m.strongest;
  result->strongest_distance_m = m.strongest_distance_m;
  result->detected = !m.pairs.empty();
  result->error_m = result->sigma_m = 0;
  if (!result->detected) return;
  double sigma = 0;
  for (const auto& [region, contact] : m.pairs) sigma += result->contacts[static_cast<std::size_t>(contact)].sigma_m;
  result->error_m = m.distance_sum_m / static_cast<double>(m.pairs.size());
  result->sigma_m = sigma / static_cast<double>(m.pairs.size());
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0 : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

void SummarizeTouches(const std::vector<TouchOutcome>& touches, double max_distance, double top_hit_radius,
                      RowResult* row) {
  RowResult& r = *row;
  std::vector<double> errors, sigmas, delays, top_errors;
  int regions = 0, matched = 0, contacts = 0, top_hits = 0;
  std::vector<std::pair<double, bool>> confidences;
  r.total = static_cast<int>(touches.size());
  r.detected = 0;
  for (const TouchOutcome& touch : touches) {
    const TouchRowResult& t = *touch.result;
    regions += touch.regions;
    matched += static_cast<int>(t.match.size());
    contacts += static_cast<int>(t.contacts.size());
    std::vector<bool> is_matched(t.contacts.size(), false);
    for (const auto& [region, contact] : t.match) is_matched[static_cast<std::size_t>(contact)] = true;
    for (std::size_t c = 0; c < t.contacts.size(); ++c) confidences.emplace_back(t.contacts[c].confidence, is_matched[c]);
    if (t.strongest >= 0 && t.strongest_distance_m < top_hit_radius) ++top_hits;
    if (t.strongest >= 0 && t.strongest_distance_m < max_distance) top_errors.push_back(t.strongest_distance_m);
    if (t.delay_s) delays.push_back(*t.delay_s);
    if (!t.detected) continue;
    ++r.detected;
    errors.push_back(t.error_m);
    sigmas.push_back(t.sigma_m);
  }
  auto mean = [](const std::vector<double>& v) {
    return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  };
  r.error_mean_m = mean(errors);
  double ss = 0;
  for (double e : errors) ss += (e - r.error_mean_m) * (e - r.error_mean_m);
  r.error_sd_m = errors.empty() ? 0.0 : std::sqrt(ss / static_cast<double>(errors.size()));
  r.sigma_mean_m = mean(sigmas);
  r.recall = regions > 0 ? static_cast<double>(matched) / regions : 0.0;
  r.precision = contacts > 0 ? static_cast<double>(matched) / contacts : 1.0;
  r.spurious_per_touch = r.total > 0 ? static_cast<double>(contacts - matched) / r.total : 0.0;
  r.top1_hit = r.total > 0 ? static_cast<double>(top_hits) / r.total : 0.0;
  r.top1_error_m = mean(top_errors);
  r.delay_median_s = Median(delays);
  r.delayed = static_cast<int>(delays.size());
  r.reliability = ReliabilityDiagram(confidences);
  r.calibration_error = CalibrationError(r.reliability);
}

}  // namespace contactfusion::predictor
