// Per-reading cost of the sensor hypothesis generators on the built-in robot.
// Run: ./build/tests/bench/contactfusion_generators_bench

#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>

#include "bench_summary.hpp"
#include "contactfusion/generators/finger_pose_generator.hpp"
#include "contactfusion/generators/force_torque_generator.hpp"
#include "contactfusion/generators/motion_support_generator.hpp"
#include "contactfusion/generators/range_generator.hpp"
#include "contactfusion/generators/tactile_generator.hpp"
#include "contactfusion/io/robot_config_yaml.hpp"
#include "contactfusion/prediction/null_regions.hpp"
#include "contactfusion/io/scene_config_yaml.hpp"
#include "contactfusion/generators/simulator_support_generator.hpp"
#include "contactfusion/scene/scene_mirror.hpp"
#include "contactfusion/scene/scene_renderer.hpp"

namespace contactfusion::generators {
namespace {

const std::string kSource = CONTACTFUSION_SOURCE_DIR;

struct Fixture {
  scene::Robot robot = predictor::LoadRobot(kSource + "/config/robots/builtin.yaml");
  std::vector<scene::SceneObject> objects = predictor::LoadObjects(kSource + "/config/scenes/builtin_objects.yaml");
  fusion::VoxelGrid grid{0.005};
  HandModel hand{robot, 0.005};  // samples at the voxel size, as the service builds it
  scene::KinematicsData data{robot.model};
  Fixture() {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(robot.model.num_positions());
    scene::SetJointPositions(robot.model, {"joint2", "joint4", "joint6", "joint7"}, {0.75, 1.45, 0.4, 0.6}, &q);
    scene::ForwardKinematics(robot.model, robot.X_WB, q, &data);
  }
  // A wrench of a 4 N push on the outside of finger 1's distal phalanx.
  WrenchReading Wrench() const {
    const int l = *robot.model.FindLink("finger1_distal");
    const Eigen::Vector3d p = data.X_WL[l] * Eigen::Vector3d(0.009, 0, 0.03);
    const Eigen::Vector3d f = data.X_WL[l].linear() * Eigen::Vector3d(-4, 0, 0);
    const Eigen::Isometry3d X_WS = hand.SensorPose(data);
    WrenchReading r;
    r.force_S = X_WS.linear().transpose() * f;
    r.torque_S = (X_WS.inverse() * p).cross(r.force_S);
    return r;
  }
};

Fixture& F() {
  static Fixture f;
  return f;
}


template <class Fn>
void Measure(benchmark::State& state, Fn&& fn) {
  bench::CycleTimes t;
  for (auto _ : state) {
    const auto a = std::chrono::steady_clock::now();
    fn();
    t.us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - a).count());
  }
  t.Report(state);
}

void ForceTorque(benchmark::State& state, ForceTorqueMethod method) {
  ForceTorqueConfig c;
  c.method = method;
  c.gravity_W.setZero();
  ForceTorqueGenerator gen(&F().hand, c, F().grid);
  const WrenchReading r = F().Wrench();
  fusion::HypothesisBatch batch;
  Measure(state, [&] { gen.Generate(r, F().data, &batch); });
  state.counters["hypotheses"] = static_cast<double>(batch.hypotheses.size());
}
void BM_ForceTorqueLineOfAction(benchmark::State& s) { ForceTorque(s, ForceTorqueMethod::kLineOfAction); }
void BM_ForceTorquePaperLines(benchmark::State& s) { ForceTorque(s, ForceTorqueMethod::kPaperLines); }

void BM_Tactile(benchmark::State& state) {
  TactileGenerator gen(F().robot, {}, F().grid);
  TactileReading r;
  for (const auto& pad : F().robot.tactile_pads) r.pads.emplace_back(pad.rows * pad.cols, 0.0);
  for (int i = 20; i < 30; ++i) r.pads[0][i] = 0.5;
  fusion::HypothesisBatch batch;
  Measure(state, [&] { gen.Generate(r, F().data, &batch); });
}

void BM_FingerPose(benchmark::State& state) {
  FingerPoseGenerator gen(F().robot, {}, F().grid);
  gen.Reset(F().data);
  scene::KinematicsData d = F().data;
  d.q[F().robot.model.joints()[*F().robot.model.FindJoint("finger2_distal_joint")].q_index] += 0.1;
  fusion::HypothesisBatch batch;
  Measure(state, [&] { gen.Generate(Timestamp(1), d, &batch); });
}

void BM_MotionSupport(benchmark::State& state) {
  MotionSupportGenerator gen(&F().hand, {}, F().grid);
  Eigen::VectorXd q = F().data.q;
  std::int64_t t = 0;
  for (int i = 0; i < 50; ++i) {
    q[0] += 2e-4;
    gen.AddJointState(Timestamp(t += 1000000), q);
  }
  fusion::HypothesisBatch batch;
  Measure(state, [&] {
    q[0] += 2e-4;
    gen.AddJointState(Timestamp(t += 1000000), q);
    gen.Generate(&batch);
  });
}

void Range(benchmark::State& state, int stride) {
  Fixture& f = F();
  static scene::SphereModel spheres(f.robot.model);
  spheres.Update(f.data);
  scene::RayCaster caster;
  caster.AddRobot(f.robot.model);
  caster.SetRobotPoses(f.data);
  for (const auto& o : f.objects) caster.AddObject(o.name, o.shapes, o.X_WO);
  const auto& cam = *f.robot.depth_camera;
  const Eigen::Isometry3d X_WC = f.data.X_WL[cam.link] * cam.X_LC;
  const scene::RenderView view = scene::CameraView(cam, X_WC);
  DepthImage image;
  image.width = cam.width;
  image.height = cam.height;
  image.depth = scene::Render(caster, view).depth;
  RangeConfig c;
  c.stride = stride;
  RangeGenerator gen(f.robot, &spheres, c, f.grid);
  fusion::HypothesisBatch batch;
  Measure(state, [&] { gen.Generate(image, f.data, &batch); });
  state.counters["robot_px"] = gen.stats().robot;
  state.counters["hypotheses"] = static_cast<double>(batch.hypotheses.size());
}
void BM_Range320x240(benchmark::State& s) { Range(s, 1); }

// The simulator's Support with the fingertip 5 mm into the cylinder, whose pose is uncertain
// by 2 cm and 2° (σ): mean_pose (one pose) against sampled (K = 16 poses).
void Simulator(benchmark::State& state, generators::SimulatorSupportConfig::Mode mode) {
  Fixture& f = F();
  scene::SceneMirror mirror(f.robot, f.objects);
  mirror.SetConfiguration(f.data.q, Timestamp(1));
  const int tip_link = *mirror.model().FindLink("finger1_distal");
  const Eigen::Vector3d tip = mirror.kinematics().X_WL[tip_link] * Eigen::Vector3d(0, 0, 0.056);
  scene::PoseEstimate e;
  e.X_WO.translation() = tip - Eigen::Vector3d(0, 0, 0.005 + 0.18);  // the cylinder's top 5 mm below the tip
  e.covariance.diagonal().head<3>().setConstant(0.02 * 0.02);
  e.covariance.diagonal().tail<3>().setConstant(std::pow(2 * M_PI / 180, 2));
  if (mirror.SetObjectEstimate(*mirror.FindObject("cylinder"), e)) state.SkipWithError("cylinder pose refused");
  generators::SimulatorSupportConfig c;
  c.mode = mode;
  generators::SimulatorSupportGenerator predictor(&mirror, c, f.grid);
  const Eigen::VectorXd still = Eigen::VectorXd::Zero(mirror.model().num_positions());
  fusion::HypothesisBatch batch;
  std::int64_t stamp = 2;
  Measure(state, [&] { predictor.Predict(Timestamp(stamp++), mirror.kinematics(), still, &batch); });
  state.counters["hypotheses"] = static_cast<double>(batch.hypotheses.size());
}
void BM_SimulatorMeanPose(benchmark::State& s) { Simulator(s, generators::SimulatorSupportConfig::Mode::kMeanPose); }
void BM_SimulatorSampled(benchmark::State& s) { Simulator(s, generators::SimulatorSupportConfig::Mode::kSampled); }

// Null regions (prediction): 20,000 workspace points per iteration against each predicate; the
// axis-aligned box is the baseline (a predicate that costs nothing but the call).
std::vector<Eigen::Vector3d> WorkspacePoints() {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> x(0.3, 1.1), y(-0.5, 0.5), z(0.75, 1.4);
  std::vector<Eigen::Vector3d> points(20000);
  for (auto& p : points) p = {x(rng), y(rng), z(rng)};
  return points;
}
void NullRegion(benchmark::State& state, const fusion::NullRegion& region) {
  static const std::vector<Eigen::Vector3d> points = WorkspacePoints();
  for (auto _ : state) {
    int hits = 0;
    for (const auto& p : points) hits += region.Contains(p);
    benchmark::DoNotOptimize(hits);
  }
}
void BM_NullBox20k(benchmark::State& s) { NullRegion(s, fusion::BoxNullRegion({0.5, -0.1, 0.8}, {0.7, 0.1, 1.0})); }
void BM_NullInsideRobot20k(benchmark::State& s) {
  Fixture& f = F();
  scene::SphereModel spheres(f.robot.model);
  spheres.Update(f.data);
  NullRegion(s, predictor::InsideRobotRegion(&spheres, 0.005));
}
void BM_NullSeenThrough20k(benchmark::State& s) {
  Fixture& f = F();
  predictor::SeenThroughRegion seen(*f.robot.depth_camera, 0.005);
  DepthImage image;
  image.width = f.robot.depth_camera->width;
  image.height = f.robot.depth_camera->height;
  image.depth.assign(static_cast<std::size_t>(image.width * image.height), 1.2f);
  seen.Update(image, f.data.X_WL[static_cast<std::size_t>(f.robot.depth_camera->link)] * f.robot.depth_camera->X_LC);
  NullRegion(s, seen);
}
BENCHMARK(BM_NullBox20k)->Unit(benchmark::kMicrosecond)->MinTime(0.5);
BENCHMARK(BM_NullInsideRobot20k)->Unit(benchmark::kMicrosecond)->MinTime(0.5);
BENCHMARK(BM_NullSeenThrough20k)->Unit(benchmark::kMicrosecond)->MinTime(0.5);

BENCHMARK(BM_ForceTorqueLineOfAction)->Unit(benchmark::kMicrosecond)->MinTime(0.5);
BENCHMARK(BM_ForceTorquePaperLines)->Unit(benchmark::kMicrosecond)->MinTime(0.5);
BENCHMARK(BM_Tactile)->Unit(benchmark::kMicrosecond)->MinTime(0.5);
BENCHMARK(BM_FingerPose)->Unit(benchmark::kMicrosecond)->MinTime(0.5);
BENCHMARK(BM_MotionSupport)->Unit(benchmark::kMicrosecond)->MinTime(0.5);
BENCHMARK(BM_Range320x240)->Unit(benchmark::kMicrosecond)->MinTime(0.5);
BENCHMARK(BM_SimulatorMeanPose)->Unit(benchmark::kMicrosecond)->MinTime(0.5);
BENCHMARK(BM_SimulatorSampled)->Unit(benchmark::kMicrosecond)->MinTime(0.5);

}  // namespace
}  // namespace contactfusion::generators

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  contactfusion::bench::SummaryReporter s;
  benchmark::RunSpecifiedBenchmarks(&s);
  std::printf("\nSummary per reading (median / p99; targets: 200 us each, range 5 ms)\n");
  for (const auto& [name, v] : s.p50) std::printf("  %-30s %9.1f / %9.1f us\n", name.c_str(), v, s.p99[name]);
  if (s.p50.count("BM_ForceTorquePaperLines") && s.p50.count("BM_ForceTorqueLineOfAction"))
    std::printf("  ratio paper_lines / line_of_action = %.2fx\n",
                s.p50["BM_ForceTorquePaperLines"] / s.p50["BM_ForceTorqueLineOfAction"]);
  if (s.p50.count("BM_SimulatorSampled") && s.p50.count("BM_SimulatorMeanPose"))
    std::printf("  ratio simulator sampled (K = 16) / mean_pose = %.2fx (targets: mean_pose 0.5 ms, sampled 2 ms)\n",
                s.p50["BM_SimulatorSampled"] / s.p50["BM_SimulatorMeanPose"]);
  for (const char* n : {"BM_NullInsideRobot20k", "BM_NullSeenThrough20k"})
    if (s.mean_us.count(n) && s.mean_us.count("BM_NullBox20k"))
      std::printf("  %s: %.1f ns per voxel tested, %.1fx the box baseline (target 50 ns)\n", n, s.mean_us[n] * 1000 / 20000,
                  s.mean_us[n] / s.mean_us["BM_NullBox20k"]);
  benchmark::Shutdown();
  return 0;
}
