#pragma once
/// @file
/// Tactile hypothesis generator (paper §V-C; multi-contact, Eq. 4 with a floor): every taxel
/// above threshold gives a hypothesis at its centre in the world, p = v / max(max(v), full
/// scale) per pad, so one weak taxel cannot saturate Eq. (1).

#include <optional>
#include <string>
#include <vector>

#include "contactfusion/common/refusal.hpp"
#include "contactfusion/common/timestamp.hpp"
#include "contactfusion/fusion/types.hpp"
#include "contactfusion/generators/batch_builder.hpp"
#include "contactfusion/scene/kinematics.hpp"
#include "contactfusion/scene/robot_config.hpp"

namespace contactfusion::generators {

/// One reading of every pad: `pads[i]` holds rows × cols values, row-major, in sensor units.
struct TactileReading {
  Timestamp stamp;
  std::vector<std::vector<double>> pads;
};

struct TactileConfig {
  double threshold{0.05};  ///< sensor units (the contract: 5 % of a full scale of 1)
};

class TactileGenerator {
 public:
  /// @pre `robot` outlives the generator.
  TactileGenerator(const scene::Robot& robot, const TactileConfig& config, const fusion::VoxelGrid& grid);

  /// @return a reason (wrong pad or taxel count, non-finite value), with nothing emitted.
  std::optional<Refusal> Generate(const TactileReading& reading, const scene::KinematicsData& data,
                                      fusion::HypothesisBatch* batch);

 private:
  const scene::Robot* robot_;
  TactileConfig config_;
  BatchBuilder builder_;
};

}  // namespace contactfusion::generators
