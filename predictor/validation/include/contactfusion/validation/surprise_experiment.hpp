#pragma once
/// @file
/// The surprise and refinement experiment (config/scenarios/surprise.yaml documents every
/// key): the validation's world, sensors and protocol with the mirror wrong on purpose — an
/// object it does not have, an object it has that was taken away, objects 3–6 cm from its
/// estimate — and the normal touches, each a case of its own. Every case's touches are
/// replayed through two services, the fused row with the simulator (sampled) without and with
/// refinement; the figures are pooled over the seeds.

#include <functional>
#include <string>
#include <vector>

#include "contactfusion/validation/refinement_audit.hpp"
#include "contactfusion/validation/scenario.hpp"

namespace contactfusion::predictor {

/// What a case's mirror gets wrong, and so which surprise it expects.
enum class SurpriseCaseKind {
  kUnexpected,  ///< the world has an object the mirror does not: an unexpected contact while touching it
  kMissing,     ///< the mirror has an object the world does not: a missing contact where it predicted one
  kMoved,       ///< objects 3–6 cm from the estimate: a surprise on the first touch, then refinement
  kNormal,      ///< the validation's touches: no surprise at all
};

struct SurpriseCaseConfig {
  std::string name;
  std::string kind;  ///< unexpected | missing | moved | normal
  std::vector<TouchTargetConfig> targets;
  MirrorErrorConfig mirror_errors;  ///< the contract's noise, plus what this case gets wrong

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("name", &name);
    a->Visit("kind", &kind);
    a->Visit("targets", &targets);
    a->Visit("mirror_errors", &mirror_errors);
  }
};

struct SurpriseScenarioConfig {
  std::string name{"surprise"};
  std::string base;  ///< the validation scenario whose world, service, noise and protocol the cases use
  std::vector<SurpriseCaseConfig> cases;
  std::vector<int> pose_after{1, 3, 5};  ///< touches of an object after which its pose error is taken
  int max_seeds{100};

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("name", &name);
    a->Visit("base", &base);
    a->Visit("cases", &cases);
    a->Visit("pose_after", &pose_after);
    a->Visit("max_seeds", &max_seeds);
  }
};

/// Reads `path` strictly; `base` is relative to its folder. @throws LoadError (file: key).
SurpriseScenarioConfig LoadSurpriseScenario(const std::string& path);
SurpriseCaseKind ParseSurpriseCaseKind(const std::string& kind);

/// An object's pose error: position (m) and rotation (rad) of an estimate against the truth.
struct PoseError {
  double position_m{0};
  double rotation_rad{0};
};

/// One object touched in a case (moved, normal), in one seed: its pose error before any touch
/// and after each of `pose_after` touches of it, for the mirror of the refining service and
/// for the depth posterior alone (the service without refinement, same touches).
struct ObjectPoseTrack {
  int seed{0};
  std::string object;
  PoseError before;
  std::vector<PoseError> refined;  ///< per pose_after entry (missing entries: fewer touches)
  std::vector<PoseError> depth;    ///< per pose_after entry
  /// Per pose_after entry: both positions' errors and the refined covariance (AuditRefinement's
  /// input), against the truth where the mirror's camera sees it — both estimates are made in
  /// the camera's frame, and its mount's own error is beyond what any of their data can tell.
  std::vector<RefinementSample> position;
  int touches{0};
  int touches_felt{0};  ///< of them, touches that touched it
};

/// One measured touch's contacts' ε without and with refinement (NaN where that row detected
/// nothing): the pair that says whether refinement helped this touch.
struct TouchErrorPair {
  int seed{0};
  std::string object;
  int touch{0};  ///< of this object in this seed, from 1
  double without_m{0}, with_m{0};
};

/// The pooled figures of one case (pool of every seed's touches).
struct SurpriseCaseResult {
  std::string name;
  SurpriseCaseKind kind{SurpriseCaseKind::kNormal};
  int touches{0};   ///< scored: the touches (first touches per object for moved) where a surprise is expected
  int detected{0};  ///< of them, with the expected surprise
  std::vector<double> delays_s;  ///< per detected touch (unexpected: from the first true contact; missing: from passing the predicted contact)
  /// unexpected: the first reported contact's delay from the true contact, per scored touch
  /// (a surprise about a contact cannot come before it: the bound of its delay).
  std::vector<double> contact_delays_s;
  int false_onsets{0};           ///< surprise onsets where none is expected (free motion; normal: any)
  int false_onsets_free{0};      ///< of them, during free motion
  int onsets_unexpected{0}, onsets_missing{0};  ///< onsets of each kind over the whole case (expected or not)
  int all_touches{0};            ///< every simulated touch of the case
  double free_time_s{0};         ///< free motion summed over the touches
  int touches_with_contacts{0};  ///< missing: touches where a contact was reported (none expected)
  /// The contacts' ε of the fused row without / with refinement (measuring cycles as the validation's).
  int detected_fused{0}, detected_refined{0}, measured{0};
  double error_fused_m{0}, error_refined_m{0};
  /// Per seed: ε without and with refinement (NaN when nothing was detected).
  std::vector<std::pair<double, double>> error_per_seed_m;
  std::vector<TouchErrorPair> touch_errors;  ///< per measured touch, in the order touched
  std::vector<ObjectPoseTrack> objects;
  std::vector<std::string> notes;  ///< touches left out of the scoring, and why
};

struct SurpriseResults {
  std::string scenario;
  std::vector<int> seeds;
  std::vector<int> pose_after;
  std::vector<SurpriseCaseResult> cases;
  double total_s{0};
  int jobs{1};
};

struct SurpriseOptions {
  std::vector<int> seeds{1};
  int jobs{1};
  std::function<void(double fraction, const std::string& what)> progress;
};

/// Runs every case for every seed. @throws LoadError for a bad scenario.
SurpriseResults RunSurpriseExperiment(const SurpriseScenarioConfig& scenario, const SurpriseOptions& options);

/// The table of the README: per case, detection, delay, false surprises, pose errors and ε.
std::string SurpriseTableText(const SurpriseResults& results);
/// report.html: the same tables, offline (the validation report's stylesheet inlined).
void WriteSurpriseReportHtml(const SurpriseResults& results, const std::string& path);
/// results.json (every figure, every object track). @throws LoadError when it cannot be written.
void WriteSurpriseResultsJson(const SurpriseResults& results, const std::string& path);

}  // namespace contactfusion::predictor
