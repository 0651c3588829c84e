#pragma once
/// @file
/// The `contactfusion fuse` input format: JSON Lines, one record per line (README "Fuse
/// input format"). Parsing is strict: a malformed record is an InputError naming
/// `FILE:LINE: field: what was expected`; a well-formed but invalid value (likelihood 1.5,
/// unknown source) is left to the integrator, which counts it as rejected.

#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>

#include "contactfusion/fusion/source_settings.hpp"
#include "contactfusion/fusion/types.hpp"
#include "contactfusion/prediction/prediction_service.hpp"

namespace contactfusion::predictor {

/// A malformed input record; the message is `FILE:LINE: field: what was expected`.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One input record.
struct FuseRecord {
  enum class Kind { kBatch, kPlug, kUnplug, kTick };
  Kind kind{Kind::kTick};
  Timestamp stamp;
  std::string source;                             ///< batch, plug, unplug
  fusion::HypothesisType type{fusion::HypothesisType::kRegular};  ///< batch
  std::vector<fusion::Hypothesis> hypotheses;     ///< batch
  std::optional<std::string> settings_json;       ///< plug: the "settings" object, as JSON text
};

/// Parses one line. `where` is `FILE:LINE`. Returns std::nullopt for a blank line.
/// @throws InputError for a malformed record.
std::optional<FuseRecord> ParseFuseRecord(const std::string& line, const std::string& where);

/// A batch as one JSON line of this format (what PredictionService records replay through).
std::string FormatBatchRecord(const std::string& source, const fusion::HypothesisBatch& batch);

/// A plug event with its settings as one JSON line of this format.
std::string FormatPlugRecord(const std::string& source, const fusion::SourceSettings& settings, Timestamp stamp);

/// Records a PredictionService's batches as `fuse` JSON Lines. Replay the file with a `fuse`
/// config that declares no sources (the recording plugs them) and the service's condenser.
class JsonlBatchRecorder final : public BatchRecorder {
 public:
  /// @pre `out` outlives the recorder.
  explicit JsonlBatchRecorder(std::ostream* out) : out_(out) {}
  void OnPlug(const std::string& source, const fusion::SourceSettings& settings, Timestamp stamp) override;
  void OnBatch(const std::string& source, const fusion::HypothesisBatch& batch) override;

 private:
  std::ostream* out_;
};

}  // namespace contactfusion::predictor
