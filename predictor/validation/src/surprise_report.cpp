// The surprise experiment's table and results.json (surprise_experiment.hpp).
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "contactfusion/common/error.hpp"
#include "contactfusion/common/output_file.hpp"
#include "contactfusion/validation/surprise_experiment.hpp"
#include "contactfusion/validation/touch_metrics.hpp"

namespace contactfusion::predictor {
namespace {

using Json = nlohmann::ordered_json;

const char* KindName(SurpriseCaseKind k) {
  switch (k) {
    case SurpriseCaseKind::kUnexpected: return "unexpected";
    case SurpriseCaseKind::kMissing: return "missing";
    case SurpriseCaseKind::kMoved: return "moved";
    case SurpriseCaseKind::kNormal: return "normal";
  }
  return "?";
}

constexpr double kDeg = 180.0 / M_PI;

// Median over the objects of a track's error after the a-th pose_after entry (those that got that far).
template <class F>
double MedianAt(const std::vector<ObjectPoseTrack>& objects, std::size_t a, bool depth, F field, int* n) {
  std::vector<double> v;
  for (const ObjectPoseTrack& o : objects) {
    const auto& errors = depth ? o.depth : o.refined;
    if (a < errors.size()) v.push_back(field(errors[a]));
  }
  *n = static_cast<int>(v.size());
  return Median(v);
}

double Round(double value, double per_unit) {
  if (!std::isfinite(value)) return value;
  const double r = std::round(value * per_unit) / per_unit;
  return r == 0.0 ? 0.0 : r;
}

Json ErrorJson(const PoseError& e) {
  return {{"position_m", Round(e.position_m, 1e6)}, {"rotation_deg", Round(e.rotation_rad * kDeg, 1e4)}};
}

}  // namespace

std::string SurpriseTableText(const SurpriseResults& r) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(2);
  os << "Case          Kind         Scored  Detected        Delay median [ms]  False/touch  False/s free  Touches with contacts\n";
  for (const SurpriseCaseResult& c : r.cases) {
    os << std::left << std::setw(14) << c.name << std::setw(13) << KindName(c.kind) << std::right << std::setw(6)
       << (c.kind == SurpriseCaseKind::kNormal ? c.all_touches : c.touches) << "  ";
    std::ostringstream det;
    if (c.kind == SurpriseCaseKind::kNormal) {
      det << "—";
    } else {
      det << c.detected << "/" << c.touches << " (" << (c.touches ? 100 * c.detected / c.touches : 0) << "%)";
    }
    os << std::left << std::setw(16) << det.str() << std::right << std::setw(17);
    if (c.delays_s.empty()) os << "—";
    else os << std::setprecision(0) << 1000 * Median(c.delays_s) << std::setprecision(2);
    os << std::setw(13) << (c.all_touches ? static_cast<double>(c.false_onsets) / c.all_touches : 0.0) << std::setw(14)
       << std::setprecision(3) << (c.free_time_s > 0 ? c.false_onsets_free / c.free_time_s : 0.0) << std::setprecision(2)
       << std::setw(23);
    if (c.kind == SurpriseCaseKind::kMissing) os << (std::to_string(c.touches_with_contacts) + "/" + std::to_string(c.all_touches));
    else os << "—";
    os << "\n";
  }
  for (const SurpriseCaseResult& c : r.cases)
    if (c.kind == SurpriseCaseKind::kNormal)
      os << c.name << ": false surprise onsets by kind: " << c.false_unexpected << " unexpected, " << c.false_missing
         << " missing, over " << c.all_touches << " touches\n";
  for (const SurpriseCaseResult& c : r.cases) {
    if (c.objects.empty()) continue;
    os << "\n" << c.name << ": the mirror's pose error, median over " << c.objects.size()
       << " objects (position cm / rotation °), refined | depth posterior alone:\n";
    std::vector<double> bp, br;
    for (const ObjectPoseTrack& o : c.objects) bp.push_back(o.before.position_m), br.push_back(o.before.rotation_rad);
    os << "  before any touch      " << std::setw(5) << 100 * Median(bp) << " / " << std::setw(4) << kDeg * Median(br) << "\n";
    for (std::size_t a = 0; a < r.pose_after.size(); ++a) {
      int n = 0, m = 0;
      const double rp = MedianAt(c.objects, a, false, [](const PoseError& e) { return e.position_m; }, &n);
      const double rr = MedianAt(c.objects, a, false, [](const PoseError& e) { return e.rotation_rad; }, &n);
      const double dp = MedianAt(c.objects, a, true, [](const PoseError& e) { return e.position_m; }, &m);
      const double dr = MedianAt(c.objects, a, true, [](const PoseError& e) { return e.rotation_rad; }, &m);
      if (n == 0) continue;
      os << "  after " << std::setw(2) << r.pose_after[a] << " touch" << (r.pose_after[a] == 1 ? " " : "es") << "      " << std::setw(5)
         << 100 * rp << " / " << std::setw(4) << kDeg * rr << "  |  " << std::setw(5) << 100 * dp << " / " << std::setw(4)
         << kDeg * dr << "   (" << n << " objects)\n";
    }
    int lowered = 0, below_depth = 0, never_worse = 0, compared = 0;
    const std::size_t three = std::find(r.pose_after.begin(), r.pose_after.end(), 3) - r.pose_after.begin();
    for (const ObjectPoseTrack& o : c.objects) {
      if (o.refined.empty()) continue;
      ++compared;
      if (o.refined.back().position_m < o.before.position_m) ++lowered;
      if (o.refined.back().position_m <= o.depth.back().position_m + 1e-9) ++never_worse;
      if (three < o.refined.size() && o.refined[three].position_m < o.depth[three].position_m) ++below_depth;
    }
    os << "  position error lowered by the touches (last | before): " << lowered << "/" << compared
       << "; refined at most the depth posterior's (last): " << never_worse << "/" << compared
       << "; below it after 3 touches: " << below_depth << "/" << compared << "\n";
  }
  os << "\nContacts' ε [cm] (measuring cycles, matched one to one), without | with refinement:\n";
  for (const SurpriseCaseResult& c : r.cases) {
    if (c.measured == 0) continue;
    os << "  " << std::left << std::setw(14) << c.name << std::right << std::setw(5) << 100 * c.error_fused_m << " ("
       << c.detected_fused << "/" << c.measured << ")  |  " << std::setw(5) << 100 * c.error_refined_m << " (" << c.detected_refined
       << "/" << c.measured << ");  per seed:";
    for (const auto& [a, b] : c.error_per_seed_m) os << " " << 100 * a << "|" << 100 * b;
    os << "\n";
  }
  return os.str();
}

void WriteSurpriseResultsJson(const SurpriseResults& r, const std::string& path) {
  Json json;
  json["scenario"] = r.scenario;
  json["seeds"] = r.seeds;
  json["pose_after"] = r.pose_after;
  Json cases = Json::array();
  for (const SurpriseCaseResult& c : r.cases) {
    Json k;
    k["name"] = c.name;
    k["kind"] = KindName(c.kind);
    k["touches"] = c.all_touches;
    k["scored"] = c.touches;
    k["detected"] = c.detected;
    k["detection_rate"] = c.touches ? Round(static_cast<double>(c.detected) / c.touches, 1e4) : 0.0;
    Json delays = Json::array();
    for (double d : c.delays_s) delays.push_back(Round(d, 1e6));
    k["delays_s"] = delays;
    k["delay_median_s"] = c.delays_s.empty() ? Json() : Json(Round(Median(c.delays_s), 1e6));
    k["false_onsets"] = c.false_onsets;
    k["false_onsets_free"] = c.false_onsets_free;
    k["false_unexpected"] = c.false_unexpected;
    k["false_missing"] = c.false_missing;
    k["false_per_touch"] = c.all_touches ? Round(static_cast<double>(c.false_onsets) / c.all_touches, 1e4) : 0.0;
    k["free_time_s"] = Round(c.free_time_s, 1e6);
    k["false_per_s_free"] = c.free_time_s > 0 ? Round(c.false_onsets_free / c.free_time_s, 1e4) : 0.0;
    k["touches_with_contacts"] = c.touches_with_contacts;
    k["measured"] = c.measured;
    k["error_fused_m"] = Round(c.error_fused_m, 1e6);
    k["error_refined_m"] = Round(c.error_refined_m, 1e6);
    k["detected_fused"] = c.detected_fused;
    k["detected_refined"] = c.detected_refined;
    Json per_seed = Json::array();
    for (const auto& [a, b] : c.error_per_seed_m) per_seed.push_back({Round(a, 1e6), Round(b, 1e6)});
    k["error_per_seed_m"] = per_seed;
    Json objects = Json::array();
    for (const ObjectPoseTrack& o : c.objects) {
      Json j;
      j["seed"] = o.seed;
      j["object"] = o.object;
      j["touches"] = o.touches;
      j["touches_felt"] = o.touches_felt;
      j["before"] = ErrorJson(o.before);
      Json a = Json::array(), b = Json::array();
      for (const PoseError& e : o.refined) a.push_back(ErrorJson(e));
      for (const PoseError& e : o.depth) b.push_back(ErrorJson(e));
      j["refined"] = a;
      j["depth_posterior"] = b;
      objects.push_back(j);
    }
    k["objects"] = objects;
    k["notes"] = c.notes;
    cases.push_back(k);
  }
  json["cases"] = cases;
  const std::string text = json.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
  WriteAtomically(path, ".json", [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.close();
    CF_THROW_UNLESS(out.good(), path, ": write failed");
  });
}

}  // namespace contactfusion::predictor
