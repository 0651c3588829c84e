#include "touch_simulation.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

#include "contactfusion/common/error.hpp"
#include "contactfusion/common/yaml_file.hpp"
#include "contactfusion/generators/hand_model.hpp"
#include "contactfusion/io/generators_config_yaml.hpp"
#include "contactfusion/io/service_config_yaml.hpp"
#include "contactfusion/io/robot_config_yaml.hpp"
#include "contactfusion/io/scene_config_yaml.hpp"
#include "contactfusion/scene/ray_caster.hpp"
#include "contactfusion/sim/inverse_kinematics.hpp"
#include "contactfusion/sim/simulated_world.hpp"
#include "contactfusion/validation/touch_metrics.hpp"

namespace contactfusion::predictor::touch_simulation {
namespace {
Timestamp At(double t) { return TimestampFromSeconds(t); }

// The aim point in the object frame: the centre of its bounds, raised to `height` of the
// way up (the object's z; low on a short object the hand would hit the table first).
Eigen::Vector3d AimPoint(const scene::SceneObject& o, double height) {
  const Eigen::AlignedBox3d box = scene::Bounds(o.shapes);
  Eigen::Vector3d p = box.center();
  p.z() = box.min().z() + height * box.sizes().z();
  return p;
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
  // Aim where the mirror believes the object is (where it is, when the mirror does not know
  // it: the hand's path crosses it): the surface its centre shows along d.
  const scene::SceneObject& target = s.aims.at(object);
  scene::RayCaster aim;
  aim.AddObject(object, target.shapes, target.X_WO);
  const Eigen::Vector3d centre = target.X_WO * AimPoint(target, aim_height);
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

}  // namespace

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

int FindObject(const std::vector<scene::SceneObject>& objects, const std::string& name) {
  for (std::size_t i = 0; i < objects.size(); ++i)
    if (objects[i].name == name) return static_cast<int>(i);
  return -1;
}

// Everything a seed's touches share: the worlds (true and mirrored) and the service's settings.
Setup MakeSetup(const ScenarioConfig& sc, int seed) {
  Setup s;
  s.scenario = &sc;
  s.robot = LoadRobot(sc.robot);
  const std::vector<scene::SceneObject> all = LoadObjects(sc.objects);
  const MirrorErrorConfig& e = sc.mirror_errors;
  auto listed = [](const std::vector<std::string>& names, const std::string& name) {
    return std::find(names.begin(), names.end(), name) != names.end();
  };
  for (const auto* names : {&e.unknown_to_mirror, &e.absent_from_world, &e.moved})
    for (const std::string& name : *names)
      CF_THROW_UNLESS(FindObject(all, name) >= 0, "mirror_errors: no object '", name, "' in ", sc.objects);
  for (const scene::SceneObject& o : all) {
    if (!listed(e.absent_from_world, o.name)) s.objects.push_back(o);
    if (!listed(e.unknown_to_mirror, o.name)) s.mirror_objects.push_back(o);
  }
  s.names = std::make_shared<const std::vector<std::string>>(s.robot.model.PositionNames());
  ReadStrict(LoadYamlFile(sc.service, "service configuration"), sc.service, &s.service);
  const std::filesystem::path service_dir = std::filesystem::path(sc.service).parent_path();
  if (!s.service.generators.empty()) s.generators = LoadGeneratorsConfig((service_dir / s.service.generators).string());
  CF_THROW_UNLESS(s.robot.force_torque.has_value(), sc.robot, ": the validation needs a force_torque sensor");
  CF_THROW_UNLESS(s.robot.model.FindLink(sc.protocol.tool_link).has_value(), "protocol.tool_link: no link '",
                  sc.protocol.tool_link, "' in ", sc.robot);
  std::mt19937_64 rng(static_cast<std::uint64_t>(seed) * 0x9E3779B97F4A7C15ull + 17);
  s.mirror_robot = PerturbRobot(s.robot, e.link_offset, &rng);
  for (const TouchTargetConfig& t : sc.targets) {
    const int o = FindObject(all, t.object);
    CF_THROW_UNLESS(o >= 0, "targets: no object '", t.object, "' in ", sc.objects);
    if (s.aims.count(t.object)) continue;
    // Drawn for every target, so each object's error is the same whatever else the case changes.
    scene::PoseEstimate believed = NoisyPose(all[o].X_WO, e, &rng);
    if (listed(e.moved, t.object)) {  // a horizontal offset beyond the noise, in a uniform direction
      std::uniform_real_distribution<double> angle(-M_PI, M_PI), distance(e.moved_min, e.moved_max);
      const double a = angle(rng), r = distance(rng);
      believed.X_WO.translation() = all[o].X_WO.translation() + r * Eigen::Vector3d(std::cos(a), std::sin(a), 0);
    }
    scene::SceneObject aim = all[o];
    if (listed(e.unknown_to_mirror, t.object)) {
      aim.X_WO = all[o].X_WO;  // the hand's path crosses where it really is
    } else {
      aim.X_WO = believed.X_WO;
      s.mirror_poses[t.object] = believed;
    }
    s.aims[t.object] = aim;
  }
  return s;
}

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

std::unique_ptr<PredictionService> MakeRowService(const Setup& s, const RowConfig& row, bool keep_all) {
  ServiceOverrides o;
  o.robot = s.mirror_robot;
  o.config = s.service;
  if (row.paper_method || keep_all) o.config->min_confidence = 0.0;
  if (row.paper_method) o.config->require_felt = o.config->keep_strongest = false;
  o.config->sources = row.sources;
  o.config->simulator = row.simulator;
  o.config->refine = row.refine;
  o.generators = s.generators;
  o.objects = s.mirror_objects;  // their poses come noisy (SendMirrorPoses)
  o.generators->force_torque.method =
      row.force_method == "paper_lines" ? generators::ForceTorqueMethod::kPaperLines : generators::ForceTorqueMethod::kLineOfAction;
  return std::make_unique<PredictionService>(LoadServiceSetup(s.scenario->service, std::move(o)));
}

void SendMirrorPoses(const Setup& s, Timestamp stamp, PredictionService* svc) {
  for (const auto& [name, pose] : s.mirror_poses) {
    scene::PoseEstimate e = pose;
    e.stamp = stamp;
    svc->OnObjectPose(name, e);
  }
}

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

}  // namespace contactfusion::predictor::touch_simulation
