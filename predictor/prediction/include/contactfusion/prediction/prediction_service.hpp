#pragma once
/// @file
/// The whole pipeline behind one object: the scene mirror, the generators, the simulator
/// predictor and Null regions feeding the integrator; each cycle condensed, attributed and
/// checked for surprises. It cycles at the F/T rate (only the F/T source gates); tactile,
/// range, finger, motion and the simulator deliver at their own rates. Deterministic for a
/// given input stream (no wall clock). Built from loaded values (ServiceSetup); the io folder
/// loads them from a service YAML file (LoadServiceSetup).

#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "contactfusion/fusion/condenser.hpp"
#include "contactfusion/fusion/integrator.hpp"
#include "contactfusion/generators/finger_pose_generator.hpp"
#include "contactfusion/generators/force_torque_generator.hpp"
#include "contactfusion/generators/generators_config.hpp"
#include "contactfusion/generators/hand_model.hpp"
#include "contactfusion/generators/motion_support_generator.hpp"
#include "contactfusion/generators/range_generator.hpp"
#include "contactfusion/generators/tactile_generator.hpp"
#include "contactfusion/generators/simulator_support_generator.hpp"
#include "contactfusion/prediction/contact_attribution.hpp"
#include "contactfusion/prediction/contact_confidence.hpp"
#include "contactfusion/prediction/depth_preparer.hpp"
#include "contactfusion/prediction/force_apportioning.hpp"
#include "contactfusion/prediction/null_regions.hpp"
#include "contactfusion/prediction/surprise_detector.hpp"
#include "contactfusion/prediction/surprise_hold.hpp"
#include "contactfusion/prediction/touch_episodes.hpp"
#include "contactfusion/scene/object_config.hpp"
#include "contactfusion/scene/pose_refiner.hpp"
#include "contactfusion/scene/robot_config.hpp"
#include "contactfusion/scene/scene_mirror.hpp"

namespace contactfusion::predictor {

/// The service's own settings (the keys of config/service.yaml).
struct ServiceConfig {
  std::string robot;       ///< robot config or URDF
  std::string objects;     ///< object list ("" for none)
  std::string generators;  ///< generator config ("" for defaults)
  std::string fusion;      ///< integrator + condenser config, the `fuse` format ("" for defaults)
  /// The contacts' confidence model (contact_confidence.hpp; "" for none: every contact 0.5).
  std::string confidence;
  /// Contacts whose confidence is below this are left out of the cycle output (0: keep all).
  double min_confidence{0.0};
  /// Contacts that no feeling source (ft, tactile, finger) has evidence in are left out, when
  /// one of them is fused (contact_confidence.hpp, SelectionRules).
  bool require_felt{true};
  /// When no contact reaches min_confidence, the strongest felt one is reported anyway.
  bool keep_strongest{true};
  std::string simulator{"sampled"};  ///< sampled | mean_pose | off
  double inside_robot_margin{0.005};  ///< Null inside the robot's spheres shrunk by this (0: off)
  bool null_seen_through{true};       ///< Null where the latest depth image sees through
  /// The generators whose hypotheses are fused (of ft, tactile, range, finger, motion); the
  /// rest still read their sensors, and the F/T still paces the cycles with empty batches.
  std::vector<std::string> sources{"ft", "tactile", "range", "finger", "motion"};
  bool refine{true};  ///< refine an object's pose from its touches (needs the sampled simulator)
  /// Where a contact on an object whose touches refined it is reported (centroid, surface
  /// point, its events): false, where the robot's kinematics puts it; true, moved by the
  /// kinematic error those touches estimated at the contact's link and this configuration
  /// (the common offset b + the joint origins' B z), i.e. in the world as the camera sees it,
  /// the frame of the refined poses. The point on the link (p_L) is the same either way.
  bool contacts_in_camera_frame{false};
  /// s: an unexpected contact is reported as a surprise once it has held this long, cycle
  /// after cycle (surprise_hold.hpp): one reading period of the slowest felt sensor (the
  /// tactile arrays' 10 ms at 100 Hz), over which the fusion's contacts may still change;
  /// 0: at once. Missing contacts are reported at once.
  double surprise_hold{0.01};
  /// Hz: how often the simulator predicts (at most the F/T rate). Its Support looks 50 ms
  /// ahead, so 100 Hz loses little and costs a tenth of predicting every F/T reading.
  double simulator_rate{100};
  /// Hz: how often motion support predicts (its velocity still takes every joint state). Its
  /// Support also looks 50 ms ahead, over which 10 ms of motion moves little.
  double motion_rate{100};
  /// Hz: how often stored entries are re-checked against the robot's moving interior
  /// (incoming hypotheses are checked at every cycle; a new depth image re-checks at once).
  double null_refresh_rate{100};

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("robot", &robot);
    a->Visit("objects", &objects);
    a->Visit("generators", &generators);
    a->Visit("fusion", &fusion);
    a->Visit("confidence", &confidence);
    a->Visit("min_confidence", &min_confidence);
    a->Visit("require_felt", &require_felt);
    a->Visit("keep_strongest", &keep_strongest);
    a->Visit("simulator", &simulator);
    a->Visit("inside_robot_margin", &inside_robot_margin);
    a->Visit("null_seen_through", &null_seen_through);
    a->Visit("sources", &sources);
    a->Visit("refine", &refine);
    a->Visit("contacts_in_camera_frame", &contacts_in_camera_frame);
    a->Visit("surprise_hold", &surprise_hold);
    a->Visit("simulator_rate", &simulator_rate);
    a->Visit("motion_rate", &motion_rate);
    a->Visit("null_refresh_rate", &null_refresh_rate);
  }
};

/// Wall-clock cost of the latest call per stage (µs), for benchmarks and logs only: the
/// outputs never depend on it.
struct StageTimes {
  double joint_state_us{0}, motion_us{0}, finger_us{0}, simulator_us{0}, force_torque_us{0}, integrator_us{0},
      condense_us{0}, confidence_us{0}, attribution_us{0};
};

/// One fusion cycle's output.
struct CycleOutput {
  Timestamp stamp;
  std::vector<AttributedContact> contacts;
  std::vector<ContactEvent> events;
  std::vector<SurpriseEvent> surprises;
  fusion::RejectionCounts rejected;  ///< since the previous cycle
  /// Objects whose belief this cycle refined from their touches: the simulator's posterior
  /// given the mirror's estimate, the camera's points and the touches (the mirror's estimate
  /// itself stays what perception sent: counting the touches and the camera once each), in
  /// the world (ObjectPose).
  std::vector<std::pair<scene::ObjectIndex, scene::PoseEstimate>> refined;
};

/// @throws LoadError naming `name` and the key when a rate, source or simulator mode is invalid.
void ValidateServiceConfig(const ServiceConfig& config, const std::string& name);

/// Everything the service is built from, loaded: its settings, the robot, the objects of the
/// mirror, the generators' and the fusion's configuration.
struct ServiceSetup {
  std::string name{"service"};  ///< names the setup in messages (its file, when loaded from one)
  ServiceConfig config;
  scene::Robot robot;
  std::vector<scene::SceneObject> objects;
  generators::GeneratorsConfig generators;
  fusion::IntegratorSpec integrator;
  fusion::CondenserSpec condenser;
  ConfidenceConfig confidence;  ///< the model (min_confidence is the config's)
};

/// Where a recording of the service's batches goes (io's JSON Lines writer implements it).
class BatchRecorder {
 public:
  virtual ~BatchRecorder() = default;
  /// A source as it was plugged, so a replay builds the same integrator.
  virtual void OnPlug(const std::string& source, const fusion::SourceSettings& settings, Timestamp stamp) = 0;
  /// A batch as it is handed to the integrator.
  virtual void OnBatch(const std::string& source, const fusion::HypothesisBatch& batch) = 0;
};

class PredictionService {
 public:
  /// @throws LoadError naming `setup.name` and the key when a setting is out of range.
  explicit PredictionService(ServiceSetup setup);
  ~PredictionService();

  /// Each input returns a refusal when it is refused (nothing changes then), also counted by
  /// kind in refusals().
  std::optional<Refusal> OnJointState(Timestamp stamp, const std::vector<std::string>& names,
                                          const std::vector<double>& positions);
  std::optional<Refusal> OnWrench(const generators::WrenchReading& reading);
  std::optional<Refusal> OnTactile(const generators::TactileReading& reading);
  std::optional<Refusal> OnDepth(const generators::DepthImage& image);
  /// OnDepth in two halves, for a caller that computes the expensive one on another thread:
  /// depth_preparer()->Prepare(image, a copy of mirror().kinematics() taken where the image
  /// entered the stream, &prepared), then, on the fusion thread, CommitDepth. The preparer is
  /// nullptr when range is not fused (or no camera); never touched by the service itself
  /// except in OnDepth and DeferDepth, which must then not run concurrently with Prepare.
  DepthPreparer* depth_preparer();
  std::optional<Refusal> CommitDepth(const generators::DepthImage& image, PreparedDepth* prepared);
  /// The same split within one thread (a replay of such a stream): prepares now, with the
  /// current kinematics, and commits at the next CommitDeferredDepth (oldest first).
  std::optional<Refusal> DeferDepth(std::shared_ptr<const generators::DepthImage> image);
  std::optional<Refusal> CommitDeferredDepth();
  std::optional<Refusal> OnObjectPose(const std::string& object, const scene::PoseEstimate& estimate);
  /// A batch of another robot's server (multi-robot sharing, paper §VII), its positions
  /// already in this robot's world frame. Its source is plugged on first use under `source`
  /// (which must not be one of this service's generators), typed by the batch, never gating.
  std::optional<Refusal> OnSharedBatch(const std::string& source, fusion::HypothesisBatch batch);
  /// Takes the next wrench as the F/T bias; captures the finger references.
  void Tare();
  void Reset();
  /// Plugs or unplugs a source at run time (e.g. a sensor driver restarting); on refusal the
  /// integrator's reason (unknown_source, already_plugged, invalid_settings) as the detail.
  std::optional<Refusal> Plug(const std::string& source, const fusion::SourceSettings& settings, Timestamp stamp);
  std::optional<Refusal> Unplug(const std::string& source, Timestamp stamp);
  /// The settings `source` was plugged with when the service was built (its defaults, or the
  /// fusion config's); none for a source it did not plug.
  std::optional<fusion::SourceSettings> BuiltSettings(const std::string& source) const;

  /// The cycles completed since the last call, into `out` (replaced). The service keeps the
  /// vector handed in as storage for the next cycles, so a caller that passes the same vector
  /// every time gets its cycles without heap allocation in steady state.
  void TakeCycles(std::vector<CycleOutput>* out);
  /// The same, into a new vector (allocates; for tools and tests).
  std::vector<CycleOutput> TakeCycles();
  std::vector<fusion::SourceStatus> Health() const { return integrator_->Sources(); }
  /// The name a source was plugged under ("ft", "range", ...); empty for an unknown id.
  std::string_view SourceName(fusion::SourceId id) const { return integrator_->SourceName(id); }
  /// Every input refused since construction, by kind.
  const RefusalCounts& refusals() const { return refusals_; }
  const scene::SceneMirror& mirror() const { return *mirror_; }
  /// What the simulator predicts object `object` from: the depth posterior once the camera
  /// has seen it, else the mirror's estimate. @pre a mirror object.
  /// In the robot's kinematics: where its hand would touch the object, so what a controller
  /// reaching with those kinematics aims at.
  scene::PoseEstimate ObjectBelief(scene::ObjectIndex object) const;
  /// The object's pose in the world, as the camera sees it, refined by the touches with the
  /// hand–eye offset between the two taken out (what CycleOutput::refined carries): = the
  /// ObjectBelief where the robot's depth camera has hand_eye_sigma 0. @pre a mirror object.
  scene::PoseEstimate ObjectPose(scene::ObjectIndex object) const;
  /// The latest cycle's robot surface points that the mirror puts inside an object (at its
  /// estimate), however shallow; the surprise detector applies its margin. Empty without the
  /// simulator.
  const std::vector<generators::SimulatorSupportGenerator::Penetration>& penetrations() const { return penetrations_; }
  const StageTimes& stage_times() const { return times_; }
  const fusion::HypothesisSpace& space() const { return integrator_->space(); }
  const fusion::CondenserSpec& condenser() const { return condenser_; }

  /// From now on, hands every batch to `recorder` (after plug events for every source, with
  /// their settings); nullptr stops recording. @pre `recorder` outlives the recording.
  void Record(BatchRecorder* recorder);

 private:
  void Build(ServiceSetup setup);
  std::optional<Refusal> Counted(std::optional<Refusal> refusal);
  bool Fused(const std::string& source) const;
  void Add(const std::string& source, fusion::HypothesisBatch* batch);
  void OnCycle(Timestamp stamp);
  void RefineFromTouches(CycleOutput* out);  // scene refinement from earlier touches (OnCycle)
  void InCameraFrame(CycleOutput* out);  // contacts_in_camera_frame (OnCycle)
  Eigen::Vector3d KinematicError(int object, int link);  // b + B z of the object's touches at the link
  Eigen::Matrix<double, 3, Eigen::Dynamic> KinematicOffsetBasis(const Eigen::Vector3d& place) const;

  ServiceConfig config_;
  generators::GeneratorsConfig generators_config_;
  fusion::CondenserSpec condenser_;
  ConfidenceConfig confidence_;
  ConfidenceSources confidence_sources_;
  SelectedContacts selected_;  // this cycle's confidences (of the reported contacts)
  std::unique_ptr<scene::SceneMirror> mirror_;
  std::unique_ptr<generators::HandModel> hand_;
  std::unique_ptr<scene::SphereModel> robot_spheres_;
  std::unique_ptr<generators::ForceTorqueGenerator> ft_;
  std::unique_ptr<generators::TactileGenerator> tactile_;
  std::unique_ptr<DepthPreparer> depth_;
  PreparedDepth prepared_;  // OnDepth's, reused
  struct Deferred {
    std::shared_ptr<const generators::DepthImage> image;
    PreparedDepth prepared;
  };
  std::deque<Deferred> deferred_;
  std::unique_ptr<generators::FingerPoseGenerator> finger_;
  std::unique_ptr<generators::MotionSupportGenerator> motion_;
  std::unique_ptr<generators::SimulatorSupportGenerator> simulator_;
  std::unique_ptr<fusion::Integrator> integrator_;
  std::shared_ptr<SeenThroughRegion> seen_through_;
  std::shared_ptr<InsideRobotRegion> inside_robot_;
  std::vector<Eigen::Vector3d> observed_;  // the latest range hypotheses' points, for the simulator
  std::unique_ptr<ContactAttributor> attributor_;
  SurpriseDetector surprise_;
  SurpriseHold surprise_hold_;
  SurpriseDetector::Beliefs beliefs_;  // reused each cycle
  scene::MirrorSnapshot snapshot_;     // reused each cycle
  fusion::CondenseScratch scratch_;
  ForceScratch force_scratch_;
  std::vector<fusion::Contact> contacts_;
  fusion::HypothesisBatch batch_, last_support_, support_;
  std::vector<generators::SimulatorSupportGenerator::Penetration> penetrations_;  // reused each cycle
  const Eigen::VectorXd no_velocity_;  // without motion support: the simulator assumes none
  std::vector<CycleOutput> cycles_;  // the first cycles_used_ are completed; the rest is reusable storage
  std::size_t cycles_used_ = 0;
  fusion::RejectionCounts pending_;
  bool tare_next_{false};
  std::optional<Timestamp> next_prediction_;  // the simulator's next due stamp
  std::optional<Timestamp> next_motion_;      // motion support's next due stamp
  std::optional<Timestamp> next_null_refresh_;  // the robot interior's next re-check of stored entries
  // Places touched per object (refinement input), and how many were used last.
  std::unique_ptr<TouchEpisodes> touches_;
  std::map<int, std::size_t> refined_with_;
  Eigen::VectorXd touch_z_;  // KinematicError's, its storage reused
  std::map<int, std::vector<scene::TouchPatch>> patches_;  // per object, one per place of touches_

  std::map<std::string, fusion::SourceSettings> built_settings_;
  StageTimes times_;
  RefusalCounts refusals_;
  BatchRecorder* record_{nullptr};
};

}  // namespace contactfusion::predictor
