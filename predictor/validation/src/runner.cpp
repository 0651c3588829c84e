#include "contactfusion/validation/runner.hpp"
#include "contactfusion/validation/touch_metrics.hpp"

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

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point a) { return std::chrono::duration<double>(Clock::now() - a).count(); }
constexpr int kBackOffs = 2;         // times a start in contact is moved back
constexpr double kBackOff = 0.03;    // m each time
Timestamp At(double t) { return TimestampFromSeconds(t); }
constexpr double kTopHitRadius = 0.02;  // m: the strongest contact this close to a region is a hit



/// One touch as simulated: what happened and everything the sensors delivered.
struct Recording {
  TouchResult touch;
  bool simulated{false};  // false: dropped before moving (unreachable, starts in contact)
  double move_start{0}, onset{0}, stop{0}, end{0};  // s (absolute stamps)
  bool touched{false};
  std::vector<Reading> readings;
};

/// What every touch of a seed shares.
struct Setup {
  const ScenarioConfig* scenario{nullptr};
  scene::Robot robot;          // true
  scene::Robot mirror_robot;   // with the link-offset errors
  std::vector<scene::SceneObject> objects;  // true poses
  std::shared_ptr<const std::vector<std::string>> names;  // joint names of every joint reading
  ServiceConfig service;
  generators::GeneratorsConfig generators;
  double voxel_size{0.005};
  std::map<std::string, scene::PoseEstimate> mirror_poses;  // per target object
};

int FindObject(const std::vector<scene::SceneObject>& objects, const std::string& name) {
  for (std::size_t i = 0; i < objects.size(); ++i)
    if (objects[i].name == name) return static_cast<int>(i);
  return -1;
}

// The aim point in the object frame: the centre of its bounds, raised to `height` of the
// way up (the object's z; low on a short object the hand would hit the table first).
Eigen::Vector3d AimPoint(const scene::SceneObject& o, double height) {
  const Eigen::AlignedBox3d box = scene::Bounds(o.shapes);
  Eigen::Vector3d p = box.center();
  p.z() = box.min().z() + height * box.sizes().z();
  return p;
}

// The mirror's robot: every joint origin off by U(±e) per axis (a real robot's calibration).
scene::Robot PerturbRobot(scene::Robot robot, double e, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(-e, e);
  for (std::size_t j = 0; j < robot.model.joints().size(); ++j) {
    Eigen::Isometry3d X = robot.model.joints()[j].X_PJ;
    X.translation() += Eigen::Vector3d(u(*rng), u(*rng), u(*rng));
    robot.model.SetJointOrigin(static_cast<int>(j), X);
  }
  return robot;
}

scene::PoseEstimate NoisyPose(const Eigen::Isometry3d& X_true, const MirrorErrorConfig& e, std::mt19937_64* rng) {
  std::normal_distribution<double> n(0, 1);
  const double rot = e.object_rotation_sigma_deg * M_PI / 180;
  scene::PoseEstimate est;
  est.X_WO = X_true;
  est.X_WO.translation() += e.object_position_sigma * Eigen::Vector3d(n(*rng), n(*rng), n(*rng));
  const Eigen::Vector3d w = rot * Eigen::Vector3d(n(*rng), n(*rng), n(*rng));
  if (w.norm() > 0) est.X_WO.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() * X_true.linear();
  est.covariance.setZero();
  est.covariance.diagonal() << Eigen::Vector3d::Constant(e.object_position_sigma * e.object_position_sigma),
      Eigen::Vector3d::Constant(rot * rot);
  return est;
}

// Ground truth: Bullet's contact points grouped into regions (single linkage), each the
// force-weighted centroid of its points.
std::vector<Eigen::Vector3d> GroundTruth(const std::vector<scene::SimContact>& contacts, const ProtocolConfig& p) {
  std::vector<scene::SimContact> c;
  for (const auto& k : contacts)
    if (k.normal_force > 0) c.push_back(k);
  std::vector<int> label(c.size(), -1);
  int regions = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (label[i] >= 0) continue;
    std::vector<std::size_t> stack{i};
    label[i] = regions;
    while (!stack.empty()) {
      const std::size_t a = stack.back();
      stack.pop_back();
      for (std::size_t b = 0; b < c.size(); ++b)
        if (label[b] < 0 && (c[a].p_W - c[b].p_W).norm() <= p.region_distance) {
          label[b] = regions;
          stack.push_back(b);
        }
    }
    ++regions;
  }
  std::vector<Eigen::Vector3d> out;
  for (int r = 0; r < regions; ++r) {
    double f = 0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < c.size(); ++i)
      if (label[i] == r) {
        f += c[i].normal_force;
        sum += c[i].normal_force * c[i].p_W;
      }
    if (f >= p.min_region_force) out.push_back(sum / f);
  }
  return out;
}

// Damped-least-squares IK of the tool point along the approach; empty if unreachable.
std::vector<Eigen::VectorXd> PlanApproach(const Setup& s, const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                                          const Eigen::Vector3d& d, const Eigen::VectorXd& seed, const std::vector<bool>& arm) {
  const ProtocolConfig& p = s.scenario->protocol;
  const scene::RobotModel& m = s.robot.model;
  scene::IkTarget target;
  target.link = *m.FindLink(p.tool_link);
  target.p_L = p.tool_point;
  const Eigen::Vector3d up = std::abs(d.z()) > 0.95 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d x0 = (up - up.dot(d) * d).normalized();
  const int steps = std::max(2, static_cast<int>(std::ceil((to - from).norm() / 0.002)));
  for (int roll = 0; roll < 4; ++roll) {
    const Eigen::Vector3d x = Eigen::AngleAxisd(roll * M_PI / 2, d) * x0;
    target.R_WL.col(0) = x;
    target.R_WL.col(1) = d.cross(x);
    target.R_WL.col(2) = d;
    std::vector<Eigen::VectorXd> path;
    Eigen::VectorXd q = seed;
    for (int i = 0; i <= steps; ++i) {
      target.p_W = from + (to - from) * (static_cast<double>(i) / steps);
      const scene::IkResult r = scene::SolveIk(m, s.robot.X_WB, target, &q, arm, i == 0 ? 300 : 60);
      if (!r.converged) break;
      path.push_back(q);
    }
    if (static_cast<int>(path.size()) == steps + 1) return path;
  }
  return {};
}

Recording SimulateTouch(const Setup& s, const std::string& object, int direction, const Eigen::Vector3d& d,
                        double aim_height, std::uint64_t seed, double t0) {
  const ScenarioConfig& sc = *s.scenario;
  const ProtocolConfig& p = sc.protocol;
  const scene::RobotModel& m = s.robot.model;
  Recording rec;
  rec.touch.object = object;
  rec.touch.direction = direction;
  rec.touch.approach_W = d;
  rec.move_start = rec.onset = rec.stop = rec.end = t0;
  const int o = FindObject(s.objects, object);
  // Aim where the mirror believes the object is: the surface its centre shows along d.
  const scene::PoseEstimate& believed = s.mirror_poses.at(object);
  scene::RayCaster aim;
  aim.AddObject(object, s.objects[o].shapes, believed.X_WO);
  const Eigen::Vector3d centre = believed.X_WO * AimPoint(s.objects[o], aim_height);
  const scene::RayHit hit = aim.Cast(centre - d, centre);
  const Eigen::Vector3d surface = hit.hit ? hit.p_W : centre;

  Eigen::VectorXd seed_q = Eigen::VectorXd::Zero(m.num_positions());
  std::vector<bool> arm(static_cast<std::size_t>(m.num_positions()), true);
  const std::vector<int> hand = scene::Subtree(m, s.robot.force_torque->first);
  for (int i = 0; i < m.num_positions(); ++i) {
    const scene::Joint& j = m.joints()[m.position_joints()[i]];
    if (std::find(hand.begin(), hand.end(), j.child_link) != hand.end()) arm[i] = false;
    if (auto it = p.posture.find(j.name); it != p.posture.end()) seed_q[i] = it->second;
    if (auto it = p.home.find(j.name); it != p.home.end()) seed_q[i] = it->second;
  }
  // Back off when the object is nearer than the standoff (the mirror's error is 2 cm σ):
  // a real robot would start further away.
  std::vector<Eigen::VectorXd> path;
  std::unique_ptr<scene::SimulatedWorld> world_ptr;
  double standoff = p.standoff;
  for (int attempt = 0; attempt <= kBackOffs; ++attempt, standoff += kBackOff) {
    path = PlanApproach(s, surface - standoff * d, surface + p.overshoot * d, d, seed_q, arm);
    if (path.empty()) {
      rec.touch.dropped = true;
      rec.touch.drop_reason = "unreachable: no IK solution along the approach";
      return rec;
    }
    world_ptr = std::make_unique<scene::SimulatedWorld>(s.robot, s.objects);
    world_ptr->Reset(path.front());
    world_ptr->SetStiffnessPoint(*m.FindLink(p.tool_link), p.tool_point);
    world_ptr->Step();
    const std::vector<scene::SimContact> initial = world_ptr->Contacts();
    if (initial.empty()) break;
    if (attempt == kBackOffs) {
      rec.touch.dropped = true;
      rec.touch.drop_reason = "starts in contact with " + s.objects[initial.front().object].name + " (link " +
                              m.links()[initial.front().link].name + ") even backed off by " +
                              std::to_string(static_cast<int>(kBackOffs * kBackOff * 100)) + " cm";
      return rec;
    }
  }
  scene::SimulatedWorld& world = *world_ptr;
  SensorModels sensors(world, sc.noise, seed);
  rec.simulated = true;
  // The robot's own detector: the F/T generator on its (mirror) model and noisy readings.
  generators::HandModel hand_model(s.mirror_robot, s.voxel_size);
  const fusion::VoxelGrid grid(s.voxel_size);
  generators::ForceTorqueGenerator detector(&hand_model, s.generators.force_torque, grid);
  scene::KinematicsData measured(s.mirror_robot.model);
  fusion::HypothesisBatch batch;
  std::vector<std::string> names;
  std::vector<double> q;
  std::vector<std::pair<double, std::shared_ptr<const generators::DepthImage>>> in_flight;  // delivery time, image

  const double dt = scene::SimulatedWorldConfig{}.dt;  // the world's step: the F/T rate
  const double path_length = standoff + p.overshoot;
  const double segment = path_length / static_cast<double>(path.size() - 1);
  double travelled = 0, next_tactile = 0, next_depth = 0, stop_at = -1;
  bool tared = false;
  rec.move_start = t0 + p.settle;
  const std::size_t max_steps = static_cast<std::size_t>((p.settle + path_length / p.speed + p.hold) / dt) + 10;
  for (std::size_t k = 0; k < max_steps; ++k) {
    const double t = static_cast<double>(k + 1) * dt;  // after this step
    const bool moving = t > p.settle && stop_at < 0;
    if (moving) travelled = std::min(path_length, travelled + p.speed * dt);
    const double f = travelled / segment;
    const std::size_t i = std::min(static_cast<std::size_t>(f), path.size() - 2);
    world.SetTarget(path[i] + (f - static_cast<double>(i)) * (path[i + 1] - path[i]));
    world.Step();
    const Timestamp stamp = At(t0 + t);
    sensors.Encoders(&names, &q);
    Reading joints;
    joints.kind = Reading::Kind::kJointState;
    joints.stamp = stamp;
    joints.joint_names = s.names;
    joints.joint_positions = q;
    rec.readings.push_back(std::move(joints));
    Eigen::VectorXd qm = Eigen::Map<const Eigen::VectorXd>(q.data(), static_cast<Eigen::Index>(q.size()));
    scene::ForwardKinematics(s.mirror_robot.model, s.mirror_robot.X_WB, qm, &measured);
    Reading wrench;
    wrench.kind = Reading::Kind::kWrench;
    wrench.stamp = stamp;
    wrench.wrench = sensors.Wrench(stamp, dt);
    if (!tared && t >= p.settle) {  // at rest: the F/T bias is taken here
      detector.Tare(wrench.wrench, measured);
      Reading tare;
      tare.kind = Reading::Kind::kTare;
      tare.stamp = stamp;
      rec.readings.push_back(tare);
      tared = true;
    }
    const bool detected = tared && !detector.Generate(wrench.wrench, measured, &batch) && !batch.hypotheses.empty();
    rec.readings.push_back(std::move(wrench));
    if (!rec.touched && !world.Contacts().empty()) {
      rec.touched = true;
      rec.onset = t0 + t;
    }
    if (t + 1e-9 >= next_tactile) {
      Reading r;
      r.kind = Reading::Kind::kTactile;
      r.stamp = stamp;
      r.tactile = sensors.Tactile(stamp);
      rec.readings.push_back(std::move(r));
      next_tactile += 1.0 / sc.noise.tactile_rate;
    }
    if (s.robot.depth_camera && sc.noise.depth_rate > 0 && t + 1e-9 >= next_depth) {
      in_flight.emplace_back(t + sc.noise.depth_delay, std::make_shared<generators::DepthImage>(sensors.Depth(stamp)));
      next_depth += 1.0 / sc.noise.depth_rate;
    }
    while (!in_flight.empty() && in_flight.front().first <= t + 1e-9) {
      Reading r;
      r.kind = Reading::Kind::kDepth;
      r.stamp = in_flight.front().second->stamp;  // capture time; delivered late
      r.depth = in_flight.front().second;
      rec.readings.push_back(std::move(r));
      in_flight.erase(in_flight.begin());
    }
    if (moving && detected) {
      stop_at = t;
      rec.stop = t0 + t;
      rec.touch.stop_time_s = t - p.settle;
      rec.touch.ground_truth_W = GroundTruth(world.Contacts(), p);
    }
    if (stop_at >= 0 && t >= stop_at + p.hold) break;
    if (stop_at < 0 && travelled >= path_length) break;  // passed the object: never detected
  }
  rec.end = ToSeconds(rec.readings.back().stamp);
  if (stop_at < 0) {
    rec.touch.dropped = true;
    rec.touch.drop_reason = rec.touched ? "touched, but the F/T detector never fired" : "never touched";
  } else if (rec.touch.ground_truth_W.empty()) {
    rec.touch.dropped = true;
    rec.touch.drop_reason = "detected without a ground-truth contact (a false stop)";
  }
  return rec;
}

// Everything a seed's touches share: the worlds (true and mirrored) and the service's settings.
Setup MakeSetup(const ScenarioConfig& sc, int seed) {
  Setup s;
  s.scenario = &sc;
  s.robot = LoadRobot(sc.robot);
  s.objects = LoadObjects(sc.objects);
  s.names = std::make_shared<const std::vector<std::string>>(s.robot.model.PositionNames());
  ReadStrict(LoadYamlFile(sc.service, "service configuration"), sc.service, &s.service);
  const std::filesystem::path service_dir = std::filesystem::path(sc.service).parent_path();
  if (!s.service.generators.empty()) s.generators = LoadGeneratorsConfig((service_dir / s.service.generators).string());
  CF_THROW_UNLESS(s.robot.force_torque.has_value(), sc.robot, ": the validation needs a force_torque sensor");
  CF_THROW_UNLESS(s.robot.model.FindLink(sc.protocol.tool_link).has_value(), "protocol.tool_link: no link '",
                  sc.protocol.tool_link, "' in ", sc.robot);
  std::mt19937_64 rng(static_cast<std::uint64_t>(seed) * 0x9E3779B97F4A7C15ull + 17);
  s.mirror_robot = PerturbRobot(s.robot, sc.mirror_errors.link_offset, &rng);
  for (const TouchTargetConfig& t : sc.targets) {
    const int o = FindObject(s.objects, t.object);
    CF_THROW_UNLESS(o >= 0, "targets: no object '", t.object, "' in ", sc.objects);
    s.mirror_poses[t.object] = NoisyPose(s.objects[o].X_WO, sc.mirror_errors, &rng);
  }
  return s;
}

// The touches, in a fixed order.
struct TouchJob {
  std::string object;
  int direction;
  Eigen::Vector3d d;
  double aim_height;
};
std::vector<TouchJob> MakeTouchJobs(const ScenarioConfig& sc) {
  std::vector<TouchJob> jobs;
  for (const TouchTargetConfig& t : sc.targets)
    for (std::size_t k = 0; k < t.approaches.size(); ++k)
      jobs.push_back({t.object, static_cast<int>(k), t.approaches[k], t.aim_height.value_or(sc.protocol.aim_height)});
  return jobs;
}

// Touch i of the seed, in its own time slot (long enough for the longest touch).
Recording SimulateJob(const Setup& s, const std::vector<TouchJob>& jobs, int i, int seed) {
  const ProtocolConfig& p = s.scenario->protocol;
  const double slot = p.settle + (p.standoff + kBackOffs * kBackOff + p.overshoot) / p.speed + p.hold + p.gap;
  const std::uint64_t touch_seed = static_cast<std::uint64_t>(seed) * 1000003ull + static_cast<std::uint64_t>(i);
  const TouchJob& j = jobs[static_cast<std::size_t>(i)];
  return SimulateTouch(s, j.object, j.direction, j.d, j.aim_height, touch_seed, 1.0 + i * slot);
}

struct RowRun {
  std::vector<TouchRowResult> touches;
  double false_contacts{0}, free_time{0};
  std::vector<TouchView> views;
};

bool AnyNear(const std::vector<AttributedContact>& contacts, const std::vector<Eigen::Vector3d>& regions, double radius) {
  for (const AttributedContact& a : contacts)
    for (const Eigen::Vector3d& g : regions)
      if ((a.contact.centroid_W - g).norm() < radius) return true;
  return false;
}

// One touch's figures at its measuring cycle: every contact kept, matched with the regions.
void Measure(const PredictionService& svc, const std::vector<AttributedContact>& contacts,
             const std::vector<Eigen::Vector3d>& regions, double radius, TouchRowResult* result) {
  result->measured = true;
  for (const AttributedContact& a : contacts) {
    ReportedContact r;
    r.centroid_W = a.contact.centroid_W;
    r.sigma_m = a.contact.sigma_m;
    r.total_likelihood = a.contact.total_likelihood;
    r.peak_likelihood = a.contact.peak_likelihood;
    r.confidence = a.confidence;
    r.features = a.features;
    for (fusion::SourceId id : a.contact.sources) r.sources.emplace_back(svc.SourceName(id));
    if (a.link) r.link = svc.mirror().model().links()[a.link->value()].name;
    result->contacts.push_back(std::move(r));
  }
  ScoreTouch(regions, radius, result);
}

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
  ServiceOverrides o;
  o.robot = s.mirror_robot;
  o.config = s.service;
  if (row.paper_method || keep_all) o.config->min_confidence = 0.0;
  if (row.paper_method) o.config->require_felt = o.config->keep_strongest = false;
  o.config->sources = row.sources;
  o.config->simulator = row.simulator;
  o.config->refine = row.refine;
  o.generators = s.generators;
  o.objects = s.objects;  // the mirror knows the world's objects; their poses come noisy (OnObjectPose)
  o.generators->force_torque.method =
      row.force_method == "paper_lines" ? generators::ForceTorqueMethod::kPaperLines : generators::ForceTorqueMethod::kLineOfAction;
  PredictionService svc(LoadServiceSetup(s.scenario->service, std::move(o)));
  const ProtocolConfig& p = s.scenario->protocol;
  RowRun run;
  run.touches.resize(recs.size());
  std::vector<CycleOutput> cycles;
  bool poses_sent = false;
  for (std::size_t ti = 0; ti < recs.size(); ++ti) {
    const Recording& rec = recs[ti];
    if (!rec.simulated) continue;
    if (!poses_sent) {
      for (const auto& [name, pose] : s.mirror_poses) {
        scene::PoseEstimate e = pose;
        e.stamp = rec.readings.front().stamp;
        svc.OnObjectPose(name, e);
      }
      poses_sent = true;
    }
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

// Runs f(i) for i in [0, n) on `jobs` threads; the first exception is rethrown.
template <class F>
void ParallelFor(int n, int jobs, F&& f, const std::function<void()>& tick) {
  std::atomic<int> next{0}, done{0};
  std::exception_ptr error;
  std::mutex mutex;
  auto worker = [&] {
    for (int i = next++; i < n; i = next++) {
      try {
        f(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
      }
      ++done;
    }
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < std::max(1, std::min(jobs, n)); ++j) threads.emplace_back(worker);
  // The calling thread works too and reports progress between its items.
  std::thread main_worker(worker);
  int reported = 0;
  while (done < n) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (done != reported && tick) {
      reported = done;
      tick();
    }
  }
  main_worker.join();
  for (auto& t : threads) t.join();
  if (tick) tick();
  if (error) std::rethrow_exception(error);
  (void)done.load();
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
