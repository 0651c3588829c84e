#pragma once
/// @file
/// A validation scenario (config/scenarios/builtin.yaml documents every key): the true world
/// (robot and objects), the service that watches it, the touches (objects and approach
/// directions), the sensor noise and the mirror's errors, the protocol's parameters and the
/// rows. The defaults are the experiment of predictor/validation/README.md.

#include <Eigen/Core>

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "contactfusion/validation/sensor_models.hpp"
#include "contactfusion/validation/results.hpp"

namespace contactfusion::predictor {

/// One object to touch: `directions` generated approach directions, or the explicit list.
struct TouchTargetConfig {
  std::string object;
  int directions{15};
  std::vector<Eigen::Vector3d> approaches;  ///< unit motion directions (world); overrides `directions`
  double azimuth_span_deg{120};  ///< generated azimuths spread over ± half of this around +x
  std::optional<double> aim_height;  ///< instead of protocol.aim_height

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("object", &object);
    a->Visit("directions", &directions);
    a->Visit("approaches", &approaches);
    a->Visit("azimuth_span_deg", &azimuth_span_deg);
    a->Visit("aim_height", &aim_height);
  }
};

/// What the mirror gets wrong (the contract's defaults).
struct MirrorErrorConfig {
  double link_offset{0.002};              ///< m, U(±) per axis on every joint origin
  double object_position_sigma{0.02};     ///< m per axis
  double object_rotation_sigma_deg{2.0};  ///< per axis
  /// Objects of the world the mirror does not have (an obstacle put in the hand's path); a
  /// touch of one aims where it really is.
  std::vector<std::string> unknown_to_mirror;
  /// Objects the mirror has that are not in the world (taken away).
  std::vector<std::string> absent_from_world;
  /// Objects whose estimate is off by U(moved_min, moved_max) m in a horizontal direction
  /// drawn uniformly, instead of the position noise (the rotation noise stays); the estimate's
  /// stated covariance stays the noise's: the perception does not know it is wrong.
  std::vector<std::string> moved;
  double moved_min{0.03}, moved_max{0.06};

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("link_offset", &link_offset);
    a->Visit("object_position_sigma", &object_position_sigma);
    a->Visit("object_rotation_sigma_deg", &object_rotation_sigma_deg);
    a->Visit("unknown_to_mirror", &unknown_to_mirror);
    a->Visit("absent_from_world", &absent_from_world);
    a->Visit("moved", &moved);
    a->Visit("moved_min", &moved_min);
    a->Visit("moved_max", &moved_max);
  }
};

struct ProtocolConfig {
  double speed{0.02};       ///< m/s, the guarded move
  double standoff{0.03};    ///< m before the surface the mirror expects (backed off 3 cm at a time when already in contact)
  double overshoot{0.04};   ///< m past it before the touch is given up
  double settle{0.1};       ///< s at rest before the move (the F/T is tared at its end)
  double hold{0.2};         ///< s held after the stop (the touch window's end)
  double gap{1.0};          ///< s between touches
  std::string tool_link{"palm"};
  Eigen::Vector3d tool_point{0, 0, 0.2};  ///< in tool_link; it moves along the direction
  double aim_height{0.5};  ///< aim at this fraction of the object's height (its bounds' z), centred
  std::map<std::string, double> posture;  ///< hand joints held during the move (rad)
  std::map<std::string, double> home;     ///< the IK seed (rad); unnamed joints 0
  double region_distance{0.015};  ///< m: ground-truth contact points this close are one region
  double detect_radius{0.05};     ///< m: a contact this close to the ground truth detects it
  double min_region_force{0.05};  ///< N: lighter regions are not ground truth

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("speed", &speed);
    a->Visit("standoff", &standoff);
    a->Visit("overshoot", &overshoot);
    a->Visit("settle", &settle);
    a->Visit("hold", &hold);
    a->Visit("gap", &gap);
    a->Visit("tool_link", &tool_link);
    a->Visit("tool_point", &tool_point);
    a->Visit("aim_height", &aim_height);
    a->Visit("posture", &posture);
    a->Visit("home", &home);
    a->Visit("region_distance", &region_distance);
    a->Visit("detect_radius", &detect_radius);
    a->Visit("min_region_force", &min_region_force);
  }
};

/// One row: which generators are fused and how.
struct RowConfig {
  std::string name;
  std::vector<std::string> sources;      ///< of ft, tactile, range, finger, motion
  std::string force_method{"line_of_action"};  ///< line_of_action | paper_lines
  std::string simulator{"off"};          ///< off | mean_pose | sampled
  bool refine{false};
  /// The paper's own method, nothing added: the service's min_confidence is not applied (the
  /// contacts still carry a confidence). The contract's Tactile, Force (paper_lines) and Range.
  bool paper_method{false};
  std::optional<PaperFigures> paper;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("name", &name);
    a->Visit("sources", &sources);
    a->Visit("force_method", &force_method);
    a->Visit("simulator", &simulator);
    a->Visit("refine", &refine);
    a->Visit("paper_method", &paper_method);
  }
};

struct ScenarioConfig {
  std::string name{"scenario"};
  std::string robot;    ///< the true robot (robot config), relative to the scenario file
  std::string objects;  ///< the true world's objects; the service's mirror uses its own list
  std::string service;  ///< service config: mirror objects, generators, fusion
  std::vector<TouchTargetConfig> targets;
  SensorNoiseConfig noise;
  MirrorErrorConfig mirror_errors;
  ProtocolConfig protocol;
  std::vector<RowConfig> rows;  ///< empty: the contract's nine rows
  int max_seeds{100};           ///< seeds one `validate --seeds A-B` run may have (each takes minutes)

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("name", &name);
    a->Visit("max_seeds", &max_seeds);
    a->Visit("robot", &robot);
    a->Visit("objects", &objects);
    a->Visit("service", &service);
    a->Visit("targets", &targets);
    a->Visit("noise", &noise);
    a->Visit("mirror_errors", &mirror_errors);
    a->Visit("protocol", &protocol);
    a->Visit("rows", &rows);
  }
};

/// Reads `path` strictly; relative paths become absolute against its folder; empty rows
/// become the contract's nine with the paper's figures. @throws LoadError (file:line: key).
ScenarioConfig LoadScenario(const std::string& path);

/// Makes `*file` (key `key` of the scenario at `path`) absolute against the scenario's folder.
/// @throws LoadError (file: key) when it is empty or names no file.
void ResolveScenarioFile(const std::string& path, const char* key, std::string* file);

/// Generates each target's approaches (when it lists none) and checks them; `key` names the
/// list in messages. @throws LoadError (file: key[i].field).
void PrepareTargets(const std::string& path, const std::string& key, std::vector<TouchTargetConfig>* targets);
/// @throws LoadError (file: key.field) for a negative or non-finite error, moved_min > moved_max.
void ValidateMirrorErrors(const std::string& path, const std::string& key, const MirrorErrorConfig& e);

/// The contract's rows (predictor/validation/README.md "Rows") with Table I's figures.
std::vector<RowConfig> ContractRows();

/// `count` approach directions toward an object in front of the robot: three elevations
/// (horizontal, 30° and 55° from above) × azimuths spread over ±span/2 around +x.
std::vector<Eigen::Vector3d> GenerateApproaches(int count, double azimuth_span_deg = 120);

}  // namespace contactfusion::predictor
