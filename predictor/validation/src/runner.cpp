#include "contactfusion/validation/runner.hpp"
#include "contactfusion/validation/touch_metrics.hpp"
#include "touch_simulation.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>
#include <numeric>
#include <random>
#include <thread>

#include "contactfusion/common/error.hpp"
#include "contactfusion/generators/hand_model.hpp"
#include "contactfusion/io/generators_config_yaml.hpp"
#include "contactfusion/io/readings.hpp"
#include "contactfusion/io/service_config_yaml.hpp"
#include "contactfusion/prediction/prediction_service.hpp"
#include "contactfusion/io/robot_config_yaml.hpp"
#include "contactfusion/io/scene_config_yaml.hpp"
#include "contactfusion/common/yaml_file.hpp"
#include "contactfusion/sim/inverse_kinematics.hpp"
#include "contactfusion/scene/ray_caster.hpp"
#include "contactfusion/sim/simulated_world.hpp"

namespace contactfusion::predictor {
namespace {

using namespace touch_simulation;  // the protocol's touches, shared with the surprise experiment

constexpr double kTopHitRadius = 0.02;  // m: the strongest contact this close to a region is a hit



struct RowRun {
  std::vector<TouchRowResult> touches;
  double false_contacts{0}, free_time{0};
  std::vector<TouchView> views;
};


TouchView CaptureView(const PredictionService& svc, const std::vector<AttributedContact>& contacts, int touch,
                      const std::string& row, const std::vector<Eigen::Vector3d>& truth,
                      const std::vector<scene::SceneObject>& world) {
  TouchView v;
  // The hand as the service believes it, the objects where they are and where the mirror
  // believes them.
  const scene::RobotModel& model = svc.mirror().model();
  const scene::KinematicsData& kin = svc.mirror().kinematics();
  if (svc.mirror().robot().force_torque)
    for (int link : scene::Subtree(model, svc.mirror().robot().force_torque->first))
      if (!model.links()[static_cast<std::size_t>(link)].collisions.empty())
        v.bodies.push_back({ViewBody::Role::kHandLink, model.links()[static_cast<std::size_t>(link)].name,
                            kin.X_WL[static_cast<std::size_t>(link)], model.links()[static_cast<std::size_t>(link)].collisions});
  const scene::MirrorSnapshot snapshot = svc.mirror().Snapshot();
  for (std::size_t o = 0; o < world.size(); ++o) {
    if (world[o].environment) continue;
    v.bodies.push_back({ViewBody::Role::kObject, world[o].name, world[o].X_WO, world[o].shapes});
    if (auto index = svc.mirror().FindObject(world[o].name))
      v.bodies.push_back({ViewBody::Role::kBelievedObject, world[o].name,
                          snapshot.objects[static_cast<std::size_t>(*index)].X_WO, world[o].shapes});
  }
  v.touch = touch;
  v.row = row;
  const fusion::VoxelGrid& grid = svc.space().grid();
  v.voxel_size = grid.voxel_size();
  std::vector<fusion::VoxelKey> contact_keys;
  for (const AttributedContact& a : contacts) {
    if (auto k = grid.KeyOf(a.contact.centroid_W)) contact_keys.push_back(*k);
    v.contacts_W.push_back(a.contact.centroid_W);
  }
  svc.space().ForEachVoxel([&](const fusion::Voxel& voxel) {
    ViewVoxel out;
    out.p_W = grid.CenterOf(voxel.key);
    out.likelihood = voxel.Likelihood();
    out.cls = out.likelihood >= svc.condenser().t_low ? ViewVoxel::Class::kAboveThreshold : ViewVoxel::Class::kDiscarded;
    if (std::find(contact_keys.begin(), contact_keys.end(), voxel.key) != contact_keys.end()) out.cls = ViewVoxel::Class::kContact;
    v.voxels.push_back(out);
  });
  std::sort(v.voxels.begin(), v.voxels.end(), [](const ViewVoxel& a, const ViewVoxel& b) {
    return std::lexicographical_compare(a.p_W.data(), a.p_W.data() + 3, b.p_W.data(), b.p_W.data() + 3);
  });
  v.ground_truth_W = truth;
  return v;
}

RowRun ReplayRow(const Setup& s, const RowConfig& row, const std::vector<Recording>& recs, const std::vector<int>& view_touches,
                 bool keep_all) {
  std::unique_ptr<PredictionService> service = MakeRowService(s, row, keep_all);
  PredictionService& svc = *service;
  const ProtocolConfig& p = s.scenario->protocol;
  RowRun run;
  run.touches.resize(recs.size());
  std::vector<CycleOutput> cycles;
  bool poses_sent = false;
  for (std::size_t ti = 0; ti < recs.size(); ++ti) {
    const Recording& rec = recs[ti];
    if (!rec.simulated) continue;
    if (!poses_sent) SendMirrorPoses(s, rec.readings.front().stamp, &svc);
    poses_sent = true;
    const bool dropped = rec.touch.dropped;
    const double free_end = dropped ? rec.end : rec.onset;
    run.free_time += std::max(0.0, free_end - rec.move_start);
    TouchRowResult& result = run.touches[ti];
    bool measured = false;
    bool had_contacts = false;
    const bool want_view = std::find(view_touches.begin(), view_touches.end(), static_cast<int>(ti)) != view_touches.end();
    for (const Reading& r : rec.readings) {
      Deliver(r, &svc);
      if (&r == &rec.readings.front()) svc.Reset();  // finger references: this touch's posture
      svc.TakeCycles(&cycles);
      for (const CycleOutput& c : cycles) {
        const double t = ToSeconds(c.stamp);
        // A false contact: an onset during free motion (a cycle with contacts after one
        // without), so a flickering or id-churning contact is not counted every cycle.
        if (t >= rec.move_start && t < free_end && !c.contacts.empty() && !had_contacts) run.false_contacts += 1;
        had_contacts = !c.contacts.empty();
        if (dropped) continue;
        if (!result.delay_s && t >= rec.onset - 1e-9 && AnyNear(c.contacts, rec.touch.ground_truth_W, p.detect_radius))
          result.delay_s = t - rec.onset;
        if (measured || t < rec.stop - 1e-9) continue;
        // The measuring cycle: the first at or after the stop, matched one to one.
        Measure(svc, c.contacts, rec.touch.ground_truth_W, p.detect_radius, &result);
        measured = true;
        if (want_view)
          run.views.push_back(CaptureView(svc, c.contacts, static_cast<int>(ti), row.name, rec.touch.ground_truth_W, s.objects));
      }
    }
  }
  return run;
}

RowResult Aggregate(const RowConfig& config, const RowRun& run, const std::vector<Recording>& recs, const ProtocolConfig& p) {
  RowResult r;
  r.name = config.name;
  r.paper = config.paper;
  std::vector<TouchOutcome> touches;
  for (std::size_t i = 0; i < recs.size(); ++i)
    if (!recs[i].touch.dropped) touches.push_back({static_cast<int>(recs[i].touch.ground_truth_W.size()), &run.touches[i]});
  SummarizeTouches(touches, p.detect_radius, kTopHitRadius, &r);
  r.false_per_s = run.free_time > 0 ? run.false_contacts / run.free_time : 0;
  return r;
}



}  // namespace

RowResult MedianOverSeeds(const std::vector<std::vector<RowResult>>& per_seed, std::size_t r) {
  CF_THROW_UNLESS(!per_seed.empty() && r < per_seed.front().size(), "MedianOverSeeds: no row ", r);
  RowResult m = per_seed.front()[r];
  // ε and σ only over the seeds in which the row detected something: a seed without a
  // detection has no ε (its 0 would pull the median down).
  auto median = [&](auto field, bool detecting_seeds_only = false) {
    std::vector<double> v;
    for (const auto& seed_rows : per_seed)
      if (!detecting_seeds_only || seed_rows[r].detected > 0) v.push_back(static_cast<double>(field(seed_rows[r])));
    return Median(v);  // 0 when empty
  };
  m.detected = static_cast<int>(std::lround(median([](const RowResult& x) { return x.detected; })));
  m.total = static_cast<int>(std::lround(median([](const RowResult& x) { return x.total; })));
  m.error_mean_m = median([](const RowResult& x) { return x.error_mean_m; }, true);
  m.error_sd_m = median([](const RowResult& x) { return x.error_sd_m; }, true);
  m.sigma_mean_m = median([](const RowResult& x) { return x.sigma_mean_m; }, true);
  m.recall = median([](const RowResult& x) { return x.recall; });
  m.precision = median([](const RowResult& x) { return x.precision; });
  m.spurious_per_touch = median([](const RowResult& x) { return x.spurious_per_touch; });
  m.top1_hit = median([](const RowResult& x) { return x.top1_hit; });
  m.top1_error_m = median([](const RowResult& x) { return x.top1_error_m; }, true);
  m.delay_median_s = median([](const RowResult& x) { return x.delay_median_s; }, true);
  m.delayed = static_cast<int>(std::lround(median([](const RowResult& x) { return x.delayed; })));
  m.calibration_error = median([](const RowResult& x) { return x.calibration_error; });
  m.false_per_s = median([](const RowResult& x) { return x.false_per_s; });
  // The reliability diagram pools every seed's contacts (a median of bins means nothing).
  for (std::size_t b = 0; b < m.reliability.size(); ++b) {
    double n = 0, confidence = 0, matched = 0;
    for (const auto& seed_rows : per_seed) {
      if (b >= seed_rows[r].reliability.size()) continue;
      const ReliabilityBin& x = seed_rows[r].reliability[b];
      n += x.count;
      confidence += x.count * x.mean_confidence;
      matched += x.count * x.matched_share;
    }
    m.reliability[b] = {static_cast<int>(n), n > 0 ? confidence / n : 0.0, n > 0 ? matched / n : 0.0};
  }
  return m;
}

SimulatedRun SimulateTouches(const ScenarioConfig& sc, int seed, int jobs, int max_touches) {
  const Setup s = MakeSetup(sc, seed);
  const std::vector<TouchJob> touch_jobs = MakeTouchJobs(sc);
  const int n = max_touches < 0 ? static_cast<int>(touch_jobs.size()) : std::min(max_touches, static_cast<int>(touch_jobs.size()));
  std::vector<Recording> recs(static_cast<std::size_t>(n));
  ParallelFor(n, jobs, [&](int i) { recs[static_cast<std::size_t>(i)] = SimulateJob(s, touch_jobs, i, seed); }, {});
  SimulatedRun run;
  run.mirror_poses = s.mirror_poses;
  for (int i = 0; i < n; ++i) {
    Recording& r = recs[static_cast<std::size_t>(i)];
    if (!r.simulated) continue;
    SimulatedTouch t;
    t.index = i;
    t.object = touch_jobs[static_cast<std::size_t>(i)].object;
    t.dropped = r.touch.dropped;
    t.drop_reason = r.touch.drop_reason;
    t.onset_s = r.onset;
    t.stop_s = r.stop;
    t.ground_truth_W = r.touch.ground_truth_W;
    t.readings = std::move(r.readings);
    run.touches.push_back(std::move(t));
  }
  return run;
}

ValidationResults RunValidation(const ScenarioConfig& sc, const ValidationOptions& options, ValidationTiming* timing) {
  const auto start = Clock::now();
  ValidationResults results;
  results.scenario = sc.name;
  results.seeds = options.seeds;
  std::vector<std::vector<RowResult>> per_seed;
  double sim_s = 0, fusion_s = 0;
  const int seeds = static_cast<int>(options.seeds.size());
  for (int si = 0; si < seeds; ++si) {
    const int seed = options.seeds[si];
    const Setup s = MakeSetup(sc, seed);
    const std::vector<TouchJob> jobs = MakeTouchJobs(sc);
    const int n = static_cast<int>(jobs.size());
    std::vector<Recording> recs(static_cast<std::size_t>(n));
    const int rows = static_cast<int>(sc.rows.size());
    std::atomic<int> done_touches{0}, done_rows{0};
    auto report = [&](const char* what) {
      if (!options.progress) return;
      const double per_seed_fraction = 0.5 * done_touches / std::max(1, n) + 0.5 * done_rows / std::max(1, rows);
      options.progress((si + per_seed_fraction) / seeds, "seed " + std::to_string(seed) + ": " + what);
    };
    auto t_sim = Clock::now();
    ParallelFor(
        n, options.jobs,
        [&](int i) {
          recs[static_cast<std::size_t>(i)] = SimulateJob(s, jobs, i, seed);
          ++done_touches;
        },
        [&] { report("simulating touches"); });
    sim_s += Seconds(t_sim);
    // Views: the first touches with two regions, then others, on the last row.
    std::vector<int> view_touches;
    if (si == 0) {
      for (int pass = 0; pass < 2; ++pass)
        for (int i = 0; i < n && static_cast<int>(view_touches.size()) < options.max_views; ++i) {
          const TouchResult& t = recs[i].touch;
          const bool two = t.ground_truth_W.size() >= 2;
          if (!t.dropped && (pass == 0 ? two : !two)) view_touches.push_back(i);
        }
    }
    std::vector<RowRun> runs(static_cast<std::size_t>(rows));
    // Heaviest rows first (more sources, the simulator), so no thread is left with a big
    // row at the end; each row is independent, so the results do not depend on the order.
    std::vector<int> order(static_cast<std::size_t>(rows));
    std::iota(order.begin(), order.end(), 0);
    auto cost = [&](int r) { return static_cast<int>(sc.rows[r].sources.size()) + (sc.rows[r].simulator != "off" ? 2 : 0); };
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return cost(a) > cost(b); });
    auto t_fusion = Clock::now();
    ParallelFor(
        rows, options.jobs,
        [&](int k) {
          const int r = order[static_cast<std::size_t>(k)];
          runs[r] = ReplayRow(s, sc.rows[r], recs, r == rows - 1 || r == 5 ? view_touches : std::vector<int>{},
                              options.collect_confidence_samples);
          ++done_rows;
        },
        [&] { report("fusing rows"); });
    fusion_s += Seconds(t_fusion);
    std::vector<RowResult> row_results;
    for (int r = 0; r < rows; ++r) row_results.push_back(Aggregate(sc.rows[r], runs[r], recs, sc.protocol));
    per_seed.push_back(row_results);
    if (options.collect_confidence_samples)
      for (int r = 0; r < rows; ++r)
        for (std::size_t i = 0; i < recs.size(); ++i) {
          if (recs[i].touch.dropped) continue;
          const TouchRowResult& t = runs[r].touches[i];
          std::vector<bool> matched(t.contacts.size(), false);
          for (const auto& [region, contact] : t.match) matched[static_cast<std::size_t>(contact)] = true;
          for (std::size_t c = 0; c < t.contacts.size(); ++c) results.confidence_samples.emplace_back(t.contacts[c].features, matched[c]);
        }
    if (si == 0) {
      for (int i = 0; i < n; ++i) {
        TouchResult t = recs[i].touch;
        for (int r = 0; r < rows; ++r) t.rows.push_back(runs[r].touches[i]);
        if (!t.dropped && t.ground_truth_W.size() >= 2) ++results.two_region_touches;
        if (t.dropped) ++results.dropped;
        results.touches.push_back(std::move(t));
      }
      for (int r = 0; r < rows; ++r)
        for (TouchView& v : runs[r].views) results.views.push_back(std::move(v));
    }
  }
  // The table: per row, the median over seeds of each figure.
  for (std::size_t r = 0; r < sc.rows.size(); ++r) results.rows.push_back(MedianOverSeeds(per_seed, r));
  results.seed_rows = std::move(per_seed);
  if (timing) {
    timing->total_s = Seconds(start);
    timing->simulation_s = sim_s;
    timing->fusion_s = fusion_s;
    timing->jobs = options.jobs;
  }
  return results;
}

}  // namespace contactfusion::predictor
