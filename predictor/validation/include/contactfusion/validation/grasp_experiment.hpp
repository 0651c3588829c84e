#pragma once
/// @file
/// The grasping experiment (paper §VI-B; predictor/validation/README.md "The grasping
/// experiment"): a standing bottle that moves when pushed, the mirror believing it at its true
/// pose + the contract's noise, and the grasp primitive (predictor/grasp) run by each
/// controller of the scenario — open loop, on F/T-only contacts, on the fused ones — on the same
/// trials. Deterministic for a seed, whatever the job count: each trial and controller is
/// simulated on its own.

#include <Eigen/Core>

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "contactfusion/grasp/grasp_controller.hpp"
#include "contactfusion/io/readings.hpp"
#include "contactfusion/validation/scenario.hpp"
#include "contactfusion/validation/sensor_models.hpp"

namespace contactfusion::predictor {

/// One controller: the open-loop baseline, or the primitive on a service's contacts.
struct GraspControllerRow {
  std::string name;
  bool contacts{true};               ///< false: open loop (no service)
  std::vector<std::string> sources;  ///< of ft, tactile, range, finger, motion
  std::string simulator{"off"};      ///< off | mean_pose | sampled
  bool refine{false};

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("name", &name);
    a->Visit("contacts", &contacts);
    a->Visit("sources", &sources);
    a->Visit("simulator", &simulator);
    a->Visit("refine", &refine);
  }
};

/// The object that is grasped: which one of the world, how it moves.
struct GraspObjectConfig {
  std::string name{"bottle"};
  double mass{0.5};           ///< kg
  double friction{0.4};       ///< against the table
  double grip_friction{0.8};  ///< against the hand
  double grasp_height{0.07};  ///< m above its base where the hand aims
  /// m: its true position is its pose in the objects file + U(±lateral) across the approach
  /// and U(±depth) along it, drawn per trial.
  double lateral{0.02}, depth{0.02};
  /// m: as in the paper, the robot believes it off its path: perception's estimate is the
  /// truth + the contract's noise + U(off_centre[0], off_centre[1]) across the approach, to
  /// either side (drawn per trial; [0, 0]: the noise alone).
  std::vector<double> off_centre{0.03, 0.06};

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("name", &name);
    a->Visit("mass", &mass);
    a->Visit("friction", &friction);
    a->Visit("grip_friction", &grip_friction);
    a->Visit("grasp_height", &grasp_height);
    a->Visit("lateral", &lateral);
    a->Visit("depth", &depth);
    a->Visit("off_centre", &off_centre);
  }
};

struct GraspSuccessConfig {
  double min_rise{0.04};   ///< m the object must be above where it stood at the end
  double max_slip{0.01};   ///< m it may move in the hand during the hold

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("min_rise", &min_rise);
    a->Visit("max_slip", &max_slip);
  }
};

struct GraspScenarioConfig {
  /// Another grasp scenario this one starts from: its keys are kept unless set here (maps
  /// merged key by key). Paths inherited from it stay relative to its folder.
  std::string base;
  std::string name{"grasp"};
  std::string robot, objects, service;  ///< as the validation's (relative to the scenario file)
  GraspObjectConfig object;
  Eigen::Vector3d approach{1, 0, 0};    ///< horizontal direction of the hand's approach (world)
  std::map<std::string, double> home;   ///< the IK seed (rad)
  int trials{50};                       ///< per seed
  int max_seeds{100};                   ///< seeds one run may have
  int max_trials{1000};                 ///< trials per seed one run may have
  double settle{0.1};                   ///< s at rest before the approach (the F/T tared at its end)
  double max_time{25.0};                ///< s a trial may last
  double ik_rate{100};                  ///< Hz of the arm's inverse kinematics
  /// N: the F/T generator's contact threshold in this experiment (the service's generators
  /// file otherwise): a light object slides before the validation's 3 N is reached.
  double detection_threshold{1.0};
  SensorNoiseConfig noise;
  MirrorErrorConfig mirror_errors;      ///< link_offset, object_position_sigma, object_rotation_sigma_deg
  grasp::GraspControllerConfig controller;
  GraspSuccessConfig success;
  std::vector<GraspControllerRow> controllers;  ///< empty: open_loop, ft_only, fused

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("base", &base);
    a->Visit("name", &name);
    a->Visit("robot", &robot);
    a->Visit("objects", &objects);
    a->Visit("service", &service);
    a->Visit("object", &object);
    a->Visit("approach", &approach);
    a->Visit("home", &home);
    a->Visit("trials", &trials);
    a->Visit("max_seeds", &max_seeds);
    a->Visit("max_trials", &max_trials);
    a->Visit("settle", &settle);
    a->Visit("max_time", &max_time);
    a->Visit("ik_rate", &ik_rate);
    a->Visit("detection_threshold", &detection_threshold);
    a->Visit("noise", &noise);
    a->Visit("mirror_errors", &mirror_errors);
    a->Visit("controller", &controller);
    a->Visit("success", &success);
    a->Visit("controllers", &controllers);
  }
};

/// The three controllers of the issue: open_loop, ft_only (F/T contacts), fused (every source,
/// the sampled simulator, refinement).
std::vector<GraspControllerRow> DefaultGraspControllers();

/// Reads `path` strictly (paths relative to its folder). @throws LoadError (file: key).
GraspScenarioConfig LoadGraspScenario(const std::string& path);

/// One controller on one trial.
struct GraspOutcome {
  bool success{false};
  std::string failure;           ///< why not ("" on success)
  double push_m{0};              ///< the object's horizontal displacement before the hand closed
  int corrections{0};
  double time_to_grasp_s{-1};    ///< approach start → lift start; < 0 when it never closed
  double rise_m{0}, slip_m{0};   ///< at the end
  std::vector<grasp::ActedContact> acted;
};

struct GraspTrialResult {
  int seed{0}, trial{0};
  Eigen::Vector3d offset_W{Eigen::Vector3d::Zero()};        ///< true position − the objects file's
  Eigen::Vector3d belief_error_W{Eigen::Vector3d::Zero()};  ///< believed − true position (noise + off-centre)
  std::vector<GraspOutcome> controllers;  ///< per GraspResults::controllers
};

struct GraspControllerSummary {
  std::string name;
  int trials{0}, successes{0};
  double push_median_m{0}, corrections_mean{0}, time_to_grasp_median_s{0};
};

/// One trial as it happened, for the report's 3D view (sampled every 20 ms).
struct GraspView {
  int seed{0}, trial{0};
  std::string controller;
  std::vector<double> t;
  std::vector<Eigen::Vector3d> hand_W;      ///< the measured grasp point
  std::vector<Eigen::Vector3d> object_W;    ///< the object's true position
  std::vector<Eigen::Vector3d> believed_W;  ///< what the service believes (its depth posterior or refinement)
  std::vector<std::string> phase;
  std::vector<grasp::ActedContact> acted;
};

struct GraspResults {
  std::string scenario;
  std::vector<int> seeds;
  double object_radius{0}, object_height{0};  ///< m, of its bounds
  double object_base_z{0};  ///< its bounds' lowest z in its frame
  std::vector<GraspControllerSummary> controllers;
  std::vector<GraspTrialResult> trials;
  std::vector<GraspView> views;  ///< the first trial of the first seed, per controller
};

struct GraspTiming {
  double total_s{0};
  int jobs{1};
  std::vector<std::pair<std::string, double>> controller_s;  ///< CPU seconds simulating each
};

struct GraspOptions {
  std::vector<int> seeds{1};
  int trials{-1};  ///< < 0: the scenario's
  int jobs{1};
  std::function<void(double fraction, const std::string& what)> progress;
};

/// Where a trial's contacts come from: the robot's readings go in as its drivers deliver them,
/// the latest cycle's contacts come out. The experiment's own is an in-process
/// PredictionService; a test brings a server over DDS and the client library.
class GraspContactFeed {
 public:
  virtual ~GraspContactFeed() = default;
  /// One reading (joint state, wrench, tare, tactile, depth, object pose), in stamp order.
  virtual void Deliver(const Reading& reading) = 0;
  /// The contacts of the newest cycle received (kept until a newer one), `measured` the
  /// robot's kinematics now (its own model, at the encoders' reading).
  virtual void Latest(const scene::KinematicsData& measured, std::vector<AttributedContact>* out) = 0;
  /// What the feed believes of the object's position (the view's "believed"), if it can tell.
  virtual std::optional<Eigen::Vector3d> Believed() const { return std::nullopt; }
};

/// One trial of the experiment — trial `trial` of `seed`, exactly as RunGraspExperiment draws
/// and simulates it — with `row`'s controller on `feed`'s contacts (nullptr: open loop).
/// `pace(t)` is called before every step of simulated time t (s), for a caller that must keep
/// the simulation at the wall clock's rate. @throws LoadError for a bad scenario.
GraspOutcome RunGraspTrial(const GraspScenarioConfig& scenario, int seed, int trial, const GraspControllerRow& row,
                           GraspContactFeed* feed, const std::function<void(double t)>& pace = {});

/// @throws LoadError for a bad scenario or options (too many seeds or trials).
GraspResults RunGraspExperiment(const GraspScenarioConfig& scenario, const GraspOptions& options,
                                GraspTiming* timing = nullptr);

/// The table for the terminal: per controller success n/N (%), push median (cm), corrections
/// mean, time to grasp median (s).
std::string GraspTableText(const GraspResults& results);
/// results.json: `{"scenario", "seeds", "controllers": [{"name", "trials", "successes",
/// "push_median_m", "corrections_mean", "time_to_grasp_median_s"}], "trials": [{"seed",
/// "trial", "offset", "belief_error", "controllers": [{"name", "success", "failure", "push_m",
/// "corrections", "time_to_grasp_s", "rise_m", "slip_m", "contacts_acted": [{"t", "p",
/// "palm_side", "lateral", "shift"}]}]}]}`; lengths rounded to 1e-6, times to 1e-6.
void WriteGraspResultsJson(const GraspResults& results, const std::string& path);
/// timing.json: `{"total_s", "jobs", "controllers": {name: s}}`.
void WriteGraspTimingJson(const GraspTiming& timing, const std::string& path);
/// report.html: the table, the trials' outcomes and a 3D view (three.js inlined) of the views.
/// @throws LoadError naming a missing script and its Debian package, or `path`.
void WriteGraspReportHtml(const GraspResults& results, const std::string& path,
                          const std::string& three_js = "/usr/share/javascript/three/three.min.js");

}  // namespace contactfusion::predictor
