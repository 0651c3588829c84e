#include "contactfusion/validation/surprise_experiment.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>

#include "contactfusion/common/error.hpp"
#include "contactfusion/common/yaml_file.hpp"
#include "contactfusion/scene/kinematics.hpp"
#include "contactfusion/validation/report.hpp"
#include "contactfusion/validation/touch_metrics.hpp"
#include "touch_simulation.hpp"

namespace contactfusion::predictor {
namespace {

using namespace touch_simulation;  // the validation's protocol

constexpr double kTopHitRadius = 0.02;  // m, as the validation's top-1

PoseError ErrorOf(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& truth) {
  return {(estimate.translation() - truth.translation()).norm(),
          Eigen::AngleAxisd(estimate.linear() * truth.linear().transpose()).angle()};
}

// Where the mirror's camera puts what the true camera sees: X_WC(mirror) · X_WC(true)⁻¹ at the
// touch's last joint state (identity without a camera or a joint state). The depth posterior
// and the touches are both estimated in that frame (the touches' offset is the hand's from the
// camera), so the audit scores them against the truth moved by it: its error is what the
// camera's own mount puts on both, which no data here can tell.
Eigen::Isometry3d CameraFrameOfTheMirror(const Setup& s, const Recording& rec) {
  if (!s.robot.depth_camera || !s.mirror_robot.depth_camera) return Eigen::Isometry3d::Identity();
  const Reading* joints = nullptr;
  for (const Reading& r : rec.readings)
    if (r.kind == Reading::Kind::kJointState) joints = &r;
  if (!joints) return Eigen::Isometry3d::Identity();
  auto camera = [&](const scene::Robot& robot) {
    const scene::DepthCamera& c = *robot.depth_camera;
    if (c.link < 0) return c.X_LC;
    scene::KinematicsData data(robot.model);
    Eigen::VectorXd q = Eigen::VectorXd::Zero(robot.model.num_positions());
    scene::SetJointPositions(robot.model, joints->names(), joints->joint_positions, &q);
    scene::ForwardKinematics(robot.model, robot.X_WB, q, &data);
    return Eigen::Isometry3d(data.X_WL[static_cast<std::size_t>(c.link)] * c.X_LC);
  };
  return camera(s.mirror_robot) * camera(s.robot).inverse();
}

/// What one row saw of one touch.
struct TouchTrace {
  std::optional<double> first_unexpected;  // s: the first unexpected surprise at or after the true contact
  std::optional<double> predicted;         // s: the mirror first puts the robot inside the target
  std::optional<double> first_missing;     // s: the first missing surprise on the target after that
  std::optional<double> first_any;         // s: the first surprise of any kind during the move
  int onsets{0}, onsets_free{0};           // surprise onsets during the touch / its free motion
  int onsets_unexpected{0}, onsets_missing{0};  // onsets of each kind (a kind after a cycle without it)
  int onsets_before_expected{0};           // unexpected: before the true contact; missing: before the prediction
  bool contacts{false};                    // a contact was reported during the move
  std::optional<double> first_contact;     // s: the first cycle with a reported contact at or after the true contact
  TouchRowResult measured;                 // the measuring cycle's contacts, scored
  std::optional<scene::PoseEstimate> belief;  // the target's pose after the touch (ObjectPose)
};

// One row replays every touch of the case in order; `target` names each touch's object.
std::vector<TouchTrace> Replay(const Setup& s, const RowConfig& row, const std::vector<Recording>& recs,
                               const std::vector<TouchJob>& jobs) {
  std::unique_ptr<PredictionService> service = MakeRowService(s, row, false);
  PredictionService& svc = *service;
  const ProtocolConfig& p = s.scenario->protocol;
  std::vector<TouchTrace> traces(recs.size());
  std::vector<CycleOutput> cycles;
  bool poses_sent = false;
  for (std::size_t ti = 0; ti < recs.size(); ++ti) {
    const Recording& rec = recs[ti];
    if (!rec.simulated) continue;
    if (!poses_sent) SendMirrorPoses(s, rec.readings.front().stamp, &svc);
    poses_sent = true;
    TouchTrace& trace = traces[ti];
    std::optional<scene::ObjectIndex> target;
    if (const auto index = svc.mirror().FindObject(jobs[ti].object)) target = scene::ObjectIndex(*index);
    const double free_end = rec.touched ? rec.onset : rec.end;
    bool had_surprise = false, had_unexpected = false, had_missing = false, measured = false;
    for (const Reading& r : rec.readings) {
      Deliver(r, &svc);
      if (&r == &rec.readings.front()) svc.Reset();  // finger references: this touch's posture
      svc.TakeCycles(&cycles);
      for (const CycleOutput& c : cycles) {
        const double t = ToSeconds(c.stamp);
        if (t < rec.move_start - 1e-9) {
          had_surprise = had_unexpected = had_missing = false;
          continue;
        }
        if (!c.contacts.empty()) trace.contacts = true;
        if (!c.contacts.empty() && rec.touched && t >= rec.onset - 1e-9 && !trace.first_contact) trace.first_contact = t;
        if (target && !trace.predicted)
          for (const auto& pen : svc.penetrations())
            if (pen.object == *target) trace.predicted = t;
        const bool surprise = !c.surprises.empty();
        if (surprise && !had_surprise) {
          ++trace.onsets;
          if (t < free_end) ++trace.onsets_free;
          const double expected_from = rec.touched ? rec.onset : trace.predicted.value_or(std::numeric_limits<double>::infinity());
          if (t < expected_from - 1e-9) ++trace.onsets_before_expected;
        }
        had_surprise = surprise;
        bool unexpected = false, missing = false;
        for (const SurpriseEvent& e : c.surprises) (e.kind == SurpriseEvent::Kind::kUnexpected ? unexpected : missing) = true;
        if (unexpected && !had_unexpected) ++trace.onsets_unexpected;
        if (missing && !had_missing) ++trace.onsets_missing;
        had_unexpected = unexpected;
        had_missing = missing;
        for (const SurpriseEvent& e : c.surprises) {
          if (!trace.first_any) trace.first_any = t;
          if (e.kind == SurpriseEvent::Kind::kUnexpected && rec.touched && t >= rec.onset - 1e-9 && !trace.first_unexpected)
            trace.first_unexpected = t;
          if (e.kind == SurpriseEvent::Kind::kMissing && target && e.object == *target && trace.predicted && !trace.first_missing)
            trace.first_missing = t;
        }
        if (!rec.touch.dropped && !measured && t >= rec.stop - 1e-9) {
          Measure(svc, c.contacts, rec.touch.ground_truth_W, p.detect_radius, &trace.measured);
          measured = true;
        }
      }
    }
    if (target) {
      trace.belief = svc.ObjectPose(*target);  // in the world: the hand–eye offset is the robot's
    }
  }
  return traces;
}

// The rows: the fused row with the simulator, without and with refinement.
std::vector<RowConfig> Rows(const Setup& s) {
  RowConfig fused;
  fused.name = "All + Simulator (sampled)";
  fused.sources = s.service.sources;
  fused.simulator = "sampled";
  RowConfig refined = fused;
  refined.name = "All + Simulator + Refinement";
  refined.refine = true;
  return {fused, refined};
}

// Adds one seed's touches of a case to its pooled result. Surprises are the refining row's
// (the service as configured by default); ε and the depth posterior come from both.
void Score(const SurpriseScenarioConfig& experiment, int seed, const Setup& s,
           const std::vector<TouchJob>& jobs, const std::vector<Recording>& recs, const std::vector<TouchTrace>& fused,
           const std::vector<TouchTrace>& refined, SurpriseCaseResult* out, std::vector<TouchOutcome>* eps_fused,
           std::vector<TouchOutcome>* eps_refined) {
  const SurpriseCaseKind kind = out->kind;
  std::map<std::string, int> touches_of;  // per object, touches so far
  std::map<std::string, ObjectPoseTrack> tracks;
  double seed_fused = 0, seed_refined = 0;
  int n_fused = 0, n_refined = 0;
  for (std::size_t i = 0; i < recs.size(); ++i) {
    const auto note = [&](const std::string& text) {
      out->notes.push_back("seed " + std::to_string(seed) + " touch " + std::to_string(i) + ": " + text);
    };
    const Recording& rec = recs[i];
    if (!rec.simulated) {
      note(rec.touch.drop_reason);
      continue;
    }
    const TouchTrace& t = refined[i];
    const std::string& object = jobs[i].object;
    ++out->all_touches;
    out->free_time_s += std::max(0.0, (rec.touched ? rec.onset : rec.end) - rec.move_start);
    const int k = ++touches_of[object];
    out->onsets_unexpected += t.onsets_unexpected;
    out->onsets_missing += t.onsets_missing;
    switch (kind) {
      case SurpriseCaseKind::kUnexpected:
        out->false_onsets += t.onsets_before_expected;
        out->false_onsets_free += t.onsets_before_expected;
        if (!rec.touched) {
          note("never touched the object");
          break;
        }
        ++out->touches;
        if (t.first_contact) out->contact_delays_s.push_back(*t.first_contact - rec.onset);
        if (t.first_unexpected) {
          ++out->detected;
          out->delays_s.push_back(*t.first_unexpected - rec.onset);
        } else {
          note("no unexpected surprise");
        }
        break;
      case SurpriseCaseKind::kMissing:
        out->false_onsets += t.onsets_before_expected;
        out->false_onsets_free += t.onsets_before_expected;
        if (t.contacts) ++out->touches_with_contacts;
        if (rec.touched || !t.predicted) {
          note(rec.touched ? "touched something" : "the mirror never predicted a contact");
          break;
        }
        ++out->touches;
        if (t.first_missing) {
          ++out->detected;
          out->delays_s.push_back(*t.first_missing - *t.predicted);
        } else {
          note("no missing surprise (the mirror predicted a contact " + FixedText(*t.predicted - rec.move_start, 2) +
               " s after the motion began)");
        }
        break;
      case SurpriseCaseKind::kMoved:
        if (k == 1) {  // the first touch of the object: a surprise is expected
          ++out->touches;
          if (t.first_any) {
            ++out->detected;
            const double from = std::min(rec.touched ? rec.onset : std::numeric_limits<double>::infinity(),
                                         t.predicted.value_or(std::numeric_limits<double>::infinity()));
            if (std::isfinite(from)) out->delays_s.push_back(std::max(0.0, *t.first_any - from));
          }
        }
        break;
      case SurpriseCaseKind::kNormal:
        out->false_onsets += t.onsets;
        out->false_onsets_free += t.onsets_free;
        break;
    }
    // Pose tracks of the objects the mirror knows, when the case is about its estimate.
    if ((kind == SurpriseCaseKind::kMoved || kind == SurpriseCaseKind::kNormal) && t.belief && fused[i].belief) {
      const int o = FindObject(s.objects, object);
      ObjectPoseTrack& track = tracks[object];
      if (track.object.empty()) {
        track.seed = seed;
        track.object = object;
        track.before = ErrorOf(s.mirror_poses.at(object).X_WO, s.objects[o].X_WO);
      }
      ++track.touches;
      if (rec.touched) ++track.touches_felt;
      if (std::find(experiment.pose_after.begin(), experiment.pose_after.end(), k) != experiment.pose_after.end()) {
        track.refined.push_back(ErrorOf(t.belief->X_WO, s.objects[o].X_WO));
        track.depth.push_back(ErrorOf(fused[i].belief->X_WO, s.objects[o].X_WO));
        RefinementSample sample;
        const Eigen::Vector3d seen = CameraFrameOfTheMirror(s, rec) * s.objects[o].X_WO.translation();
        sample.camera_error = fused[i].belief->X_WO.translation() - seen;
        sample.refined_error = t.belief->X_WO.translation() - seen;
        sample.refined_covariance = t.belief->covariance.topLeftCorner<3, 3>();
        track.position.push_back(sample);
      }
    }
    if (!rec.touch.dropped) {
      const int regions = static_cast<int>(rec.touch.ground_truth_W.size());
      eps_fused->push_back({regions, &fused[i].measured});
      eps_refined->push_back({regions, &t.measured});
      ++out->measured;
      const double nan = std::numeric_limits<double>::quiet_NaN();
      out->touch_errors.push_back({seed, object, k, fused[i].measured.detected ? fused[i].measured.error_m : nan,
                                   t.measured.detected ? t.measured.error_m : nan});
      if (fused[i].measured.detected) seed_fused += fused[i].measured.error_m, ++n_fused;
      if (t.measured.detected) seed_refined += t.measured.error_m, ++n_refined;
    }
  }
  for (auto& [name, track] : tracks) out->objects.push_back(track);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  out->error_per_seed_m.emplace_back(n_fused ? seed_fused / n_fused : nan, n_refined ? seed_refined / n_refined : nan);
}

}  // namespace

SurpriseCaseKind ParseSurpriseCaseKind(const std::string& kind) {
  if (kind == "unexpected") return SurpriseCaseKind::kUnexpected;
  if (kind == "missing") return SurpriseCaseKind::kMissing;
  if (kind == "moved") return SurpriseCaseKind::kMoved;
  if (kind == "normal") return SurpriseCaseKind::kNormal;
  throw LoadError("got '" + kind + "', expected unexpected, missing, moved or normal");
}

SurpriseScenarioConfig LoadSurpriseScenario(const std::string& path) {
  SurpriseScenarioConfig c;
  ReadStrict(LoadYamlFile(path, "surprise scenario"), path, &c);
  CF_THROW_UNLESS(!c.base.empty(), path, ": base: expected the validation scenario the cases run on");
  if (std::filesystem::path(c.base).is_relative())
    c.base = (std::filesystem::absolute(path).parent_path() / c.base).lexically_normal().string();
  std::error_code ec;
  CF_THROW_UNLESS(std::filesystem::exists(c.base, ec), path, ": base: file not found: ", c.base);
  CF_THROW_UNLESS(!c.cases.empty(), path, ": cases: expected at least one case");
  CF_THROW_UNLESS(c.max_seeds >= 1, path, ": max_seeds: expected >= 1, got ", c.max_seeds);
  for (std::size_t i = 0; i < c.pose_after.size(); ++i)
    CF_THROW_UNLESS(c.pose_after[i] >= 1 && c.pose_after[i] <= 100 && (i == 0 || c.pose_after[i] > c.pose_after[i - 1]), path,
                    ": pose_after: expected increasing touch counts 1..100");
  for (std::size_t i = 0; i < c.cases.size(); ++i) {
    SurpriseCaseConfig& k = c.cases[i];
    const std::string key = "cases[" + std::to_string(i) + "]";
    CF_THROW_UNLESS(!k.name.empty(), path, ": ", key, ".name: expected a name");
    try {
      ParseSurpriseCaseKind(k.kind);
    } catch (const LoadError& e) {
      throw LoadError(path + ": " + key + ".kind: " + e.what());
    }
    PrepareTargets(path, key + ".targets", &k.targets);
    ValidateMirrorErrors(path, key + ".mirror_errors", k.mirror_errors);
  }
  return c;
}

SurpriseResults RunSurpriseExperiment(const SurpriseScenarioConfig& experiment, const SurpriseOptions& options) {
  const auto start = Clock::now();
  const ScenarioConfig base = LoadScenario(experiment.base);
  SurpriseResults results;
  results.scenario = experiment.name;
  results.seeds = options.seeds;
  results.pose_after = experiment.pose_after;
  results.jobs = options.jobs;
  for (const SurpriseCaseConfig& k : experiment.cases) {
    SurpriseCaseResult r;
    r.name = k.name;
    r.kind = ParseSurpriseCaseKind(k.kind);
    results.cases.push_back(r);
  }
  // ε pooled over the seeds: the traces must outlive the scoring.
  std::vector<std::vector<std::vector<TouchTrace>>> keep;
  std::vector<std::vector<TouchOutcome>> eps_fused(experiment.cases.size()), eps_refined(experiment.cases.size());
  const double steps = static_cast<double>(options.seeds.size() * experiment.cases.size());
  double done = 0;
  for (int seed : options.seeds) {
    for (std::size_t ci = 0; ci < experiment.cases.size(); ++ci) {
      const SurpriseCaseConfig& k = experiment.cases[ci];
      ScenarioConfig sc = base;
      sc.name = k.name;
      sc.targets = k.targets;
      sc.mirror_errors = k.mirror_errors;
      const Setup s = MakeSetup(sc, seed);
      const std::vector<TouchJob> jobs = MakeTouchJobs(sc);
      const int n = static_cast<int>(jobs.size());
      std::vector<Recording> recs(static_cast<std::size_t>(n));
      std::atomic<int> simulated{0};
      auto what = "seed " + std::to_string(seed) + ", " + k.name;
      ParallelFor(
          n, options.jobs,
          [&](int i) {
            recs[static_cast<std::size_t>(i)] = SimulateJob(s, jobs, i, seed);
            ++simulated;
          },
          [&] {
            if (options.progress) options.progress((done + 0.7 * simulated / std::max(1, n)) / steps, what + ": simulating touches");
          });
      const std::vector<RowConfig> rows = Rows(s);
      std::vector<std::vector<TouchTrace>> traces(rows.size());
      ParallelFor(
          static_cast<int>(rows.size()), options.jobs, [&](int r) { traces[static_cast<std::size_t>(r)] = Replay(s, rows[r], recs, jobs); },
          [&] {
            if (options.progress) options.progress((done + 0.85) / steps, what + ": replaying");
          });
      keep.push_back(std::move(traces));
      const auto& kept = keep.back();
      Score(experiment, seed, s, jobs, recs, kept[0], kept[1], &results.cases[ci], &eps_fused[ci], &eps_refined[ci]);
      done += 1;
    }
  }
  for (std::size_t ci = 0; ci < results.cases.size(); ++ci) {
    SurpriseCaseResult& r = results.cases[ci];
    RowResult a, b;
    SummarizeTouches(eps_fused[ci], base.protocol.detect_radius, kTopHitRadius, &a);
    SummarizeTouches(eps_refined[ci], base.protocol.detect_radius, kTopHitRadius, &b);
    r.detected_fused = a.detected;
    r.detected_refined = b.detected;
    r.error_fused_m = a.error_mean_m;
    r.error_refined_m = b.error_mean_m;
  }
  results.total_s = Seconds(start);
  return results;
}

}  // namespace contactfusion::predictor
