#include "contactfusion/validation/grasp_experiment.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <random>
#include <set>

#include "contactfusion/common/error.hpp"
#include "contactfusion/common/yaml_file.hpp"
#include "contactfusion/sim/inverse_kinematics.hpp"
#include "contactfusion/sim/simulated_world.hpp"
#include "contactfusion/validation/touch_metrics.hpp"
#include "touch_simulation.hpp"

namespace contactfusion::predictor {
namespace ts = touch_simulation;
namespace {

constexpr double kViewPeriod = 0.02;  // s between the view's samples
constexpr double kT0 = 1.0;           // s: the stamp of a trial's first step

Timestamp At(double t) { return TimestampFromSeconds(kT0 + t); }

// The validation's scenario with what a seed's setup needs (the robot, the worlds, the service).
ScenarioConfig AsTouchScenario(const GraspScenarioConfig& g) {
  ScenarioConfig v;
  v.name = g.name;
  v.robot = g.robot;
  v.objects = g.objects;
  v.service = g.service;
  v.noise = g.noise;
  v.mirror_errors = g.mirror_errors;
  v.protocol.tool_link = g.controller.palm_link;
  TouchTargetConfig t;
  t.object = g.object.name;
  t.approaches = {g.approach};
  v.targets = {t};
  return v;
}

// One trial's draw, the same for every controller: where the object really is, what the
// perception believes, the sensors' seed.
struct TrialDraw {
  Eigen::Isometry3d X_true{Eigen::Isometry3d::Identity()};
  scene::PoseEstimate believed;
  std::uint64_t sensor_seed{0};
};

TrialDraw Draw(const GraspScenarioConfig& sc, const scene::SceneObject& object, int seed, int trial) {
  std::mt19937_64 rng(static_cast<std::uint64_t>(seed) * 0x9E3779B97F4A7C15ull + 1000003ull * static_cast<std::uint64_t>(trial) + 29);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Vector3d d = Eigen::Vector3d(sc.approach.x(), sc.approach.y(), 0).normalized();
  const Eigen::Vector3d lateral = Eigen::Vector3d::UnitZ().cross(d);
  TrialDraw draw;
  draw.X_true = object.X_WO;
  draw.X_true.translation() += sc.object.lateral * u(rng) * lateral + sc.object.depth * u(rng) * d;
  draw.believed = ts::NoisyPose(draw.X_true, sc.mirror_errors, &rng);
  std::uniform_real_distribution<double> off(sc.object.off_centre[0], sc.object.off_centre[1]);
  const double side = u(rng) < 0 ? -1.0 : 1.0;
  draw.believed.X_WO.translation() += side * off(rng) * lateral;
  draw.sensor_seed = rng();
  return draw;
}

// The controller's belief: the object's vertical axis at the grasp height, its radius.
grasp::GraspTarget TargetFrom(const GraspScenarioConfig& sc, const scene::SceneObject& object, const Eigen::Isometry3d& X_WO) {
  const Eigen::AlignedBox3d box = scene::Bounds(object.shapes);
  Eigen::Vector3d c = box.center();
  c.z() = box.min().z() + sc.object.grasp_height;
  grasp::GraspTarget t;
  t.centre_W = X_WO * c;
  t.radius = 0.5 * std::max(box.sizes().x(), box.sizes().y());
  t.approach_W = sc.approach;
  return t;
}

bool NeedsDepth(const GraspControllerRow& row) {
  return row.simulator != "off" || std::find(row.sources.begin(), row.sources.end(), "range") != row.sources.end();
}

// The robot's joints the primitive drives: the arm (by inverse kinematics) and the fingers.
struct Joints {
  std::vector<bool> arm;      // per position: moved by the IK
  std::vector<int> actuated;  // per finger: position index
  std::vector<int> coupled;   // per finger: position index or -1
  int palm{-1};
};

Joints FindJoints(const scene::Robot& robot, const grasp::GraspControllerConfig& c, const std::string& where) {
  const scene::RobotModel& m = robot.model;
  Joints j;
  const auto palm = m.FindLink(c.palm_link);
  CF_THROW_UNLESS(palm.has_value(), where, ": controller.palm_link: no link '", c.palm_link, "' in the robot");
  j.palm = *palm;
  j.arm.assign(static_cast<std::size_t>(m.num_positions()), true);
  const std::vector<int> hand = scene::Subtree(m, robot.force_torque->first);
  for (int i = 0; i < m.num_positions(); ++i)
    if (std::find(hand.begin(), hand.end(), m.joints()[m.position_joints()[i]].child_link) != hand.end()) j.arm[i] = false;
  auto position_of = [&](const std::string& name, const std::string& key) {
    for (int i = 0; i < m.num_positions(); ++i)
      if (m.joints()[m.position_joints()[i]].name == name) return i;
    CF_THROW_UNLESS(false, where, ": ", key, ": no movable joint '", name, "' in the robot");
    return -1;
  };
  for (std::size_t f = 0; f < c.fingers.size(); ++f) {
    const std::string key = "controller.fingers[" + std::to_string(f) + "]";
    j.actuated.push_back(position_of(c.fingers[f].joint, key + ".joint"));
    j.coupled.push_back(c.fingers[f].coupled.empty() ? -1 : position_of(c.fingers[f].coupled, key + ".coupled"));
  }
  return j;
}

// The arm's joint set point that puts the palm at X_WP (the robot's own, mirror, model).
bool SolveArm(const scene::Robot& robot, const Joints& j, const Eigen::Isometry3d& X_WP, Eigen::VectorXd* q, int iterations) {
  scene::IkTarget target;
  target.link = j.palm;
  target.p_W = X_WP.translation();
  target.R_WL = X_WP.linear();
  return scene::SolveIk(robot.model, robot.X_WB, target, q, j.arm, iterations).converged;
}

void ApplyFingers(const Joints& j, const grasp::GraspCommand& c, Eigen::VectorXd* q) {
  for (std::size_t f = 0; f < j.actuated.size(); ++f) {
    (*q)[j.actuated[f]] = c.actuated[f];
    if (j.coupled[f] >= 0) (*q)[j.coupled[f]] = c.coupled[f];
  }
}

// The experiment's feed: the service in-process, each reading handed to it at once.
class ServiceFeed : public GraspContactFeed {
 public:
  ServiceFeed(const ts::Setup& s, const GraspControllerRow& row, const std::string& object) {
    RowConfig r;
    r.name = row.name;
    r.sources = row.sources;
    r.simulator = row.simulator;
    r.refine = row.refine;
    svc_ = ts::MakeRowService(s, r, false);
    if (const auto o = svc_->mirror().FindObject(object)) object_ = scene::ObjectIndex(*o);
  }
  void Deliver(const Reading& reading) override { predictor::Deliver(reading, svc_.get()); }
  void Latest(const scene::KinematicsData&, std::vector<AttributedContact>* out) override {
    svc_->TakeCycles(&cycles_);
    if (!cycles_.empty()) latest_ = cycles_.back().contacts;
    *out = latest_;
  }
  std::optional<Eigen::Vector3d> Believed() const override {
    if (!object_) return std::nullopt;
    return Eigen::Vector3d(svc_->ObjectBelief(*object_).X_WO.translation());
  }

 private:
  std::unique_ptr<PredictionService> svc_;
  std::optional<scene::ObjectIndex> object_;
  std::vector<CycleOutput> cycles_;
  std::vector<AttributedContact> latest_;
};

struct TrialRun {
  GraspOutcome outcome;
  std::optional<GraspView> view;
  double cpu_s{0};
};

// One controller on one trial, from the start pose to the end of the hold (or a failure).
TrialRun SimulateTrial(const ts::Setup& s, const GraspScenarioConfig& sc, const GraspControllerRow& row, const TrialDraw& draw,
                       int object, bool keep_view, GraspContactFeed* feed, const std::function<void(double)>& pace) {
  const auto started = ts::Clock::now();
  TrialRun run;
  GraspOutcome& out = run.outcome;
  const Joints joints = FindJoints(s.mirror_robot, sc.controller, sc.name);
  std::vector<scene::SceneObject> objects = s.objects;
  objects[static_cast<std::size_t>(object)].X_WO = draw.X_true;
  scene::SimulatedWorldConfig wc;
  wc.dynamic_objects.push_back({sc.object.name, sc.object.mass, sc.object.friction, sc.object.grip_friction});
  scene::SimulatedWorld world(s.robot, objects, wc);
  SensorModels sensors(world, sc.noise, draw.sensor_seed);
  const grasp::GraspTarget target = TargetFrom(sc, objects[static_cast<std::size_t>(object)], draw.believed.X_WO);
  grasp::GraspController controller(sc.controller, target, row.contacts);

  // The start: the palm where the primitive begins, the fingers open, the arm by IK.
  const scene::RobotModel& m = s.robot.model;
  Eigen::VectorXd q_target = Eigen::VectorXd::Zero(m.num_positions());
  for (int i = 0; i < m.num_positions(); ++i)
    if (auto it = sc.home.find(m.joints()[m.position_joints()[i]].name); it != sc.home.end()) q_target[i] = it->second;
  ApplyFingers(joints, controller.Start(), &q_target);
  if (!SolveArm(s.mirror_robot, joints, controller.Start().X_WP, &q_target, 500)) {
    out.failure = "unreachable: no IK solution at the start";
    return run;
  }
  world.Reset(q_target);
  world.SetStiffnessPoint(joints.palm, sc.controller.grasp_point);
  world.Step();
  if (!world.Contacts().empty()) {
    out.failure = "starts in contact";
    return run;
  }

  if (feed) {  // perception's estimate, once, at the start
    Reading pose;
    pose.kind = Reading::Kind::kObjectPose;
    pose.stamp = At(0);
    pose.object = sc.object.name;
    pose.object_pose = draw.believed;
    pose.object_pose.stamp = pose.stamp;
    feed->Deliver(pose);
  }
  const bool depth = feed && NeedsDepth(row) && s.robot.depth_camera && sc.noise.depth_rate > 0;
  const double dt = scene::SimulatedWorldConfig{}.dt;
  scene::KinematicsData measured(s.mirror_robot.model);
  std::vector<std::string> names;
  std::vector<double> q;
  std::vector<double> fingers(joints.actuated.size());
  std::vector<AttributedContact> contacts;
  const std::vector<AttributedContact> none;
  std::vector<std::pair<double, std::shared_ptr<const generators::DepthImage>>> in_flight;
  double next_tactile = 0, next_depth = 0, next_ik = 0, next_view = 0;
  bool tared = false;
  Eigen::Vector3d object_start = world.ObjectPose(object).translation();
  Eigen::Vector3d held_at = Eigen::Vector3d::Zero();
  bool pushed_measured = false, hold_started = false;
  std::vector<bool> acted_real;  // per contact acted on: was the hand touching anything then
  if (keep_view) {
    run.view.emplace();
    run.view->controller = row.name;
  }
  const std::size_t steps = static_cast<std::size_t>(std::ceil((sc.settle + sc.max_time) / dt));
  for (std::size_t k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k + 1) * dt;
    if (pace) pace(t);
    world.SetTarget(q_target);
    world.Step();
    const Timestamp stamp = At(t);
    sensors.Encoders(&names, &q);
    const generators::WrenchReading wrench = sensors.Wrench(stamp, dt);
    Eigen::VectorXd qm = Eigen::Map<const Eigen::VectorXd>(q.data(), static_cast<Eigen::Index>(q.size()));
    scene::ForwardKinematics(s.mirror_robot.model, s.mirror_robot.X_WB, qm, &measured);
    const Eigen::Isometry3d X_WP = measured.X_WL[static_cast<std::size_t>(joints.palm)];
    for (std::size_t f = 0; f < fingers.size(); ++f) fingers[f] = q[static_cast<std::size_t>(joints.actuated[f])];
    // The service watches until the hand closes: the primitive reads no contact after that.
    if (feed && controller.closing_since() < 0) {
      Reading r;
      r.kind = Reading::Kind::kJointState;
      r.stamp = stamp;
      r.joint_names = s.names;
      r.joint_positions = q;
      feed->Deliver(r);
      if (!tared && t >= sc.settle) {
        Reading tare;
        tare.kind = Reading::Kind::kTare;
        tare.stamp = stamp;
        feed->Deliver(tare);
        tared = true;
      }
      Reading w;
      w.kind = Reading::Kind::kWrench;
      w.stamp = stamp;
      w.wrench = wrench;
      feed->Deliver(w);
      if (t + 1e-9 >= next_tactile) {
        Reading tactile;
        tactile.kind = Reading::Kind::kTactile;
        tactile.stamp = stamp;
        tactile.tactile = sensors.Tactile(stamp);
        feed->Deliver(tactile);
        next_tactile += 1.0 / sc.noise.tactile_rate;
      }
      if (depth && t + 1e-9 >= next_depth) {
        in_flight.emplace_back(t + sc.noise.depth_delay, std::make_shared<generators::DepthImage>(sensors.Depth(stamp)));
        next_depth += 1.0 / sc.noise.depth_rate;
      }
      while (!in_flight.empty() && in_flight.front().first <= t + 1e-9) {
        Reading image;
        image.kind = Reading::Kind::kDepth;
        image.stamp = in_flight.front().second->stamp;  // capture time; delivered late
        image.depth = in_flight.front().second;
        feed->Deliver(image);
        in_flight.erase(in_flight.begin());
      }
      feed->Latest(measured, &contacts);
    }
    if (t < sc.settle) continue;
    if (!pushed_measured && t <= sc.settle + dt) object_start = world.ObjectPose(object).translation();  // rested
    const std::size_t acted_before = controller.acted().size();
    const grasp::GraspCommand& cmd = controller.Step(t, X_WP, fingers, feed ? contacts : none);
    if (controller.acted().size() > acted_before) acted_real.push_back(!world.Contacts().empty());
    ApplyFingers(joints, cmd, &q_target);
    if (t + 1e-9 >= next_ik) {
      Eigen::VectorXd q_ik = q_target;
      if (SolveArm(s.mirror_robot, joints, cmd.X_WP, &q_ik, 30)) q_target = q_ik;
      next_ik = t + 1.0 / sc.ik_rate;
    }
    const Eigen::Vector3d p_obj = world.ObjectPose(object).translation();
    if (!pushed_measured && controller.closing_since() >= 0) {
      pushed_measured = true;
      out.push_m = (p_obj - object_start).head<2>().norm();
      out.time_to_grasp_s = controller.closing_since() + sc.controller.close_time - sc.settle;
    }
    const Eigen::Isometry3d X_WP_true = world.kinematics().X_WL[static_cast<std::size_t>(joints.palm)];
    if (!hold_started && cmd.phase == grasp::GraspPhase::kHold) {
      hold_started = true;
      held_at = X_WP_true.inverse() * p_obj;
    }
    if (run.view && t + 1e-9 >= next_view) {
      GraspView& v = *run.view;
      v.t.push_back(t - sc.settle);
      v.hand_W.push_back(measured.X_WL[static_cast<std::size_t>(joints.palm)] * sc.controller.grasp_point);
      v.object_W.push_back(p_obj);
      const std::optional<Eigen::Vector3d> believed = feed ? feed->Believed() : std::nullopt;
      v.believed_W.push_back(believed ? *believed : Eigen::Vector3d(draw.believed.X_WO.translation()));
      v.phase.emplace_back(grasp::PhaseName(cmd.phase));
      next_view = t + kViewPeriod;
    }
    if (cmd.phase == grasp::GraspPhase::kDone) {
      out.rise_m = p_obj.z() - object_start.z();
      out.slip_m = (X_WP_true.inverse() * p_obj - held_at).norm();
      break;
    }
  }
  out.corrections = controller.corrections();
  out.acted = controller.acted();
  for (std::size_t i = 0; i < out.acted.size() && i < acted_real.size(); ++i) out.acted[i].real = acted_real[i];
  if (run.view) run.view->acted = out.acted;
  if (controller.phase() != grasp::GraspPhase::kDone) {
    out.failure = std::string("timed out in phase ") + grasp::PhaseName(controller.phase());
  } else if (out.rise_m < -0.02) {
    out.failure = "knocked over: the object ended below where it stood";
  } else if (out.rise_m < sc.success.min_rise) {
    out.failure = "not lifted: rose " + std::to_string(static_cast<int>(std::lround(out.rise_m * 1000))) + " mm";
  } else if (out.slip_m > sc.success.max_slip) {
    out.failure = "slipped " + std::to_string(static_cast<int>(std::lround(out.slip_m * 1000))) + " mm in the hand";
  } else {
    out.success = true;
  }
  run.cpu_s = ts::Seconds(started);
  return run;
}

}  // namespace

std::vector<GraspControllerRow> DefaultGraspControllers() {
  GraspControllerRow open_loop;
  open_loop.name = "open_loop";
  open_loop.contacts = false;
  GraspControllerRow ft;
  ft.name = "ft_only";
  ft.sources = {"ft"};
  GraspControllerRow fused;
  fused.name = "fused";
  fused.sources = {"ft", "tactile", "range", "finger", "motion"};
  fused.simulator = "sampled";
  fused.refine = true;
  return {open_loop, ft, fused};
}

namespace {

YAML::Node LoadWithBase(const std::string& path, int depth);

// `over` on top of `base`: maps merged key by key, anything else replaced. The nodes are
// shared, not copied, so an error still names the line it came from.
YAML::Node Merge(const YAML::Node& base, const YAML::Node& over) {
  if (!base.IsMap() || !over.IsMap()) return over;
  YAML::Node out(YAML::NodeType::Map);
  for (const auto& kv : base)
    if (!over[kv.first.as<std::string>()]) out[kv.first.as<std::string>()] = kv.second;
  for (const auto& kv : over) {
    const std::string key = kv.first.as<std::string>();
    out[key] = base[key] ? Merge(base[key], kv.second) : kv.second;
  }
  return out;
}

// The file's YAML with its base's underneath (the base checked as a scenario of its own first).
YAML::Node LoadWithBase(const std::string& path, int depth) {
  YAML::Node node = LoadYamlFile(path, "grasp scenario");
  CF_THROW_UNLESS(node.IsMap(), path, ": expected a map of keys");
  if (!node["base"]) return node;
  CF_THROW_UNLESS(depth < 8, path, ": base: more than 8 levels of base scenarios (a cycle?)");
  std::string base = node["base"].IsScalar() ? node["base"].as<std::string>() : "";
  CF_THROW_UNLESS(!base.empty(), path, ": base: expected a file path");
  const std::filesystem::path dir = std::filesystem::absolute(path).parent_path();
  if (std::filesystem::path(base).is_relative()) base = (dir / base).lexically_normal().string();
  std::error_code ec;
  CF_THROW_UNLESS(std::filesystem::is_regular_file(base, ec), path, ": base: file not found: ", base);
  LoadGraspScenario(base);  // a bad base is named as such
  GraspScenarioConfig keys;  // this file's own keys and values, checked with their lines
  ReadStrict(node, path, &keys);
  YAML::Node under = LoadWithBase(base, depth + 1);
  // Its paths relative to its own folder.
  const std::filesystem::path base_dir = std::filesystem::path(base).parent_path();
  for (const char* key : {"robot", "objects", "service"})
    if (under[key] && under[key].IsScalar() && std::filesystem::path(under[key].as<std::string>()).is_relative())
      under[key] = (base_dir / under[key].as<std::string>()).lexically_normal().string();
  under.remove("base");
  node.remove("base");
  return Merge(under, node);
}

}  // namespace

GraspScenarioConfig LoadGraspScenario(const std::string& path) {
  GraspScenarioConfig c;
  ReadStrict(LoadWithBase(path, 0), path, &c);
  ResolveScenarioFile(path, "robot", &c.robot);
  ResolveScenarioFile(path, "objects", &c.objects);
  ResolveScenarioFile(path, "service", &c.service);
  CF_THROW_UNLESS(!c.object.name.empty(), path, ": object.name: expected the name of the object to grasp");
  for (const auto& [key, value] : {std::pair<const char*, double>{"mass", c.object.mass}, {"friction", c.object.friction},
                                   {"grip_friction", c.object.grip_friction}, {"grasp_height", c.object.grasp_height}})
    CF_THROW_UNLESS(std::isfinite(value) && value > 0, path, ": object.", key, ": expected a finite value > 0, got ", value);
  for (const auto& [key, value] : {std::pair<const char*, double>{"lateral", c.object.lateral}, {"depth", c.object.depth}})
    CF_THROW_UNLESS(std::isfinite(value) && value >= 0 && value <= 0.5, path, ": object.", key, ": expected 0..0.5 m, got ", value);
  const std::vector<double>& off = c.object.off_centre;
  CF_THROW_UNLESS(off.size() == 2 && std::isfinite(off[0]) && std::isfinite(off[1]) && off[0] >= 0 && off[0] <= off[1] &&
                      off[1] <= 0.5,
                  path, ": object.off_centre: expected [min, max] with 0 <= min <= max <= 0.5 m");
  CF_THROW_UNLESS(c.approach.allFinite() && std::abs(c.approach.z()) < 1e-9 && c.approach.norm() > 1e-9, path,
                  ": approach: expected a horizontal direction [x, y, 0]");
  c.approach.normalize();
  CF_THROW_UNLESS(c.max_seeds >= 1 && c.max_seeds <= 100000, path, ": max_seeds: expected 1..100000, got ", c.max_seeds);
  CF_THROW_UNLESS(c.max_trials >= 1 && c.max_trials <= 100000, path, ": max_trials: expected 1..100000, got ", c.max_trials);
  CF_THROW_UNLESS(c.trials >= 1 && c.trials <= c.max_trials, path, ": trials: expected 1..max_trials (", c.max_trials,
                  "), got ", c.trials);
  CF_THROW_UNLESS(std::isfinite(c.settle) && c.settle >= 0 && c.settle <= 10, path, ": settle: expected 0..10 s, got ", c.settle);
  CF_THROW_UNLESS(std::isfinite(c.max_time) && c.max_time > 0 && c.max_time <= 600, path, ": max_time: expected (0, 600] s, got ",
                  c.max_time);
  CF_THROW_UNLESS(std::isfinite(c.detection_threshold) && c.detection_threshold > 0, path,
                  ": detection_threshold: expected a force > 0 (N), got ", c.detection_threshold);
  CF_THROW_UNLESS(std::isfinite(c.ik_rate) && c.ik_rate > 0 && c.ik_rate <= 1000, path, ": ik_rate: expected (0, 1000] Hz, got ",
                  c.ik_rate);
  ValidateMirrorErrors(path, "mirror_errors", c.mirror_errors);
  CF_THROW_UNLESS(c.mirror_errors.unknown_to_mirror.empty() && c.mirror_errors.absent_from_world.empty() &&
                      c.mirror_errors.moved.empty(),
                  path, ": mirror_errors: unknown_to_mirror, absent_from_world and moved belong to the surprise experiment");
  grasp::ValidateGraspControllerConfig(c.controller, path + ": controller");
  CF_THROW_UNLESS(std::isfinite(c.success.min_rise) && std::isfinite(c.success.max_slip) && c.success.min_rise >= 0 &&
                      c.success.max_slip >= 0,
                  path, ": success: expected min_rise and max_slip >= 0 (m)");
  if (c.controllers.empty()) c.controllers = DefaultGraspControllers();
  const std::set<std::string> known{"ft", "tactile", "range", "finger", "motion"};
  std::set<std::string> names;
  for (std::size_t i = 0; i < c.controllers.size(); ++i) {
    const GraspControllerRow& r = c.controllers[i];
    const std::string key = "controllers[" + std::to_string(i) + "]";
    CF_THROW_UNLESS(!r.name.empty() && names.insert(r.name).second, path, ": ", key, ".name: expected a unique name");
    CF_THROW_UNLESS(!r.contacts || !r.sources.empty(), path, ": ", key, ".sources: a controller on contacts needs sources");
    for (const std::string& source : r.sources)
      CF_THROW_UNLESS(known.count(source), path, ": ", key, ".sources: unknown source '", source,
                      "' (expected ft, tactile, range, finger, motion)");
    CF_THROW_UNLESS(r.simulator == "off" || r.simulator == "mean_pose" || r.simulator == "sampled", path, ": ", key,
                    ".simulator: got '", r.simulator, "', expected off, mean_pose or sampled");
    CF_THROW_UNLESS(!r.refine || r.simulator == "sampled", path, ": ", key, ".refine: needs simulator: sampled");
  }
  return c;
}

namespace {

// A seed's setup for the experiment: the validation's, with this experiment's F/T threshold.
ts::Setup GraspSetup(const ScenarioConfig& touch, const GraspScenarioConfig& sc, int seed) {
  ts::Setup s = ts::MakeSetup(touch, seed);
  s.generators.force_torque.detection_threshold = sc.detection_threshold;
  return s;
}

// The grasped object's index in the world, checked.
int GraspedObject(const GraspScenarioConfig& sc, const ts::Setup& s) {
  const int object = ts::FindObject(s.objects, sc.object.name);
  CF_THROW_UNLESS(object >= 0, sc.name, ": object.name: no object '", sc.object.name, "' in ", sc.objects);
  CF_THROW_UNLESS(!s.objects[static_cast<std::size_t>(object)].environment, sc.name, ": object.name: '", sc.object.name,
                  "' is an environment object");
  FindJoints(s.mirror_robot, sc.controller, sc.name);  // names every bad joint before the runs
  return object;
}

}  // namespace

GraspOutcome RunGraspTrial(const GraspScenarioConfig& sc, int seed, int trial, const GraspControllerRow& row,
                           GraspContactFeed* feed, const std::function<void(double t)>& pace) {
  const ScenarioConfig touch = AsTouchScenario(sc);
  const ts::Setup setup = GraspSetup(touch, sc, seed);
  const int object = GraspedObject(sc, setup);
  const TrialDraw draw = Draw(sc, setup.objects[static_cast<std::size_t>(object)], seed, trial);
  return SimulateTrial(setup, sc, row, draw, object, false, row.contacts ? feed : nullptr, pace).outcome;
}

GraspResults RunGraspExperiment(const GraspScenarioConfig& sc, const GraspOptions& options, GraspTiming* timing) {
  const auto started = ts::Clock::now();
  const int trials = options.trials < 0 ? sc.trials : options.trials;
  CF_THROW_UNLESS(!options.seeds.empty() && static_cast<int>(options.seeds.size()) <= sc.max_seeds, sc.name,
                  ": expected 1..", sc.max_seeds, " seeds (max_seeds), got ", options.seeds.size());
  CF_THROW_UNLESS(trials >= 1 && trials <= sc.max_trials, sc.name, ": expected 1..", sc.max_trials,
                  " trials (max_trials), got ", trials);
  const ScenarioConfig touch = AsTouchScenario(sc);
  std::vector<ts::Setup> setups;
  for (int seed : options.seeds) setups.push_back(GraspSetup(touch, sc, seed));
  const int object = GraspedObject(sc, setups.front());

  GraspResults results;
  results.scenario = sc.name;
  results.seeds = options.seeds;
  {
    const Eigen::AlignedBox3d box = scene::Bounds(setups.front().objects[static_cast<std::size_t>(object)].shapes);
    results.object_radius = 0.5 * std::max(box.sizes().x(), box.sizes().y());
    results.object_height = box.sizes().z();
    results.object_base_z = box.min().z();
  }
  const int rows = static_cast<int>(sc.controllers.size());
  const int per_seed = trials * rows;
  const int n = static_cast<int>(options.seeds.size()) * per_seed;
  std::vector<TrialDraw> draws(static_cast<std::size_t>(options.seeds.size()) * trials);
  for (std::size_t s = 0; s < options.seeds.size(); ++s)
    for (int i = 0; i < trials; ++i)
      draws[s * trials + i] = Draw(sc, setups[s].objects[static_cast<std::size_t>(object)], options.seeds[s], i);
  std::vector<TrialRun> runs(static_cast<std::size_t>(n));
  int reported = 0;
  ts::ParallelFor(
      n, options.jobs,
      [&](int i) {
        const int s = i / per_seed, trial = (i % per_seed) / rows, r = i % rows;
        const ts::Setup& setup = setups[static_cast<std::size_t>(s)];
        const GraspControllerRow& row = sc.controllers[static_cast<std::size_t>(r)];
        std::unique_ptr<ServiceFeed> feed = row.contacts ? std::make_unique<ServiceFeed>(setup, row, sc.object.name) : nullptr;
        runs[static_cast<std::size_t>(i)] = SimulateTrial(setup, sc, row, draws[static_cast<std::size_t>(s) * trials + trial], object,
                                                          s == 0 && trial == 0, feed.get(), {});
      },
      [&] {
        if (options.progress) options.progress(static_cast<double>(++reported) / n, "grasp trials");
      });

  for (std::size_t s = 0; s < options.seeds.size(); ++s)
    for (int trial = 0; trial < trials; ++trial) {
      GraspTrialResult t;
      t.seed = options.seeds[s];
      t.trial = trial;
      const TrialDraw& draw = draws[s * trials + trial];
      t.offset_W = draw.X_true.translation() - setups[s].objects[static_cast<std::size_t>(object)].X_WO.translation();
      t.belief_error_W = draw.believed.X_WO.translation() - draw.X_true.translation();
      for (int r = 0; r < rows; ++r) t.controllers.push_back(runs[s * per_seed + trial * rows + r].outcome);
      results.trials.push_back(std::move(t));
    }
  for (int r = 0; r < rows; ++r) {
    GraspControllerSummary sum;
    sum.name = sc.controllers[static_cast<std::size_t>(r)].name;
    std::vector<double> push, time;
    double corrections = 0;
    for (const GraspTrialResult& t : results.trials) {
      const GraspOutcome& o = t.controllers[static_cast<std::size_t>(r)];
      ++sum.trials;
      sum.successes += o.success;
      push.push_back(o.push_m);
      corrections += o.corrections;
      if (o.success) time.push_back(o.time_to_grasp_s);
    }
    sum.push_median_m = Median(push);
    sum.corrections_mean = sum.trials ? corrections / sum.trials : 0.0;
    sum.time_to_grasp_median_s = time.empty() ? std::nan("") : Median(time);
    results.controllers.push_back(sum);
    if (runs[static_cast<std::size_t>(r)].view) {
      GraspView v = *runs[static_cast<std::size_t>(r)].view;
      v.seed = options.seeds.front();
      v.trial = 0;
      results.views.push_back(std::move(v));
    }
  }
  if (timing) {
    timing->jobs = options.jobs;
    timing->controller_s.clear();
    for (int r = 0; r < rows; ++r) {
      double cpu = 0;
      for (int i = r; i < n; i += rows) cpu += runs[static_cast<std::size_t>(i)].cpu_s;
      timing->controller_s.emplace_back(sc.controllers[static_cast<std::size_t>(r)].name, cpu);
    }
    timing->total_s = ts::Seconds(started);
  }
  return results;
}

}  // namespace contactfusion::predictor
