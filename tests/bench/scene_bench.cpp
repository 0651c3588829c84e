// Benchmarks of the scene layer on the built-in robot and objects, each against a baseline
// in the same binary. Run: ./build/tests/bench/contactfusion_scene_bench

#include <benchmark/benchmark.h>
#include <fcl/fcl.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <string>

#include "bench_summary.hpp"
#include "contactfusion/io/robot_config_yaml.hpp"
#include "contactfusion/io/scene_config_yaml.hpp"
#include "contactfusion/scene/collision_world.hpp"
#include "contactfusion/scene/kinematics.hpp"
#include "contactfusion/scene/object_sdf.hpp"
#include "contactfusion/scene/pose_refiner.hpp"
#include "contactfusion/scene/ray_caster.hpp"
#include "contactfusion/scene/sphere_model.hpp"

namespace contactfusion::scene {
namespace {

const std::string kSource = CONTACTFUSION_SOURCE_DIR;

struct Fixture {
  Robot robot = predictor::LoadRobot(kSource + "/config/robots/builtin.yaml");
  std::vector<SceneObject> objects = predictor::LoadObjects(kSource + "/config/scenes/builtin_objects.yaml");
  int palm = *robot.model.FindLink("palm");
};

Fixture& Shared() {
  static Fixture f;
  return f;
}

Eigen::VectorXd Pose(const RobotModel& m, int i) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.num_positions());
  q[1] = 0.75 + 0.001 * (i % 100);
  q[3] = 1.45;
  q[5] = 0.4;
  return q;
}

// FK of all links + the hand's point Jacobian + FCL and Bullet transform updates.
void BM_KinematicsAndWorldUpdate(benchmark::State& state) {
  Fixture& f = Shared();
  KinematicsData data(f.robot.model);
  CollisionWorld fcl_world(f.robot.model);
  RayCaster bullet;
  bullet.AddRobot(f.robot.model);
  int i = 0;
  for (auto _ : state) {
    ForwardKinematics(f.robot.model, f.robot.X_WB, Pose(f.robot.model, i++), &data);
    auto J = PointJacobian(f.robot.model, data, f.palm, Eigen::Vector3d(0, 0, 0.07));
    benchmark::DoNotOptimize(J.data());
    fcl_world.SetRobotPoses(data);
    bullet.SetRobotPoses(data);
  }
}

// Baseline: the same with the Jacobian by central differences of FK (what one writes first).
void BM_KinematicsFiniteDifferenceJacobian(benchmark::State& state) {
  Fixture& f = Shared();
  KinematicsData data(f.robot.model), plus(f.robot.model), minus(f.robot.model);
  CollisionWorld fcl_world(f.robot.model);
  RayCaster bullet;
  bullet.AddRobot(f.robot.model);
  const Eigen::Vector3d p(0, 0, 0.07);
  int i = 0;
  for (auto _ : state) {
    const Eigen::VectorXd q = Pose(f.robot.model, i++);
    ForwardKinematics(f.robot.model, f.robot.X_WB, q, &data);
    Eigen::Matrix<double, 3, Eigen::Dynamic> J(3, q.size());
    for (int k = 0; k < q.size(); ++k) {
      Eigen::VectorXd a = q, b = q;
      a[k] += 1e-6;
      b[k] -= 1e-6;
      ForwardKinematics(f.robot.model, f.robot.X_WB, a, &plus);
      ForwardKinematics(f.robot.model, f.robot.X_WB, b, &minus);
      J.col(k) = (plus.X_WL[f.palm] * p - minus.X_WL[f.palm] * p) / 2e-6;
    }
    benchmark::DoNotOptimize(J.data());
    fcl_world.SetRobotPoses(data);
    bullet.SetRobotPoses(data);
  }
}

// Scene update (FK + FCL) and robot-vs-objects contacts with the broadphase, the hand
// pressing on the cylinder.
void ContactQuery(benchmark::State& state, bool broadphase) {
  Fixture& f = Shared();
  CollisionWorld world(f.robot.model);
  for (const auto& o : f.objects) world.AddObject(o.name, o.shapes, o.X_WO, o.environment);
  KinematicsData data(f.robot.model);
  ForwardKinematics(f.robot.model, f.robot.X_WB, Pose(f.robot.model, 0), &data);
  Eigen::Isometry3d X = f.objects[2].X_WO;
  X.translation() = data.X_WL[f.palm] * Eigen::Vector3d(0, 0, 0.1);
  world.SetObjectPose(2, X);
  ContactResult result;
  std::size_t contacts = 0;
  int i = 0;
  for (auto _ : state) {
    ForwardKinematics(f.robot.model, f.robot.X_WB, Pose(f.robot.model, i++), &data);
    world.SetRobotPoses(data);
    if (broadphase) {
      world.RobotContacts({}, &result);
      contacts = result.contacts.size();
    } else {
      contacts = 0;  // every link-object pair's distance, no broadphase
      for (const auto& d : world.Distances()) contacts += d.distance == 0.0;
    }
    benchmark::DoNotOptimize(contacts);
  }
  state.counters["contacts"] = static_cast<double>(contacts);
}
void BM_SceneUpdateAndContacts(benchmark::State& s) { ContactQuery(s, true); }
void BM_SceneUpdateAllPairDistances(benchmark::State& s) { ContactQuery(s, false); }

// Sphere model: distances of 1,000 points near the hand to the robot surface.
void BM_SphereModelDistances(benchmark::State& state) {
  Fixture& f = Shared();
  SphereModel model(f.robot.model);
  KinematicsData data(f.robot.model);
  ForwardKinematics(f.robot.model, f.robot.X_WB, Pose(f.robot.model, 0), &data);
  model.Update(data);
  std::vector<Eigen::Vector3d> points;
  for (int k = 0; k < 1000; ++k)
    points.push_back(data.X_WL[f.palm] * Eigen::Vector3d(0.1 * std::sin(k), 0.1 * std::cos(3 * k), 0.05 + 0.1 * std::sin(7 * k)));
  std::vector<double> out;
  for (auto _ : state) {
    model.SignedDistances(points, 0.05, &out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["ns_per_point"] =
      benchmark::Counter(1000.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// The depth posterior with touches, as the simulator recomputes it on each depth image: a box
// seen by 300 depth points (σ 1 cm, Cauchy 1 cm) and touched 5 times by a fingertip, each touch
// as its place (the baseline) or as the robot's surface around it (TouchPatch: the fingertip's
// surface, 288 points, each a distance per iteration unless bounded). 15 iterations, one start,
// as the simulator's.
struct RefineInput {
  ObjectSdf sdf{{{Geometry::Box({0.08, 0.12, 0.2}), Eigen::Isometry3d::Identity()}}, 0.005, 0.05};
  PoseEstimate prior;
  std::vector<Eigen::Vector3d> depth, places;
  std::vector<TouchPatch> patches;
  RefineInput() {
    prior.X_WO.translation() = Eigen::Vector3d(0.6, 0.25, 0.75);
    prior.covariance.setZero();
    prior.covariance.diagonal() << 4e-4, 4e-4, 4e-4, 1.2e-3, 1.2e-3, 1.2e-3;
    const Eigen::Vector3d half(0.04, 0.06, 0.1);
    for (int k = 0; k < 300; ++k) {  // on the faces seen from +x, −y and +z
      const int face = k % 3;
      Eigen::Vector3d p(half.x() * std::sin(1.3 * k), half.y() * std::cos(0.7 * k), half.z() * std::sin(0.31 * k));
      p[face] = face == 1 ? -half[face] : half[face];
      depth.push_back(prior.X_WO * p + Eigen::Vector3d(0.01, -0.005, 0.008));
    }
    for (int t = 0; t < 5; ++t) {
      const Eigen::Vector3d n = Eigen::Vector3d::Unit(t % 3) * (t % 3 == 1 ? -1.0 : 1.0);
      const Eigen::Vector3d place = prior.X_WO * (half.cwiseProduct(n) + Eigen::Vector3d(0.01 * t, 0.005, -0.01 * t).cwiseProduct(Eigen::Vector3d::Ones() - n.cwiseAbs()));
      places.push_back(place);
      TouchPatch patch;  // a 1 cm fingertip touching the face there: its surface, 288 points
      const Eigen::Vector3d centre = place + prior.X_WO.linear() * (0.01 * n);
      for (int i = 0; i < 24; ++i)
        for (int j = 0; j < 12; ++j) {
          const double lon = i * M_PI / 12, lat = -M_PI / 2 + (j + 0.5) * M_PI / 12;
          patch.points_W.push_back(centre + 0.01 * Eigen::Vector3d(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat)));
        }
      patches.push_back(patch);
    }
  }
};

// A touch's offset basis as a 13-joint chain gives one (palm to fingertip, the built-in robot):
// 39 columns, each joint's parent rotation (a different one per touch) times 1.15 mm.
std::vector<TouchPatch> WithJointOriginBases(std::vector<TouchPatch> patches) {
  for (std::size_t k = 0; k < patches.size(); ++k) {
    patches[k].offset_basis.resize(3, 39);
    for (int j = 0; j < 13; ++j)
      patches[k].offset_basis.block<3, 3>(0, 3 * j) =
          0.00115 * Eigen::AngleAxisd(0.3 * j + 0.7 * static_cast<double>(k), Eigen::Vector3d(1, 0.5 * j, 0.2).normalized()).toRotationMatrix();
  }
  return patches;
}

void RefineWithTouches(benchmark::State& state, bool as_patches, double hand_eye_sigma = 0.0, bool bounded = true,
                       bool joint_origins = false) {
  static const RefineInput in;
  static const std::vector<TouchPatch> with_bases = WithJointOriginBases(in.patches);
  RefinerConfig config;
  config.bound_patch_search = bounded;  // false: every patch point every iteration
  config.touch_offset_sigma = hand_eye_sigma;  // > 0: nine unknowns, the touches' offset too
  config.robust_scale = 0.01;
  config.multi_start = false;
  config.max_iterations = 15;
  std::vector<Eigen::Vector3d> points = in.depth;
  if (!as_patches) points.insert(points.end(), in.places.begin(), in.places.end());
  const std::vector<double> sigmas(points.size(), 0.01);
  for (auto _ : state) {
    const RefinedPose r = RefinePose(in.sdf, in.prior, points, config, sigmas,
                                     !as_patches ? std::vector<TouchPatch>{} : joint_origins ? with_bases : in.patches);
    benchmark::DoNotOptimize(r.estimate.X_WO.data());
  }
}
void BM_RefineTouchesAsPlaces(benchmark::State& s) { RefineWithTouches(s, false); }
void BM_RefineTouchesAsPatches(benchmark::State& s) { RefineWithTouches(s, true); }
void BM_RefineTouchesAsPatchesWithHandEyeOffset(benchmark::State& s) { RefineWithTouches(s, true, 0.004); }
void BM_RefineTouchesAsPatchesFullSearch(benchmark::State& s) { RefineWithTouches(s, true, 0.0, false); }
void BM_RefineTouchesAsPatchesWithJointOrigins(benchmark::State& s) { RefineWithTouches(s, true, 0.0, true, true); }

BENCHMARK(BM_KinematicsAndWorldUpdate)->Unit(benchmark::kMicrosecond)->MinTime(0.5);
BENCHMARK(BM_KinematicsFiniteDifferenceJacobian)->Unit(benchmark::kMicrosecond)->MinTime(0.5);
BENCHMARK(BM_SceneUpdateAndContacts)->Unit(benchmark::kMicrosecond)->MinTime(0.5);
BENCHMARK(BM_SceneUpdateAllPairDistances)->Unit(benchmark::kMicrosecond)->MinTime(0.5);
BENCHMARK(BM_SphereModelDistances)->Unit(benchmark::kMicrosecond)->MinTime(0.5);
BENCHMARK(BM_RefineTouchesAsPlaces)->Unit(benchmark::kMicrosecond)->MinTime(0.5);
BENCHMARK(BM_RefineTouchesAsPatches)->Unit(benchmark::kMicrosecond)->MinTime(0.5);
BENCHMARK(BM_RefineTouchesAsPatchesWithHandEyeOffset)->Unit(benchmark::kMicrosecond)->MinTime(0.5);
BENCHMARK(BM_RefineTouchesAsPatchesFullSearch)->Unit(benchmark::kMicrosecond)->MinTime(0.5);
BENCHMARK(BM_RefineTouchesAsPatchesWithJointOrigins)->Unit(benchmark::kMicrosecond)->MinTime(0.5);

}  // namespace
}  // namespace contactfusion::scene

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  contactfusion::bench::SummaryReporter summary;
  benchmark::RunSpecifiedBenchmarks(&summary);
  auto& us = summary.mean_us;
  std::printf("\nSummary (mean per call, this machine; targets: update <= 10 us, contacts <= 200 us)\n");
  for (const auto& [name, t] : us) std::printf("  %-40s %9.2f us\n", name.c_str(), t);
  if (us.count("BM_KinematicsAndWorldUpdate") && us.count("BM_KinematicsFiniteDifferenceJacobian"))
    std::printf("  ratio finite-difference / analytic Jacobian path = %.1fx\n",
                us["BM_KinematicsFiniteDifferenceJacobian"] / us["BM_KinematicsAndWorldUpdate"]);
  if (us.count("BM_SceneUpdateAndContacts") && us.count("BM_SceneUpdateAllPairDistances"))
    std::printf("  ratio all-pair distances / broadphase contacts = %.1fx\n",
                us["BM_SceneUpdateAllPairDistances"] / us["BM_SceneUpdateAndContacts"]);
  if (us.count("BM_RefineTouchesAsPlaces") && us.count("BM_RefineTouchesAsPatches"))
    std::printf("  ratio 5 touches as patches / as places (depth posterior, 300 points) = %.1fx\n",
                us["BM_RefineTouchesAsPatches"] / us["BM_RefineTouchesAsPlaces"]);
  if (us.count("BM_RefineTouchesAsPatches") && us.count("BM_RefineTouchesAsPatchesFullSearch"))
    std::printf("  ratio every patch point / the bounded search (the same result) = %.1fx\n",
                us["BM_RefineTouchesAsPatchesFullSearch"] / us["BM_RefineTouchesAsPatches"]);
  if (us.count("BM_RefineTouchesAsPatches") && us.count("BM_RefineTouchesAsPatchesWithHandEyeOffset"))
    std::printf("  ratio with the hand-eye offset estimated / without = %.2fx\n",
                us["BM_RefineTouchesAsPatchesWithHandEyeOffset"] / us["BM_RefineTouchesAsPatches"]);
  if (us.count("BM_RefineTouchesAsPatches") && us.count("BM_RefineTouchesAsPatchesWithJointOrigins"))
    std::printf("  ratio with the joint origins' offsets (39 more unknowns) / without = %.2fx\n",
                us["BM_RefineTouchesAsPatchesWithJointOrigins"] / us["BM_RefineTouchesAsPatches"]);
  benchmark::Shutdown();
  return 0;
}
