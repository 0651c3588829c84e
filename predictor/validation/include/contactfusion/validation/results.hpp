#pragma once
/// @file
/// What one run of the validation experiment measured (predictor/validation/README.md "Outputs"):
/// the rows of Table I, every touch with its ground truth and per-row result, and a few
/// touches' voxels for the report's 3D view. Plain data: the runner fills it, the writers
/// (validation_report.hpp) turn it into results.json and report.html.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "contactfusion/prediction/contact_confidence.hpp"
#include "contactfusion/scene/geometry.hpp"

namespace contactfusion::predictor {

/// The paper's Table I figures for a row, when it has them.
struct PaperFigures {
  int detected{0}, total{0};
  double error_m{0};  ///< ε mean
  double sigma_m{0};  ///< σ mean
};

/// One bin of a reliability diagram (touch_metrics.hpp).
struct ReliabilityBin {
  int count{0};
  double mean_confidence{0};
  double matched_share{0};  ///< of its contacts, the share that matched a region
};

/// One row of the table (aggregated over the touches that touched).
struct RowResult {
  std::string name;
  int detected{0};
  int total{0};            ///< touches that touched (dropped ones excluded)
  double error_mean_m{0};  ///< ε over detected touches
  double error_sd_m{0};
  double sigma_mean_m{0};
  double recall{0};              ///< matched regions / regions
  double precision{0};           ///< matched contacts / reported contacts (1 when none was reported)
  double spurious_per_touch{0};  ///< unmatched contacts / touches
  double top1_hit{0};            ///< share of touches whose strongest contact is within 2 cm of a region
  double top1_error_m{0};        ///< its distance to the nearest region, over touches where it is within 5 cm
  double delay_median_s{0};      ///< first ground-truth contact → first cycle with a contact near a region
  int delayed{0};                ///< touches with a delay (the median's sample)
  double calibration_error{0};   ///< expected calibration error of the contacts' confidence
  std::vector<ReliabilityBin> reliability;  ///< 10 bins over the measuring cycles' contacts
  double false_per_s{0};   ///< contact onsets during free motion and dropped touches, per second
  std::optional<PaperFigures> paper;
};

/// A contact of a measuring cycle, as results.json keeps it.
struct ReportedContact {
  Eigen::Vector3d centroid_W{Eigen::Vector3d::Zero()};
  double sigma_m{0};
  double total_likelihood{0};
  double peak_likelihood{0};
  double confidence{0};
  std::vector<std::string> sources;  ///< the sources with evidence in it
  std::string link;                  ///< the robot link it is on ("" when none)
  ContactFeatures features{};  ///< the confidence model's input (not in results.json)
};

/// One row's outcome on one touch.
struct TouchRowResult {
  bool measured{false};  ///< a fusion cycle at or after the stop was seen
  bool detected{false};  ///< at least one contact matched a region
  double error_m{0};     ///< ε: mean distance over the matched pairs
  double sigma_m{0};     ///< the matched contacts' mean σ
  std::vector<ReportedContact> contacts;   ///< every contact of the measuring cycle, strongest first
  std::vector<std::pair<int, int>> match;  ///< [region, contact] pairs
  int strongest{-1};                       ///< index of the strongest contact; -1 when none
  double strongest_distance_m{0};          ///< from it to the nearest region
  std::optional<double> delay_s;           ///< first ground-truth contact → first cycle with a contact near a region
};

struct TouchResult {
  std::string object;
  int direction{0};                                     ///< index in the object's approach list
  Eigen::Vector3d approach_W{Eigen::Vector3d::Zero()};  ///< unit direction of the guarded move
  bool dropped{false};                                  ///< never touched (or unreachable)
  std::string drop_reason;                              ///< why, when dropped
  std::vector<Eigen::Vector3d> ground_truth_W;          ///< force-weighted centroid per contact region
  double stop_time_s{0};                                ///< from the start of the move
  std::vector<TouchRowResult> rows;                     ///< same order as ValidationResults::rows
};

/// A voxel of the hypothesis space in the 3D view, coloured as the paper's Fig. 3.
struct ViewVoxel {
  enum class Class { kDiscarded, kAboveThreshold, kContact };
  Eigen::Vector3d p_W;
  double likelihood{0};
  Class cls{Class::kDiscarded};
};

/// A body drawn in the 3D view: a hand link where the service believes it, an object at its
/// true pose, or an object where the mirror believes it (a wireframe).
struct ViewBody {
  enum class Role { kHandLink, kObject, kBelievedObject };
  Role role{Role::kHandLink};
  std::string name;
  Eigen::Isometry3d X_W{Eigen::Isometry3d::Identity()};
  std::vector<scene::PlacedGeometry> shapes;
};

/// One touch seen by one row at its measuring cycle.
struct TouchView {
  int touch{0};     ///< index into touches
  std::string row;  ///< row name
  double voxel_size{0.005};
  std::vector<ViewVoxel> voxels;
  std::vector<Eigen::Vector3d> contacts_W;  ///< condensed contacts
  std::vector<Eigen::Vector3d> ground_truth_W;
  std::vector<ViewBody> bodies;  ///< the hand's links and the objects, to see which finger touched what
};

struct ValidationResults {
  std::string scenario;  ///< scenario name
  std::vector<int> seeds;
  std::vector<RowResult> rows;                   ///< per row, the median over seeds of each figure
  std::vector<std::vector<RowResult>> seed_rows;  ///< each seed's rows (same order as seeds)
  std::vector<TouchResult> touches;  ///< the first seed's touches
  std::vector<TouchView> views;      ///< selected touches for the 3D view
  int dropped{0};                    ///< touches that never touched
  int two_region_touches{0};         ///< touches with two or more ground-truth regions
  /// Every seed's and row's measuring-cycle contacts as (features, matched), when
  /// ValidationOptions::collect_confidence_samples.
  std::vector<std::pair<ContactFeatures, bool>> confidence_samples;
};

/// Wall-clock figures of a run (timing.json; never in results.json).
struct ValidationTiming {
  double total_s{0};
  double simulation_s{0};
  double fusion_s{0};
  int jobs{1};
};

}  // namespace contactfusion::predictor
