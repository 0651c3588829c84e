#include "contactfusion/prediction/prediction_service.hpp"

#include "contactfusion/common/keep_storage.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "contactfusion/common/error.hpp"
#include "contactfusion/scene/kinematics.hpp"

namespace contactfusion::predictor {
namespace {

// Microseconds since `start` (timing only).
double Since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
}

fusion::SourceSettings Source(fusion::HypothesisType type, double ttl_s, double silence_s, bool single, bool gating) {
  fusion::SourceSettings s;
  s.type = type;
  s.ttl = DurationFromSeconds(ttl_s);
  s.silence_timeout = DurationFromSeconds(silence_s);
  s.single_contact = single;
  s.gating = gating;
  return s;
}

// True when a stage running at `rate` Hz is due at `stamp` (5 % of a period early counts, so
// readings at that very rate with jitter are all taken), or time went back by more than a
// second (a new recording); then schedules its next stamp.
bool Due(std::optional<Timestamp>* next, Timestamp stamp, double rate) {
  const std::int64_t period = DurationFromSeconds(1.0 / rate).count();
  if (*next && stamp.ns() + period / 20 < (*next)->ns() && stamp.ns() >= (*next)->ns() - 1000000000) return false;
  *next = Timestamp(stamp.ns() + period);
  return true;
}

}  // namespace

void ValidateServiceConfig(const ServiceConfig& config, const std::string& name) {
  for (const auto& [key, rate] : {std::pair<const char*, double>{"simulator_rate", config.simulator_rate},
                                  {"motion_rate", config.motion_rate}, {"null_refresh_rate", config.null_refresh_rate}})
    CF_THROW_UNLESS(rate > 0 && std::isfinite(rate), name, ": ", key, ": expected a rate > 0 Hz, got ", rate);
  for (const std::string& s : config.sources)
    CF_THROW_UNLESS(s == "ft" || s == "tactile" || s == "range" || s == "finger" || s == "motion", name,
                    ": sources: got '", s, "', expected ft, tactile, range, finger or motion");
  CF_THROW_UNLESS(config.simulator == "sampled" || config.simulator == "mean_pose" || config.simulator == "off",
                  name, ": simulator: got '", config.simulator, "', expected sampled, mean_pose or off");
  CF_THROW_UNLESS(config.min_confidence >= 0 && config.min_confidence <= 1, name,
                  ": min_confidence: expected a probability in [0, 1], got ", config.min_confidence);
  CF_THROW_UNLESS(config.surprise_hold >= 0 && config.surprise_hold <= 60, name,
                  ": surprise_hold: expected a duration in [0, 60] s, got ", config.surprise_hold);
}

PredictionService::PredictionService(ServiceSetup setup) { Build(std::move(setup)); }

bool PredictionService::Fused(const std::string& source) const {
  return std::find(config_.sources.begin(), config_.sources.end(), source) != config_.sources.end();
}

void PredictionService::Build(ServiceSetup setup) {
  ValidateServiceConfig(setup.config, setup.name);
  config_ = std::move(setup.config);
  surprise_hold_ = SurpriseHold(config_.surprise_hold);
  condenser_ = setup.condenser;
  confidence_ = setup.confidence;
  generators_config_ = std::move(setup.generators);
  mirror_ = std::make_unique<scene::SceneMirror>(std::move(setup.robot), std::move(setup.objects));
  const scene::Robot& robot = mirror_->robot();
  const fusion::VoxelGrid grid(setup.integrator.space.voxel_size);

  // Sources: the fusion config may set them; the service's defaults keep the 1 kHz budget —
  // only the F/T gates, every other source delivers at its own rate.
  fusion::IntegratorSpec spec = setup.integrator;
  auto plug = [&](const std::string& name, const fusion::SourceSettings& defaults) {
    if (name != "ft" && name != "simulator" && !Fused(name)) return;
    if (!spec.sources.count(name)) spec.sources[name] = defaults;
  };
  const auto regular = fusion::HypothesisType::kRegular, support = fusion::HypothesisType::kSupport;
  if (robot.force_torque) {
    hand_ = std::make_unique<generators::HandModel>(robot, grid.voxel_size());
    ft_ = std::make_unique<generators::ForceTorqueGenerator>(hand_.get(), generators_config_.force_torque, grid);
    motion_ = std::make_unique<generators::MotionSupportGenerator>(hand_.get(), generators_config_.motion_support, grid);
    plug("ft", Source(regular, 0.01, 0.005, true, true));
    // Its Support lives until the next prediction is due (and a half period more).
    plug("motion", Source(support, std::max(0.01, 1.5 / config_.motion_rate), 0.05 + 1.0 / config_.motion_rate, false, false));
  }
  if (!robot.tactile_pads.empty()) {
    tactile_ = std::make_unique<generators::TactileGenerator>(robot, generators_config_.tactile, grid);
    plug("tactile", Source(regular, 0.02, 0.05, false, false));
  }
  robot_spheres_ = std::make_unique<scene::SphereModel>(robot.model);
  if (robot.depth_camera) {
    depth_ = std::make_unique<DepthPreparer>(robot, generators_config_.range, grid);
    // A depth image arrives late (a Kinect: ≈ 40 ms) every 33 ms: its entries must outlive
    // delay + period, or the evidence blinks off before each new image.
    plug("range", Source(regular, 0.1, 0.2, false, false));
  }
  if (!robot.compliant_joints.empty()) {
    finger_ = std::make_unique<generators::FingerPoseGenerator>(robot, generators_config_.finger_pose, grid);
    plug("finger", Source(regular, 0.01, 0.05, true, false));
  }
  if (config_.simulator != "off") {
    generators::SimulatorSupportConfig sim;
    sim.mode = config_.simulator == "mean_pose" ? generators::SimulatorSupportConfig::Mode::kMeanPose
                                               : generators::SimulatorSupportConfig::Mode::kSampled;
    if (robot.depth_camera) sim.hand_eye_sigma = robot.depth_camera->hand_eye_sigma;
    simulator_ = std::make_unique<generators::SimulatorSupportGenerator>(mirror_.get(), sim, grid);
    // Its Support lives until the next prediction is due (and a half period more).
    plug("simulator", Source(support, std::max(0.01, 1.5 / config_.simulator_rate), 0.05 + 1.0 / config_.simulator_rate, false, false));
  }
  built_settings_ = spec.sources;
  integrator_ = std::make_unique<fusion::Integrator>(spec);
  if (config_.inside_robot_margin > 0) {
    inside_robot_ = std::make_shared<InsideRobotRegion>(robot_spheres_.get(), config_.inside_robot_margin);
    integrator_->SetNullRegion("inside_robot", inside_robot_);
  }
  if (config_.null_seen_through && robot.depth_camera && Fused("range")) {
    seen_through_ = std::make_shared<SeenThroughRegion>(*robot.depth_camera, grid.voxel_size());
    integrator_->SetNullRegion("seen_through", seen_through_);
  }
  std::vector<fusion::SourceId> touch_sources;  // the sources that feel a touch
  for (const char* name : {"ft", "tactile", "finger"})
    if (Fused(name))
      if (auto id = integrator_->FindSource(name)) touch_sources.push_back(*id);
  touches_ = std::make_unique<TouchEpisodes>(std::move(touch_sources));
  auto ids = [&](const char* name) {
    std::vector<fusion::SourceId> out;
    if (auto id = integrator_->FindSource(name)) out.push_back(*id);
    return out;
  };
  // Only fused sources count (the F/T is plugged even when left out, to pace the cycles).
  auto fused = [&](const char* name) { return Fused(name) ? ids(name) : std::vector<fusion::SourceId>{}; };
  confidence_sources_ = {fused("ft"), fused("tactile"), fused("finger"), fused("range"), fused("motion"), ids("simulator")};
  attributor_ = std::make_unique<ContactAttributor>(mirror_.get());
  robot_spheres_->Update(mirror_->kinematics());
}

PredictionService::~PredictionService() = default;

void PredictionService::Record(BatchRecorder* recorder) {
  record_ = recorder;
  if (record_ == nullptr) return;
  // The sources as plug events, so `contactfusion fuse` replays the same integrator.
  const Timestamp t = integrator_->now().value_or(Timestamp(0));
  for (const auto& s : integrator_->Sources()) record_->OnPlug(s.name, s.settings, t);
}

void PredictionService::Add(const std::string& source, fusion::HypothesisBatch* batch) {
  const auto id = integrator_->FindSource(source);
  if (!id) return;
  // A source left out of the fusion is not plugged; the F/T still paces the cycles.
  if (source == "ft" && !Fused("ft")) batch->hypotheses.clear();
  batch->source = *id;
  if (record_ != nullptr) record_->OnBatch(source, *batch);
  auto start = std::chrono::steady_clock::now();
  const fusion::UpdateResult r = integrator_->Add(*batch);
  times_.integrator_us += Since(start);
  pending_ += r.rejected;
  if (r.cycle) OnCycle(r.cycle_stamp);
}

void PredictionService::OnCycle(Timestamp stamp) {
  if (cycles_used_ == cycles_.size()) cycles_.emplace_back();
  CycleOutput& out = cycles_[cycles_used_++];
  out.events.clear();  // contacts and surprises are cleared by their producers
  out.surprises.clear();
  out.refined.clear();
  out.stamp = stamp;
  out.rejected = pending_;
  pending_ = {};
  auto start = std::chrono::steady_clock::now();
  fusion::Condense(condenser_, integrator_->space(), &scratch_, &contacts_);
  times_.condense_us = Since(start);
  start = std::chrono::steady_clock::now();
  SelectContacts(confidence_, {config_.min_confidence, config_.require_felt, config_.keep_strongest}, confidence_sources_, &contacts_, &selected_,
                 &scratch_.spare);
  times_.confidence_us = Since(start);
  start = std::chrono::steady_clock::now();
  attributor_->Attribute(stamp, contacts_, mirror_->kinematics(), &out.contacts, &out.events);
  for (std::size_t i = 0; i < out.contacts.size(); ++i) {
    out.contacts[i].confidence = selected_.confidence[i];
    out.contacts[i].features = selected_.features[i];
  }
  // Only the reported contacts share the measured force: a left-out one explains none of it.
  ApportionForces(integrator_->space(), &out.contacts, &force_scratch_);
  if (simulator_) {
    simulator_->Penetrations(mirror_->kinematics(), 0.0, &penetrations_);  // every one: the detector applies its margin
    const std::size_t objects = mirror_->objects().size();
    beliefs_.sigma.assign(objects, 0.0);
    beliefs_.absent.assign(objects, false);
    beliefs_.absent_never_found.assign(objects, false);
    mirror_->Snapshot(&snapshot_);
    for (std::size_t o = 0; o < objects; ++o) {
      if (simulator_->Sdf(static_cast<int>(o)) == nullptr) continue;  // environment: never a surprise
      // How sure: what perception claims of the object, not the camera's posterior — that is
      // overconfident where the hand occludes the object (seen 2.7 cm off at σ 6 mm, which
      // made every touch from above a missing contact).
      beliefs_.sigma[o] = std::max(scene::PositionSigma(simulator_->SamplingEstimate(static_cast<int>(o))),
                                   scene::PositionSigma(snapshot_.objects[o]));
      beliefs_.absent[o] = simulator_->Absent(static_cast<int>(o));
      beliefs_.absent_never_found[o] = simulator_->AbsentNeverFound(static_cast<int>(o));
    }
    surprise_.Detect(stamp, out.contacts, last_support_, penetrations_, beliefs_, &out.surprises);
    surprise_hold_.Filter(stamp, &out.surprises);
  }
  times_.attribution_us = Since(start);
  if (simulator_ && config_.refine) RefineFromTouches(&out);
  if (simulator_ && config_.refine && config_.contacts_in_camera_frame) InCameraFrame(&out);
}

// A contact on a touched object, moved by what those touches say of the kinematics' error
// at its link (the refined posterior's b + B z): the refined pose is in the camera's frame,
// and a contact in the kinematics' frame lies off it by that error — the whole of the
// error, on the surface the touches moved the object to (measured: other objects, seed 1,
// the refined contacts 5.0 mm along the hand's 8 mm error, sampled's 4.1 mm).
void PredictionService::InCameraFrame(CycleOutput* cycle) {
  for (AttributedContact& a : cycle->contacts) {
    if (!a.object || !a.link) continue;
    const Eigen::Vector3d offset = KinematicError(static_cast<int>(a.object->value()), static_cast<int>(a.link->value()));
    a.contact.centroid_W += offset;
    a.surface_W += offset;
  }
  for (ContactEvent& e : cycle->events)
    if (e.object && e.link) e.p_W += KinematicError(static_cast<int>(e.object->value()), static_cast<int>(e.link->value()));
}

// b + σ (J_link − J_camera) z of `object`'s refined posterior at this configuration; zero
// where its touches refined nothing.
Eigen::Vector3d PredictionService::KinematicError(int object, int link) {
  Eigen::Vector3d b;
  if (refined_with_.count(object) == 0 || !simulator_->TouchOffsets(object, &b, &touch_z_)) return Eigen::Vector3d::Zero();
  const scene::Robot& robot = mirror_->robot();
  if (robot.joint_origin_sigma <= 0 || touch_z_.size() != 3 * static_cast<Eigen::Index>(robot.model.joints().size())) return b;
  const int camera = robot.depth_camera ? robot.depth_camera->link : -1;
  return b + robot.joint_origin_sigma * (scene::JointOriginDisplacement(robot.model, mirror_->kinematics(), link, touch_z_) -
                                         scene::JointOriginDisplacement(robot.model, mirror_->kinematics(), camera, touch_z_));
}

// Scene refinement from earlier touches (TouchEpisodes): each place where an object was
// touched joins the camera's points in the simulator's posterior of that object (one MAP
// estimate from the mirror's estimate, the depth points and the touches, each with its σ), so
// a touch is weighed against what the camera sees rather than replacing it.
// A touch enters as the robot's surface around its place (scene::TouchPatch), not as the
// place: the place is the contact's estimate, good to kTouchSigma, and every robot surface
// point but the true one lies outside the object, so a place taken as on the object's surface
// pushes that surface out (by 5–11 mm, measured). The patch says what is known — the object
// touched the robot somewhere within 3σ of the place and penetrates it nowhere — and is built
// when the place is, at that cycle's pose of the robot.
// The rule where touch and camera disagree: a place is kept when its distance to the surface
// of the current belief is within 3σ of what both allow, √(σ_touch² + σ_belief²); beyond, it
// is not where this object was touched (a felt contact on a neighbouring finger, another
// object) and is left out rather than bending the pose towards it.
// And a place must be on the robot when its episode ends (within its own σ of the surface):
// a felt contact that lasted into the hand's motion has its surface points averaged along the
// path, a point the robot never touched, and its patch — the robot's surface there moved onto
// it — lay 9 mm inside the true carton (a place 6.6 cm off the hand; exact robot, seed 1), which
// pushed the carton 6.5 mm along its ridge.
void PredictionService::RefineFromTouches(CycleOutput* cycle) {
  constexpr double kTouchSigma = 0.01;     // m: a condensed contact's place is good to about a centimetre
  constexpr double kPatchSpacing = 0.003;  // m: finer than the object field's grid
  CycleOutput& out = *cycle;
  touches_->Observe(out.contacts, 0.01, [&](int object, const Eigen::Vector3d& place) {
    const scene::ObjectSdf* sdf = simulator_->Sdf(object);
    if (sdf == nullptr) return true;
    if (!(std::abs(robot_spheres_->SignedDistance(place, 0.1)) <= kTouchSigma)) return false;
    const scene::PoseEstimate& now = simulator_->SamplingEstimate(object);
    const double sigma = std::hypot(kTouchSigma, scene::PositionSigma(now));
    return std::abs(sdf->Distance(now.X_WO.inverse() * place)) <= 3 * sigma;
  });
  for (const auto& [object, points] : touches_->places()) {
    if (simulator_->Sdf(object) == nullptr || refined_with_[object] == points.size()) continue;
    std::vector<scene::TouchPatch>& patches = patches_[object];
    while (patches.size() < points.size()) {  // the new places, at this cycle's pose of the robot
      patches.emplace_back();
      const Eigen::Vector3d& place = points[patches.size() - 1];
      attributor_->SurfacePatch(place, 3 * kTouchSigma, kPatchSpacing, &patches.back().points_W);
      patches.back().offset_basis = KinematicOffsetBasis(place);
    }
    simulator_->SetTouches(object, points, kTouchSigma, patches);
    out.refined.emplace_back(object, simulator_->WorldEstimate(object));  // the object's, not the hand's offset
    refined_with_[object] = points.size();
  }
}

// How the joint origins' errors move a touch at `place` from where the camera sees things, at
// this cycle's configuration: σ (J_link − J_camera) with J the JointOriginJacobian of the
// touching link (the robot's nearest to the place) and of the camera's — the joints both paths
// share cancel. Empty where the origins are exact or no link is near.
Eigen::Matrix<double, 3, Eigen::Dynamic> PredictionService::KinematicOffsetBasis(const Eigen::Vector3d& place) const {
  const scene::Robot& robot = mirror_->robot();
  int link = -1;
  if (robot.joint_origin_sigma > 0) robot_spheres_->SignedDistance(place, 0.1, &link);
  if (link < 0) return {};
  const int camera = robot.depth_camera ? robot.depth_camera->link : -1;
  return robot.joint_origin_sigma * (scene::JointOriginJacobian(robot.model, mirror_->kinematics(), link) -
                                     scene::JointOriginJacobian(robot.model, mirror_->kinematics(), camera));
}

std::optional<Refusal> PredictionService::Counted(std::optional<Refusal> refusal) {
  if (refusal) refusals_.Count(refusal->kind);
  return refusal;
}

std::optional<Refusal> PredictionService::OnJointState(Timestamp stamp, const std::vector<std::string>& names,
                                                           const std::vector<double>& positions) {
  times_ = {};
  auto start = std::chrono::steady_clock::now();
  if (auto e = mirror_->SetJointPositions(names, positions, stamp)) return Counted(std::move(e));
  robot_spheres_->Update(mirror_->kinematics());
  if (inside_robot_ && Due(&next_null_refresh_, stamp, config_.null_refresh_rate)) inside_robot_->Moved();
  times_.joint_state_us = Since(start);
  if (motion_) {
    if (auto e = motion_->AddJointState(stamp, mirror_->kinematics().q)) return Counted(std::move(e));  // the velocity, also for the simulator
    if (Fused("motion") && Due(&next_motion_, stamp, config_.motion_rate)) {
      start = std::chrono::steady_clock::now();
      motion_->Generate(&batch_);
      times_.motion_us = Since(start);
      Add("motion", &batch_);
    }
  }
  start = std::chrono::steady_clock::now();
  if (finger_ && Fused("finger") && !finger_->Generate(stamp, mirror_->kinematics(), &batch_)) {
    times_.finger_us = Since(start);
    Add("finger", &batch_);
  }
  return std::nullopt;
}

std::optional<Refusal> PredictionService::OnWrench(const generators::WrenchReading& raw) {
  if (!ft_) return Counted(Refusal{RefusalKind::kNotConfigured, "no F/T sensor in the robot config"});
  // A refused wrench must have no effect at all: checked before the tare and the simulator's
  // prediction, which would otherwise run at its stamp (a flood of NaN wrenches with stamps
  // in the future put the simulator's batches there, and its real ones became stale).
  if (!raw.finite())
    return Counted(Refusal{RefusalKind::kNotFinite, "nan: wrench is not finite"});
  // The driver's sign convention, once, here: everything after sees the wrench on the hand.
  generators::WrenchReading reading = raw;
  if (mirror_->robot().wrench_convention == scene::WrenchConvention::kMeasuredBySensor) {
    reading.force_S = -raw.force_S;
    reading.torque_S = -raw.torque_S;
  }
  if (tare_next_) {
    ft_->Tare(reading, mirror_->kinematics());
    tare_next_ = false;
  }
  if (simulator_ && Due(&next_prediction_, reading.stamp, config_.simulator_rate)) {
    const auto start = std::chrono::steady_clock::now();
    simulator_->Predict(reading.stamp, mirror_->kinematics(), motion_ ? motion_->Velocity() : no_velocity_, &last_support_);
    times_.simulator_us = Since(start);
    support_ = last_support_;
    Add("simulator", &support_);
  }
  const auto start = std::chrono::steady_clock::now();
  if (auto e = ft_->Generate(reading, mirror_->kinematics(), &batch_)) return Counted(std::move(e));
  times_.force_torque_us = Since(start);
  Add("ft", &batch_);  // the F/T gates: this fires the cycle
  return std::nullopt;
}

std::optional<Refusal> PredictionService::OnTactile(const generators::TactileReading& reading) {
  if (!tactile_) return Counted(Refusal{RefusalKind::kNotConfigured, "no tactile pads in the robot config"});
  if (auto e = tactile_->Generate(reading, mirror_->kinematics(), &batch_)) return Counted(std::move(e));
  Add("tactile", &batch_);
  return std::nullopt;
}

std::optional<Refusal> PredictionService::OnDepth(const generators::DepthImage& image) {
  if (!depth_) return Counted(Refusal{RefusalKind::kNotConfigured, "no depth camera in the robot config"});
  if (!Fused("range")) return std::nullopt;  // read but not fused: skip the 3 ms of work
  depth_->Prepare(image, mirror_->kinematics(), &prepared_);
  return CommitDepth(image, &prepared_);
}

scene::PoseEstimate PredictionService::ObjectBelief(scene::ObjectIndex object) const {
  if (simulator_ && simulator_->Sdf(object.value()) != nullptr) return simulator_->SamplingEstimate(object.value());
  return mirror_->Snapshot().objects.at(object.value());
}

scene::PoseEstimate PredictionService::ObjectPose(scene::ObjectIndex object) const {
  if (simulator_ && simulator_->Sdf(object.value()) != nullptr) return simulator_->WorldEstimate(object.value());
  return mirror_->Snapshot().objects.at(object.value());
}

DepthPreparer* PredictionService::depth_preparer() { return depth_ && Fused("range") ? depth_.get() : nullptr; }

std::optional<Refusal> PredictionService::CommitDepth(const generators::DepthImage& image, PreparedDepth* prepared) {
  if (!depth_) return Counted(Refusal{RefusalKind::kNotConfigured, "no depth camera in the robot config"});
  if (!Fused("range")) return std::nullopt;
  if (prepared->refusal) return Counted(std::move(*prepared->refusal));
  if (seen_through_) seen_through_->Update(image, prepared->X_WC);
  if (simulator_) {  // what the camera sees of the objects narrows the prediction
    if (!prepared->scene_points.empty()) {
      simulator_->Observe(prepared->scene_points, seen_through_.get());
    } else {  // scene points off: the object points near the robot
      observed_.clear();
      for (const fusion::Hypothesis& h : prepared->batch.hypotheses) observed_.push_back(h.p_W);
      simulator_->Observe(observed_, seen_through_.get());
    }
    if (seen_through_) simulator_->ObserveFreeSpace(*seen_through_, *robot_spheres_);
  }
  Add("range", &prepared->batch);
  return std::nullopt;
}

std::optional<Refusal> PredictionService::DeferDepth(std::shared_ptr<const generators::DepthImage> image) {
  if (!depth_) return Counted(Refusal{RefusalKind::kNotConfigured, "no depth camera in the robot config"});
  if (!image) return Counted(Refusal{RefusalKind::kInvalid, "no image"});
  Deferred d{std::move(image), {}};
  if (Fused("range")) depth_->Prepare(*d.image, mirror_->kinematics(), &d.prepared);
  deferred_.push_back(std::move(d));
  return std::nullopt;
}

std::optional<Refusal> PredictionService::CommitDeferredDepth() {
  if (deferred_.empty()) return Counted(Refusal{RefusalKind::kInvalid, "a depth commit without a deferred depth image before it"});
  Deferred d = std::move(deferred_.front());
  deferred_.pop_front();
  return CommitDepth(*d.image, &d.prepared);
}

std::optional<Refusal> PredictionService::OnObjectPose(const std::string& object, const scene::PoseEstimate& estimate) {
  const auto index = mirror_->FindObject(object);
  if (!index) return Counted(Refusal{RefusalKind::kUnknownName, "unknown object '" + object + "'"});
  if (auto e = mirror_->SetObjectEstimate(*index, estimate)) return Counted(std::move(e));
  refined_with_.erase(*index);  // a new estimate: the next cycle refines it with the touches so far
  return std::nullopt;
}

void PredictionService::Tare() {
  tare_next_ = true;
  if (finger_) finger_->Reset(mirror_->kinematics());  // the fingers at rest are the reference
}

namespace {
// The sources the service's own generators feed (Plug accepts only these; a shared source
// must be named otherwise).
bool IsGeneratorName(const std::string& source) {
  static const char* const kGenerators[] = {"ft", "tactile", "range", "finger", "motion", "simulator"};
  return std::find(std::begin(kGenerators), std::end(kGenerators), source) != std::end(kGenerators);
}

// The integrator's reason for refusing a plug or unplug, as a refusal.
std::optional<Refusal> FirstReason(const fusion::UpdateResult& r) {
  for (fusion::RejectReason reason : fusion::kAllRejectReasons)
    if (r.rejected[reason] > 0)
      return Refusal{reason == fusion::RejectReason::kUnknownSource ? RefusalKind::kUnknownName : RefusalKind::kInvalid,
                     std::string(fusion::ReasonName(reason))};
  return std::nullopt;
}
}  // namespace

std::optional<Refusal> PredictionService::Plug(const std::string& source, const fusion::SourceSettings& settings,
                                                   Timestamp stamp) {
  // Only the service's own generators feed sources: any other name would never deliver.
  if (!IsGeneratorName(source))
    return Counted(Refusal{RefusalKind::kUnknownName, "no generator '" + source + "' (ft, tactile, range, finger, motion, simulator)"});
  const fusion::UpdateResult r = integrator_->Plug(source, settings, stamp);
  if (!r.accepted) return Counted(FirstReason(r));
  if (r.cycle) OnCycle(r.cycle_stamp);
  return std::nullopt;
}

std::optional<Refusal> PredictionService::OnSharedBatch(const std::string& source, fusion::HypothesisBatch batch) {
  if (source.empty() || IsGeneratorName(source))
    return Counted(Refusal{RefusalKind::kInvalid, "a shared source needs a name of its own, not '" + source + "'"});
  for (const fusion::Hypothesis& h : batch.hypotheses)
    if (!h.p_W.allFinite() || !std::isfinite(h.likelihood))
      return Counted(Refusal{RefusalKind::kNotFinite, "shared batch of '" + source + "': a non-finite hypothesis"});
  if (!integrator_->FindSource(source)) {
    fusion::SourceSettings settings;
    settings.type = batch.type;
    settings.gating = false;  // another robot's evidence never holds this robot's cycles
    settings.silence_timeout = std::chrono::milliseconds(500);
    const fusion::UpdateResult r = integrator_->Plug(source, settings, batch.stamp);
    if (!r.accepted) return Counted(FirstReason(r));
    if (record_ != nullptr) record_->OnPlug(source, settings, batch.stamp);
    if (r.cycle) OnCycle(r.cycle_stamp);
  }
  Add(source, &batch);
  return std::nullopt;
}

std::optional<fusion::SourceSettings> PredictionService::BuiltSettings(const std::string& source) const {
  const auto it = built_settings_.find(source);
  if (it == built_settings_.end()) return std::nullopt;
  return it->second;
}

std::optional<Refusal> PredictionService::Unplug(const std::string& source, Timestamp stamp) {
  const fusion::UpdateResult r = integrator_->Unplug(source, stamp);
  if (!r.accepted) return Counted(FirstReason(r));
  if (r.cycle) OnCycle(r.cycle_stamp);
  return std::nullopt;
}

void PredictionService::Reset() {
  if (finger_) finger_->Reset(mirror_->kinematics());
}

void PredictionService::TakeCycles(std::vector<CycleOutput>* out) {
  out->swap(cycles_);
  out->resize(cycles_used_);  // the caller's old cycles become storage for the next ones
  cycles_used_ = 0;
}

std::vector<CycleOutput> PredictionService::TakeCycles() {
  std::vector<CycleOutput> out;
  TakeCycles(&out);
  return out;
}

}  // namespace contactfusion::predictor
