#pragma once
/// @file
/// Force-torque hypothesis generator (paper §V-B; single-contact, Eq. 2). Compensates the
/// sensor bias (tare) and the hand's own weight, detects contact by a force threshold and
/// places the unit probability mass on the hand surface, by the paper's three lines (Eq. 6–7)
/// or by the exact line of action.

#include <Eigen/Core>

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "contactfusion/common/enum_names.hpp"
#include "contactfusion/common/refusal.hpp"
#include "contactfusion/common/timestamp.hpp"
#include "contactfusion/fusion/types.hpp"
#include "contactfusion/generators/batch_builder.hpp"
#include "contactfusion/generators/hand_model.hpp"

namespace contactfusion::generators {

/// What the environment exerts on the hand, in the sensor frame S, about S's origin
/// (predictor/generators/README.md "Input conventions").
struct WrenchReading {
  Timestamp stamp;
  Eigen::Vector3d force_S{Eigen::Vector3d::Zero()};   ///< N
  Eigen::Vector3d torque_S{Eigen::Vector3d::Zero()};  ///< N·m
  /// Every component a number: what a wrench must be to be taken anywhere.
  bool finite() const { return force_S.allFinite() && torque_S.allFinite(); }
};

struct Wrench {
  Eigen::Vector3d force{Eigen::Vector3d::Zero()};
  Eigen::Vector3d torque{Eigen::Vector3d::Zero()};
};

enum class ForceTorqueMethod { kPaperLines, kLineOfAction };
constexpr std::array<EnumName<ForceTorqueMethod>, 2> EnumNames(ForceTorqueMethod*) {
  return {{{ForceTorqueMethod::kLineOfAction, "line_of_action"}, {ForceTorqueMethod::kPaperLines, "paper_lines"}}};
}
inline std::string_view MethodName(ForceTorqueMethod m) { return NameOfEnum(m); }
inline std::optional<ForceTorqueMethod> ParseForceTorqueMethod(std::string_view name) {
  return ParseEnumName<ForceTorqueMethod>(name);
}

struct ForceTorqueConfig {
  ForceTorqueMethod method{ForceTorqueMethod::kLineOfAction};
  double detection_threshold{3.0};  ///< N, on the compensated force
  double force_noise{0.2};          ///< σ_f (N), sizes the line-of-action neighbourhood
  double torque_noise{0.01};        ///< σ_τ (N·m)
  double surface_distance{0.005};   ///< paper_lines: keep line points this close to the hand (m)
  /// Mean of the compensated wrenches of this many seconds of readings (0: each reading
  /// alone, as in the paper). At 1 kHz, 10 ms divide the noise by √10 while a contact lasts.
  double filter_window{0.01};
  Eigen::Vector3d gravity_W{0, 0, -9.81};  ///< m/s²
};

/// True iff the compensated force reaches `threshold` (N): the detector the validation's
/// guarded move stops on.
bool DetectContact(const Wrench& compensated, double threshold);

class ForceTorqueGenerator {
 public:
  /// @pre `hand` outlives the generator.
  ForceTorqueGenerator(HandModel* hand, const ForceTorqueConfig& config, const fusion::VoxelGrid& grid);

  const ForceTorqueConfig& config() const { return config_; }

  /// Records the current reading (minus the hand's weight at `data`) as the sensor bias.
  void Tare(const WrenchReading& reading, const scene::KinematicsData& data);
  /// Reading − bias − the hand's weight (mass, centre of mass, sensor orientation at `data`).
  Wrench Compensate(const WrenchReading& reading, const scene::KinematicsData& data) const;

  /// One reading → a batch in the world frame, from the mean compensated wrench over the
  /// filter window (the readings must come in stamp order): empty when no contact is
  /// detected; else
  /// Σ p = 1 over voxels, each hypothesis carrying the compensated force (world frame).
  /// @return a reason, and nothing in `batch`, for a reading that cannot be used (NaN).
  std::optional<Refusal> Generate(const WrenchReading& reading, const scene::KinematicsData& data,
                                      fusion::HypothesisBatch* batch);

 private:
  void PaperLines(const Wrench& w, const Eigen::Isometry3d& X_WS, const scene::KinematicsData& data,
                  const Eigen::Vector3d& f_W);
  void LineOfAction(const Wrench& w, const Eigen::Isometry3d& X_WS, const scene::KinematicsData& data,
                    const Eigen::Vector3d& f_W);

  HandModel* hand_;
  ForceTorqueConfig config_;
  fusion::VoxelGrid grid_;
  BatchBuilder builder_;
  Wrench bias_;
  // Compensated readings in the window, oldest first; a vector (a few fixed-size entries,
  // erased from the front) keeps its storage, where a deque allocates chunks as it slides.
  std::vector<std::pair<Timestamp, Wrench>> recent_;

};

}  // namespace contactfusion::generators
