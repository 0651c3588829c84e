#pragma once
/// @file
/// Raw sensor readings, the input of the prediction service: one type for every reading, one
/// JSON Lines codec (`contactfusion replay`'s input), and the one place that hands a reading
/// to a PredictionService. `replay` and the validation both go through here.
///
/// A line is `{"type": T, "stamp_ns": N, ...}` with T one of joint_state (name, position),
/// wrench (force, torque: sensor frame, at its origin, what the environment exerts on the
/// hand), tactile (pads: one array of taxel values per pad), depth (width, height and png — a
/// 16-bit PNG in millimetres — or raw — float32 metres, row-major; 0 = invalid; paths relative
/// to the readings file), object_pose (object, position, orientation x y z w, optional
/// covariance: 36 numbers, row-major, position then rotation), tare, reset, plug (source,
/// settings: the source settings as YAML or JSON text, or an object) or unplug (source).
/// A depth reading with "deferred": true is prepared where it stands and handed to the fusion
/// at the next depth_commit line: what `contactfusion serve` records when it computes images
/// off the 1 kHz thread, so a replay hands them in where the server did. shared_batch (source,
/// batch_type regular|support|null, hypotheses [[x, y, z, likelihood], ...]) is another robot's
/// server's batch, positions in this robot's world frame (`serve --share-from`).

#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "contactfusion/common/enum_names.hpp"
#include "contactfusion/common/timestamp.hpp"
#include "contactfusion/generators/force_torque_generator.hpp"
#include "contactfusion/generators/range_generator.hpp"
#include "contactfusion/generators/tactile_generator.hpp"
#include "contactfusion/io/fuse_records.hpp"
#include "contactfusion/prediction/prediction_service.hpp"
#include "contactfusion/scene/scene_mirror.hpp"

namespace contactfusion::predictor {

/// One reading of one sensor (or a command), in delivery order.
struct Reading {
  enum class Kind { kJointState, kWrench, kTactile, kDepth, kObjectPose, kTare, kReset, kPlug, kUnplug, kDepthCommit, kSharedBatch };
  Kind kind{Kind::kTare};
  Timestamp stamp;
  /// joint_state: the names (shared: a recording repeats the same list at 1 kHz) and positions.
  std::shared_ptr<const std::vector<std::string>> joint_names;
  std::vector<double> joint_positions;
  generators::WrenchReading wrench;    ///< wrench
  generators::TactileReading tactile;  ///< tactile
  std::shared_ptr<const generators::DepthImage> depth;  ///< depth
  bool deferred{false};  ///< depth: handed to the fusion at the next depth_commit
  std::string object;                  ///< object_pose: the object's name
  scene::PoseEstimate object_pose;     ///< object_pose
  std::string source;                  ///< plug, unplug, shared_batch: the source's name
  fusion::HypothesisBatch batch;       ///< shared_batch: another robot's hypotheses (this world's frame)
  /// plug: its settings as they came (YAML or JSON text); keys left out keep the settings the
  /// service built the source with.
  std::string settings_text;

  /// The joint names, or an empty list when there are none.
  const std::vector<std::string>& names() const;
};

constexpr std::array<EnumName<Reading::Kind>, 11> EnumNames(Reading::Kind*) {
  using K = Reading::Kind;
  return {{{K::kJointState, "joint_state"}, {K::kWrench, "wrench"}, {K::kTactile, "tactile"}, {K::kDepth, "depth"},
           {K::kObjectPose, "object_pose"}, {K::kTare, "tare"}, {K::kReset, "reset"}, {K::kPlug, "plug"}, {K::kUnplug, "unplug"},
           {K::kDepthCommit, "depth_commit"}, {K::kSharedBatch, "shared_batch"}}};
}

/// The reading's type name as the codec writes it ("joint_state", "wrench", ...).
inline const char* ReadingTypeName(Reading::Kind kind) { return NameOfEnum(kind).data(); }

/// Parses one line; std::nullopt for a blank line. `where` is `FILE:LINE`; `dir` is the
/// folder image paths are relative to. @throws InputError naming `where` and the field.
std::optional<Reading> ParseReading(const std::string& line, const std::string& where, const std::filesystem::path& dir);

/// One line of the codec (without the newline). A depth reading is written with `"raw":
/// depth_file`, which the caller writes (float32 metres, row-major); ParseReading reads it back.
std::string FormatReading(const Reading& reading, const std::string& depth_file = "");

/// Hands `reading` to the service; the service's refusal when it refuses it.
std::optional<Refusal> Deliver(const Reading& reading, PredictionService* service);

}  // namespace contactfusion::predictor
