#pragma once
/// @file
/// The simulator-in-the-loop predictor (paper §V-G; Support): robot–object contacts and near
/// contacts in the scene mirror, at the current configuration and at the one predicted
/// `horizon` seconds ahead, emitted as Support on the robot's surface. `mean_pose` is the
/// paper's (binary 0.5 at the mean object pose); `sampled` spreads over K poses drawn from each
/// object's pose distribution: p = weight × fraction / max fraction. That distribution is the
/// mirror's estimate (the prior) or, once the depth camera has seen the object, the posterior
/// given those points (Observe): sensing narrows what the simulator predicts.
/// Fast path: a signed distance field per object (built once) queried at the robot's surface
/// samples.

#include <Eigen/Core>

#include <memory>
#include <optional>
#include <vector>

#include "contactfusion/common/timestamp.hpp"
#include "contactfusion/fusion/internal/flat_key_map.hpp"
#include "contactfusion/fusion/null_region.hpp"
#include "contactfusion/fusion/types.hpp"
#include "contactfusion/fusion/voxel_key.hpp"
#include "contactfusion/scene/indices.hpp"
#include "contactfusion/scene/object_sdf.hpp"
#include "contactfusion/scene/pose_refiner.hpp"
#include "contactfusion/scene/scene_mirror.hpp"
#include "contactfusion/scene/sphere_model.hpp"
#include "contactfusion/scene/surface_samples.hpp"

namespace contactfusion::generators {

struct SimulatorSupportConfig {
  enum class Mode { kMeanPose, kSampled };
  Mode mode{Mode::kSampled};
  int samples{16};                     ///< K poses per object and cycle (sampled mode), ≤ 64
  double near_contact_distance{0.01};  ///< m
  double weight{0.5};                  ///< the paper's value
  double horizon{0.05};                ///< s
  double sdf_resolution{0.005};        ///< m
  /// Sampled mode: > 0 grades the Support by the robot point's distance d to the object,
  /// λ²/(λ² + d²) (1 in contact), as Eq. (5) grades range evidence; 0: binary within near.
  double graded_lambda{0.005};
  /// Sampled mode: draw from each object's posterior given the observed depth points (below).
  bool condition_on_depth{true};
  /// m, of an observed point off the object's surface (voxel, camera error). 5 mm: with 1 cm
  /// the posterior claimed 4× the variance of its errors (their Mahalanobis distance in the
  /// camera's frame, median 0.6 against χ²₃'s 2.37) and leaned on the prior; with 5 mm, median
  /// 1.0–1.4 — still on the safe side, for the held points' errors are not independent.
  double depth_sigma{0.005};
  double depth_robust_scale{0.01};  ///< m, Cauchy scale: points of other things lose their pull
  int depth_max_points{60};       ///< per object, evenly subsampled (bounds cost and overconfidence)
  int depth_min_points{10};       ///< fewer constrain too little: the prior is used
  /// m per axis: how far the robot's kinematics may put its hand from where the camera sees
  /// things (the hand–eye calibration). With touches, their common offset is estimated within
  /// it (scene::RefinerConfig::touch_offset_sigma): the object's pose stays where the camera
  /// puts it and the prediction takes it where the hand felt it. 0: one frame.
  double hand_eye_sigma{0.0};
  /// The posterior is tracked: each solve for the same estimate of an object starts where the
  /// last one ended (the object has not moved between images; each image is a new sample of
  /// its surface), not from the estimate. A new estimate's first solve is multi-started (its
  /// mean and ±1σ along each axis, the lowest posterior cost kept). false: every solve so.
  bool track_posterior{true};
};

class SimulatorSupportGenerator {
 public:
  /// Builds each object's SDF (environment objects, e.g. the table, are skipped) and the
  /// robot's surface samples. @pre `mirror` outlives the predictor.
  SimulatorSupportGenerator(const scene::SceneMirror* mirror, const SimulatorSupportConfig& config, const fusion::VoxelGrid& grid);

  /// Support for the mirror's current estimates, the robot at `current` and at
  /// q + horizon · `velocity`; poses are drawn with a seed derived from `stamp`.
  void Predict(Timestamp stamp, const scene::KinematicsData& current, const Eigen::VectorXd& velocity,
               fusion::HypothesisBatch* batch);

  /// Points the depth camera sees (world frame): the range generator's scene points (every
  /// few pixels, not the robot) or its hypotheses near the robot. Each is given to the object
  /// whose surface at its estimate lies nearest (within 3σ of its position + 1 cm; points on
  /// environment objects such as the table are left out), and each object with enough points
  /// gets the posterior pose: MAP by
  /// RefinePose with a Cauchy loss, covariance H⁻¹. What the hand hides, earlier images saw
  /// (the scene holds still unless seen otherwise): an object's points are this image's,
  /// completed up to depth_max_points by the latest of earlier images', less those
  /// `seen_through` (the camera's free space with this image in it, when given) contains. An
  /// object whose estimate changes falls back to its prior until the next call. Sampled mode
  /// with condition_on_depth.
  void Observe(const std::vector<Eigen::Vector3d>& points_W, const fusion::NullRegion* seen_through = nullptr);
  /// After Observe, what the depth images say of objects they found nothing of: an object
  /// whose core at its estimate — its bounds' centre and the corners of its bounds shrunk by
  /// half — has been seen through point by point (by this image or earlier ones since the
  /// object was last found or its estimate changed) is absent where believed — standing on a
  /// support (an environment object just below its estimate), a core point is also ruled out
  /// by the one above or below it seen through, where its cross-sections are the same (see
  /// RuledOutOnItsSupport); an object the camera finds — depth_min_points of its points farther than kRobotClearance from `robot`
  /// (the hand inside the believed volume is seen there too) — is not.
  void ObserveFreeSpace(const fusion::NullRegion& seen_through, const scene::SphereModel& robot);
  static constexpr double kRobotClearance = 0.03;  ///< m: the hand's calibration and the depth noise, with margin
  /// Places where the robot touched object `object` (its surface passes through each, to
  /// about `sigma`): from now on its posterior is given its depth points and these together
  /// (scene refinement), recomputed at once; an empty list drops them.
  /// `patches`, when given, one per place: the touch as the robot's surface around the place
  /// (scene::TouchPatch), which then stands for it; a place without one (or with an empty
  /// one) enters as the point.
  void SetTouches(int object, const std::vector<Eigen::Vector3d>& places, double sigma,
                  const std::vector<scene::TouchPatch>& patches = {});
  bool Absent(int object) const;
  /// Absent where believed and not found by any image since its estimate came: then the
  /// belief is that estimate itself, so the camera's verdict is about the very volume the
  /// robot is predicted to touch (an object found earlier is believed where it was found).
  bool AbsentNeverFound(int object) const;
  /// The distribution the sampled mode draws object `object` from (prior or posterior): where
  /// the robot's own kinematics finds it, its touches' offset from the camera taken out.
  const scene::PoseEstimate& SamplingEstimate(int object) const;
  /// The object's pose in the world as the camera sees it (prior or posterior): = the
  /// SamplingEstimate but for the touches' offset (SimulatorSupportConfig::hand_eye_sigma).
  const scene::PoseEstimate& WorldEstimate(int object) const;
  /// What object `object`'s touches say of the robot's kinematic error (scene::RefinedPose):
  /// the common offset b and the joint origins' coordinates z, a robot point q being at
  /// q + b + B z in the camera's frame. False (b 0, z untouched) without a current posterior;
  /// z's storage is reused when its size is the same.
  bool TouchOffsets(int object, Eigen::Vector3d* b, Eigen::VectorXd* z) const;

  /// A robot surface point that the mirror puts inside an object (at its mean pose).
  struct Penetration {
    Eigen::Vector3d p_W;
    scene::LinkIndex link;
    scene::ObjectIndex object;
    double depth;  ///< m, > 0
  };
  /// Robot surface samples deeper than `margin` inside an object at `data` (the mean of each
  /// object's SamplingEstimate: the depth posterior once the camera has seen it), into
  /// `out` (cleared first; its storage is reused so the 1 kHz cycle does not allocate).
  void Penetrations(const scene::KinematicsData& data, double margin, std::vector<Penetration>* out) const;
  /// The SDF of a mirror object, or nullptr (environment objects have none).
  const scene::ObjectSdf* Sdf(int object) const;

 private:
  void Accumulate(const scene::KinematicsData& data, int object, int sample, const Eigen::Isometry3d& X_WO);
  const scene::PoseEstimate& Estimate(int object, bool as_touched) const;  // SamplingEstimate or WorldEstimate
  // SamplingEstimate (as touched) or WorldEstimate on snapshot_.
  const scene::PoseEstimate& FromSnapshot(std::size_t entry, bool as_touched = true) const;
  bool Current(std::size_t entry) const;  // its posterior is of the estimate on snapshot_
  std::optional<std::size_t> EntryOf(int object) const;  // its entry of objects_, if it has one
  // Core point k of entry e in its frame: 0–7 the corners of its bounds shrunk by half (bit 0
  // x, 1 y, 2 z: + when set), 8 the centre.
  Eigen::Vector3d CorePoint(std::size_t e, int k) const;
  // The core points of entry e that the points seen through rule out because the object stands
  // on a support (an environment object just below its estimate): those above or below one
  // seen through; 0 when it stands on none.
  unsigned RuledOutOnItsSupport(std::size_t e, const scene::PoseEstimate& estimate) const;
  // Whether entry e's cross-sections across axis `up` of its frame at heights u and v are the
  // same, to its distance field's resolution.
  bool SameCrossSection(std::size_t e, int up, double u, double v) const;

  const scene::SceneMirror* mirror_;
  SimulatorSupportConfig config_;
  fusion::VoxelGrid grid_;
  std::vector<int> objects_;                              // non-environment objects with an SDF
  std::vector<std::unique_ptr<scene::ObjectSdf>> sdf_;    // per entry of objects_
  std::vector<Eigen::AlignedBox3d> object_bounds_O_;      // per entry of objects_
  struct Environment {
    int object;                   // its mirror index
    Eigen::AlignedBox3d bounds_O;  // its bounds in its frame
  };
  std::vector<Environment> environment_;                  // what objects may stand on (e.g. the table)
  std::vector<std::vector<scene::SurfacePoint>> samples_;  // per link
  std::vector<Eigen::AlignedBox3d> link_bounds_L_;
  scene::KinematicsData ahead_;
  mutable scene::MirrorSnapshot snapshot_;  // reused per cycle
  std::vector<Eigen::Isometry3d> poses_;
  Eigen::VectorXd q_ahead_;
  fusion::internal::FlatKeyMap index_;
  struct Hit {
    fusion::VoxelKey key;
    std::uint64_t samples;  // bit per pose sample
    double closeness;       // graded mode: the largest λ²/(λ² + d²) of its robot points
  };
  std::vector<Hit> hits_;
  struct Posterior {
    bool valid{false};
    scene::PoseEstimate prior;  // the estimate it was computed from
    scene::PoseEstimate posterior;   // in the world (the camera's frame)
    scene::PoseEstimate as_touched;  // in the robot's kinematics (= posterior without touches)
    Eigen::Vector3d common_offset{Eigen::Vector3d::Zero()};  // the touches' offsets it ended at
    Eigen::VectorXd basis_coordinates;                       // (scene::RefinedPose)
  };
  std::vector<Posterior> posterior_;                     // per entry of objects_
  std::vector<std::vector<Eigen::Vector3d>> assigned_;    // per entry: its points in the latest image
  std::vector<std::vector<Eigen::Vector3d>> held_;        // per entry: the posterior's, newest first
  std::vector<Eigen::Vector3d> merged_;                   // Observe's, reused
  std::vector<double> association_radius_;                // per entry, of the latest Observe (m)
  std::vector<Eigen::Isometry3d> X_OW_;                   // per entry, of the latest Observe
  std::vector<bool> absent_;                              // per entry (ObserveFreeSpace)
  std::vector<unsigned> core_seen_;                       // per entry: core points seen through so far (bits)
  std::vector<Eigen::Matrix4d> core_pose_;                // per entry: the estimate they were seen at
  std::vector<bool> found_since_estimate_;                // per entry: an image found it since core_pose_ came
  std::vector<std::vector<Eigen::Vector3d>> touches_;     // per entry (SetTouches)
  double touch_sigma_{0.01};
  std::vector<std::vector<scene::TouchPatch>> patches_;  // per entry (SetTouches)
  const std::vector<scene::TouchPatch> no_patches_;
  std::vector<Eigen::Vector3d> points_, no_points_;      // UpdatePosterior's, reused
  std::vector<double> sigmas_;
  void UpdatePosterior(std::size_t entry);
};

}  // namespace contactfusion::generators
