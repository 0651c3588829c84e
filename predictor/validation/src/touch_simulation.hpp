#pragma once
/// @file
/// The protocol's touches, shared by the experiments of this folder (the validation and the
/// surprise experiment): a seed's setup (the true world, the mirror's errors), one touch
/// simulated on the true world with the sensors' noise, and one touch's contacts scored
/// against its ground truth. Private to the folder.

#include <Eigen/Core>

#include <atomic>
#include <chrono>
#include <exception>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "contactfusion/generators/generators_config.hpp"
#include "contactfusion/io/readings.hpp"
#include "contactfusion/prediction/prediction_service.hpp"
#include "contactfusion/scene/object_config.hpp"
#include "contactfusion/scene/robot_config.hpp"
#include "contactfusion/validation/results.hpp"
#include "contactfusion/validation/scenario.hpp"

namespace contactfusion::predictor::touch_simulation {

using Clock = std::chrono::steady_clock;
inline double Seconds(Clock::time_point a) { return std::chrono::duration<double>(Clock::now() - a).count(); }
constexpr int kBackOffs = 2;       // times a start in contact is moved back
constexpr double kBackOff = 0.03;  // m each time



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
  std::vector<scene::SceneObject> objects;  // the true world, at true poses
  std::vector<scene::SceneObject> mirror_objects;  // the objects the mirror knows (its list, true poses)
  std::shared_ptr<const std::vector<std::string>> names;  // joint names of every joint reading
  ServiceConfig service;
  generators::GeneratorsConfig generators;
  double voxel_size{0.005};
  std::map<std::string, scene::PoseEstimate> mirror_poses;  // per target object the mirror knows
  std::map<std::string, scene::SceneObject> aims;  // per target: its shapes where the hand aims
};

/// The mirror's robot: every joint origin off by U(±e) per axis (a real robot's calibration).
scene::Robot PerturbRobot(scene::Robot robot, double e, std::mt19937_64* rng);
/// What perception reports of an object at X_true: N(0, σ) per axis in position and rotation,
/// with that covariance.
scene::PoseEstimate NoisyPose(const Eigen::Isometry3d& X_true, const MirrorErrorConfig& e, std::mt19937_64* rng);

/// The index of `name` in `objects`, or -1.
int FindObject(const std::vector<scene::SceneObject>& objects, const std::string& name);

/// Everything a seed's touches share: the worlds (true and mirrored) and the service's settings.
Setup MakeSetup(const ScenarioConfig& sc, int seed);

/// One touch of the scenario, in its fixed order.
struct TouchJob {
  std::string object;
  int direction;
  Eigen::Vector3d d;
  double aim_height;
};
std::vector<TouchJob> MakeTouchJobs(const ScenarioConfig& sc);

/// Touch i of the seed, simulated in its own time slot (long enough for the longest touch).
Recording SimulateJob(const Setup& s, const std::vector<TouchJob>& jobs, int i, int seed);

/// The service a row replays the touches through: the mirror's robot and objects, the row's
/// sources, simulator and refinement; `keep_all` reports every contact (min_confidence 0).
std::unique_ptr<PredictionService> MakeRowService(const Setup& s, const RowConfig& row, bool keep_all);
/// What the robot's perception believes of each object it knows, stamped `stamp`.
void SendMirrorPoses(const Setup& s, Timestamp stamp, PredictionService* svc);

/// Whether any contact lies within `radius` of a region.
bool AnyNear(const std::vector<AttributedContact>& contacts, const std::vector<Eigen::Vector3d>& regions, double radius);

/// One touch's figures at its measuring cycle: every contact kept, matched with the regions.
void Measure(const PredictionService& svc, const std::vector<AttributedContact>& contacts,
             const std::vector<Eigen::Vector3d>& regions, double radius, TouchRowResult* result);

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

}  // namespace contactfusion::predictor::touch_simulation
