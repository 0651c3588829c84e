#pragma once
/// @file
/// What one run of the validation experiment measured (predictor/validation/README.md "Outputs"):
/// the rows of Table I, every touch with its ground truth and per-row result, and a few
/// touches' voxels for the report's 3D view. Plain data: the runner fills it, the writers
/// (validation_report.hpp) turn it into results.json and report.html.

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace contactfusion::predictor {

/// The paper's Table I figures for a row, when it has them.
struct PaperFigures {
  int detected{0}, total{0};
  double error_m{0};  ///< ε mean
  double sigma_m{0};  ///< σ mean
};

/// One row of the table (aggregated over the touches that touched).
struct RowResult {
  std::string name;
  int detected{0};
  int total{0};            ///< touches that touched (dropped ones excluded)
  double error_mean_m{0};  ///< ε over detected touches
  double error_sd_m{0};
  double sigma_mean_m{0};
  double false_per_s{0};   ///< condensed contacts during free motion and dropped touches, per second
  std::optional<PaperFigures> paper;
};

/// One row's outcome on one touch.
struct TouchRowResult {
  bool detected{false};
  double error_m{0};  ///< ε: mean over ground-truth regions of the distance to the nearest contact
  double sigma_m{0};  ///< σ of the contacts used
  int contacts{0};    ///< condensed contacts at the measuring cycle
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

/// One touch seen by one row at its measuring cycle.
struct TouchView {
  int touch{0};     ///< index into touches
  std::string row;  ///< row name
  double voxel_size{0.005};
  std::vector<ViewVoxel> voxels;
  std::vector<Eigen::Vector3d> contacts_W;  ///< condensed contacts
  std::vector<Eigen::Vector3d> ground_truth_W;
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
};

/// Wall-clock figures of a run (timing.json; never in results.json).
struct ValidationTiming {
  double total_s{0};
  double simulation_s{0};
  double fusion_s{0};
  int jobs{1};
};

}  // namespace contactfusion::predictor
