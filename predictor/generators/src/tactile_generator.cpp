#include "contactfusion/generators/tactile_generator.hpp"

#include <algorithm>
#include <cmath>

#include "contactfusion/fusion/likelihood.hpp"

namespace contactfusion::generators {

TactileGenerator::TactileGenerator(const scene::Robot& robot, const TactileConfig& config, const fusion::VoxelGrid& grid)
    : robot_(&robot), config_(config), builder_(grid) {}

std::optional<Refusal> TactileGenerator::Generate(const TactileReading& reading, const scene::KinematicsData& data,
                                                      fusion::HypothesisBatch* batch) {
  batch->hypotheses.clear();
  batch->stamp = reading.stamp;
  batch->type = fusion::HypothesisType::kRegular;
  const auto& pads = robot_->tactile_pads;
  if (reading.pads.size() != pads.size())
    return Refusal{RefusalKind::kWrongSize, "pad_count: got " + std::to_string(reading.pads.size()) + " pads, expected " + std::to_string(pads.size())};
  for (std::size_t i = 0; i < pads.size(); ++i) {
    const std::size_t expected = static_cast<std::size_t>(pads[i].rows * pads[i].cols);
    if (reading.pads[i].size() != expected)
      return Refusal{RefusalKind::kWrongSize, "taxel_count: pad '" + pads[i].name + "' got " + std::to_string(reading.pads[i].size()) + " taxels, expected " +
             std::to_string(expected)};
    for (double v : reading.pads[i])
      if (!std::isfinite(v)) return Refusal{RefusalKind::kNotFinite, "nan: pad '" + pads[i].name + "' has a non-finite value"};
  }
  builder_.Clear();
  for (std::size_t i = 0; i < pads.size(); ++i) {
    const scene::TactilePad& pad = pads[i];
    const std::vector<double>& v = reading.pads[i];
    const double max_value = *std::max_element(v.begin(), v.end());
    const Eigen::Isometry3d X_WP = data.X_WL[pad.link] * pad.X_LP;
    for (int r = 0; r < pad.rows; ++r)
      for (int c = 0; c < pad.cols; ++c) {
        const double value = v[static_cast<std::size_t>(r * pad.cols + c)];
        if (value < config_.threshold) continue;
        builder_.Add(X_WP * pad.TaxelInPad(r, c), fusion::ValueLikelihood(value, max_value, pad.full_scale));
      }
  }
  builder_.Build(/*single_contact=*/false, 0.0, &batch->hypotheses);
  return std::nullopt;
}

}  // namespace contactfusion::generators
