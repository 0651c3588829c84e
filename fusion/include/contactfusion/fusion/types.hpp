#pragma once
/// @file
/// The hypothesis vocabulary of paper §III-A: sources, hypothesis types, the hypotheses a
/// generator emits (HypothesisBatch) and the fused hypothesis the space reports
/// (ContactHypothesis). All locations in the world frame W, metres; forces in newtons.

#include <Eigen/Core>

#include <array>
#include <optional>
#include <string_view>
#include <vector>

#include "contactfusion/common/enum_names.hpp"
#include "contactfusion/common/identifier.hpp"
#include "contactfusion/common/timestamp.hpp"

namespace contactfusion::fusion {

struct SourceTag;
/// Identifies one plugged source (one generator instance). Handed out by the Integrator at
/// plug time and never reused, so an id kept after an unplug stays invalid.
using SourceId = Identifier<SourceTag>;

/// The hypothesis types of §III-A.
enum class HypothesisType : std::uint8_t {
  kRegular = 0,  ///< perceptual evidence from a sensor
  kSupport = 1,  ///< context or prediction: raises Regular evidence, never reported alone
  kNull = 2,     ///< contact impossible or benign here: discards everything it meets
};

constexpr std::array<EnumName<HypothesisType>, 3> EnumNames(HypothesisType*) {
  return {{{HypothesisType::kRegular, "regular"}, {HypothesisType::kSupport, "support"}, {HypothesisType::kNull, "null"}}};
}
/// "regular", "support" or "null".
inline std::string_view TypeName(HypothesisType type) { return NameOfEnum(type); }
/// Parses TypeName()'s output; std::nullopt for anything else.
inline std::optional<HypothesisType> ParseType(std::string_view name) { return ParseEnumName<HypothesisType>(name); }

/// One hypothesis as a generator emits it. The batch carries source, stamp and type once.
struct Hypothesis {
  Eigen::Vector3d p_W{Eigen::Vector3d::Zero()};  ///< location, world frame (m)
  double likelihood{0.0};                        ///< p(c | x, g) in [0, 1]
  std::optional<Eigen::Vector3d> f_W;            ///< force on the robot, world frame (N)
};

/// All hypotheses of one reading of one source (one generator output).
struct HypothesisBatch {
  SourceId source;                            ///< who sent it
  Timestamp stamp;                            ///< when the reading was taken
  HypothesisType type{HypothesisType::kRegular};
  std::vector<Hypothesis> hypotheses;
};

/// One source's contribution to a fused hypothesis.
struct SourceLikelihood {
  SourceId source;
  double likelihood{0.0};
  Timestamp stamp;
};

/// A fused hypothesis as the space reports it: every field of paper §III-A.
struct ContactHypothesis {
  Eigen::Vector3d p_W{Eigen::Vector3d::Zero()};  ///< voxel centre, world frame (m)
  std::vector<SourceLikelihood> likelihoods;     ///< per source, sorted by source id
  Timestamp stamp;                               ///< newest entry stamp
  std::optional<Eigen::Vector3d> f_W;            ///< likelihood-weighted force (N)
  HypothesisType type{HypothesisType::kRegular};  ///< shown type: null > regular > support
  double fused_likelihood{0.0};                   ///< H of Eq. (1); 0 unless evidenced

  /// Force magnitude (N); 0 when there is no force.
  double force_magnitude() const { return f_W ? f_W->norm() : 0.0; }
  /// Unit force direction; zero when there is no force.
  Eigen::Vector3d force_direction() const {
    return f_W && f_W->norm() > 0 ? Eigen::Vector3d(f_W->normalized()) : Eigen::Vector3d::Zero();
  }
  /// The sources that contributed (the §III-A "source id" list), sorted.
  std::vector<SourceId> sources() const {
    std::vector<SourceId> ids;
    for (const auto& l : likelihoods) ids.push_back(l.source);
    return ids;
  }
};

}  // namespace contactfusion::fusion
