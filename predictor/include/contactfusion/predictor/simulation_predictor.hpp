#pragma once
/// @file
/// The simulator-in-the-loop predictor (paper §V-G; Support): robot–object contacts and near
/// contacts in the scene mirror, at the current configuration and at the one predicted
/// `horizon` seconds ahead, emitted as Support on the robot's surface. `mean_pose` is the
/// paper's (binary 0.5 at the mean object pose); `sampled` spreads over K poses drawn from each
/// object's covariance: p = weight × fraction / max fraction. Fast path: a signed distance
/// field per object (built once) queried at the robot's surface samples.

#include <Eigen/Core>

#include <memory>
#include <vector>

#include "contactfusion/common/timestamp.hpp"
#include "contactfusion/fusion/internal/flat_key_map.hpp"
#include "contactfusion/fusion/types.hpp"
#include "contactfusion/fusion/voxel_key.hpp"
#include "contactfusion/scene/object_sdf.hpp"
#include "contactfusion/scene/scene_mirror.hpp"
#include "contactfusion/scene/surface_samples.hpp"

namespace contactfusion::predictor {

struct SimulationPredictorConfig {
  enum class Mode { kMeanPose, kSampled };
  Mode mode{Mode::kSampled};
  int samples{16};                     ///< K poses per object and cycle (sampled mode), ≤ 64
  double near_contact_distance{0.01};  ///< m
  double weight{0.5};                  ///< the paper's value
  double horizon{0.05};                ///< s
  double sdf_resolution{0.005};        ///< m
};

class SimulationPredictor {
 public:
  /// Builds each object's SDF (environment objects, e.g. the table, are skipped) and the
  /// robot's surface samples. @pre `mirror` outlives the predictor.
  SimulationPredictor(const scene::SceneMirror* mirror, const SimulationPredictorConfig& config, const fusion::VoxelGrid& grid);

  /// Support for the mirror's current estimates, the robot at `current` and at
  /// q + horizon · `velocity`; poses are drawn with a seed derived from `stamp`.
  void Predict(Timestamp stamp, const scene::KinematicsData& current, const Eigen::VectorXd& velocity,
               fusion::HypothesisBatch* batch);

  /// A robot surface point that the mirror puts inside an object (at its mean pose).
  struct Penetration {
    Eigen::Vector3d p_W;
    int link;
    int object;
    double depth;  ///< m, > 0
  };
  /// Robot surface samples deeper than `margin` inside an object at `data` (mean poses), into
  /// `out` (cleared first; its storage is reused so the 1 kHz cycle does not allocate).
  void Penetrations(const scene::KinematicsData& data, double margin, std::vector<Penetration>* out) const;
  /// The SDF of a mirror object, or nullptr (environment objects have none).
  const scene::ObjectSdf* Sdf(int object) const;

 private:
  void Accumulate(const scene::KinematicsData& data, int object, int sample, const Eigen::Isometry3d& X_WO);

  const scene::SceneMirror* mirror_;
  SimulationPredictorConfig config_;
  fusion::VoxelGrid grid_;
  std::vector<int> objects_;                              // non-environment objects with an SDF
  std::vector<std::unique_ptr<scene::ObjectSdf>> sdf_;    // per entry of objects_
  std::vector<Eigen::AlignedBox3d> object_bounds_O_;      // per entry of objects_
  std::vector<std::vector<scene::SurfacePoint>> samples_;  // per link
  std::vector<Eigen::AlignedBox3d> link_bounds_L_;
  scene::KinematicsData ahead_;
  mutable scene::MirrorSnapshot snapshot_;  // reused per cycle
  std::vector<Eigen::Isometry3d> poses_;
  Eigen::VectorXd q_ahead_;
  fusion::internal::FlatKeyMap index_;
  std::vector<std::pair<fusion::VoxelKey, std::uint64_t>> hits_;  // voxel, bit per pose sample
};

}  // namespace contactfusion::predictor
