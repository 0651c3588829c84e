#pragma once
/// @file
/// The contact hypothesis integrator of paper §III-B (Algorithm 1, Eq. 1) with the rules of
/// fusion/README.md "The rules": clock from input stamps, per-source buffering and gating,
/// silence and reactivation, plug/unplug at run time, retention, expiry, in-batch merging,
/// Support and Null semantics. The update calls never throw and never corrupt the space:
/// bad input is counted under a RejectReason.

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "contactfusion/common/config_problem.hpp"
#include "contactfusion/fusion/hypothesis_space.hpp"
#include "contactfusion/fusion/null_region.hpp"
#include "contactfusion/fusion/rejection.hpp"
#include "contactfusion/fusion/source_settings.hpp"
#include "contactfusion/fusion/types.hpp"

namespace contactfusion::fusion {

/// The integrator's configuration.
/// What input may cost at most. Beyond a limit, input is refused and counted (a reason of
/// its own), never fatal: a runaway generator or a hostile peer cannot exhaust memory or time.
struct IntegratorLimits {
  int max_sources{1024};                  ///< plugged at once (a plug beyond: too_many_sources)
  int max_hypotheses_per_batch{1000000};  ///< a 640 x 480 range image is 307,200 (beyond: batch_too_large)
  int max_voxels{4000000};                ///< voxels in the space, ~0.5 GB (new voxels beyond: space_full)

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("max_sources", &max_sources);
    a->Visit("max_hypotheses_per_batch", &max_hypotheses_per_batch);
    a->Visit("max_voxels", &max_voxels);
  }
};

struct IntegratorSpec {
  HypothesisSpaceSpec space;
  IntegratorLimits limits;
  /// Settings of a source plugged without settings of its own.
  SourceSettings default_source;
  /// Sources plugged from the start; their silence timers start at the first record.
  std::map<std::string, SourceSettings> sources;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("space", &space);
    a->Visit("limits", &limits);
    a->Visit("default_source", &default_source);
    a->Visit("sources", &sources);
  }
};

/// Every problem of `spec`, with dotted paths relative to the integrator section.
ConfigProblems Validate(const IntegratorSpec& spec);
/// Problems of one source's settings; `path` prefixes the keys.
ConfigProblems Validate(const SourceSettings& settings, const std::string& path);

/// What one update call did.
struct UpdateResult {
  bool accepted{false};     ///< the record was accepted (it may advance the clock)
  bool cycle{false};        ///< a cycle fired right after this record
  bool partial{false};      ///< the cycle was forced by Flush() before every source delivered
  Timestamp cycle_stamp;    ///< the cycle's stamp (= now) when `cycle`
  RejectionCounts rejected; ///< what this call rejected or discarded
};

/// Health of one plugged source.
struct SourceStatus {
  std::string name;
  SourceId id;
  SourceSettings settings;
  std::optional<HypothesisType> type;   ///< fixed type, once known
  bool active{true};
  bool gating{true};                    ///< gates cycles now
  std::optional<Timestamp> last_stamp;  ///< of the last accepted batch
  std::uint64_t batches{0};             ///< accepted batches
  RejectionCounts rejected;             ///< per reason, since plug
};

class Integrator {
 public:
  /// @throws LoadError listing every problem of `spec`.
  explicit Integrator(const IntegratorSpec& spec);

  /// Plugs a source. Fails with kAlreadyPlugged if `name` is plugged. A source plugged
  /// while a cycle is being assembled gates from the next cycle.
  UpdateResult Plug(std::string_view name, const SourceSettings& settings, Timestamp stamp);
  /// Plugs with the spec's default settings.
  UpdateResult Plug(std::string_view name, Timestamp stamp);
  /// Unplugs a source: its entries and buffered batch are deleted at once.
  UpdateResult Unplug(std::string_view name, Timestamp stamp);
  /// Buffers a batch (only each source's newest buffered batch is fused).
  UpdateResult Add(const HypothesisBatch& batch);
  /// Advances the clock with no data (may make sources inactive and fire a cycle).
  UpdateResult Tick(Timestamp stamp);
  /// Fires a partial cycle from whatever is buffered; no-op when nothing is.
  UpdateResult Flush();

  /// Adds or replaces a Null region by name. It applies from the next cycle on to stored
  /// entries and to every entry fused from then on. @pre region != nullptr.
  void SetNullRegion(const std::string& name, std::shared_ptr<const NullRegion> region);
  void RemoveNullRegion(const std::string& name);

  /// The id of the plugged source `name`.
  std::optional<SourceId> FindSource(std::string_view name) const;
  /// The name of a plugged source; empty if `id` is not plugged.
  std::string_view SourceName(SourceId id) const;
  std::vector<SourceStatus> Sources() const;

  const HypothesisSpace& space() const { return space_; }
  /// `now`: the largest stamp of any accepted record; nullopt before the first.
  std::optional<Timestamp> now() const { return now_; }
  std::uint64_t cycle_count() const { return cycles_; }
  /// Counts since construction.
  const RejectionCounts& rejected_total() const { return rejected_total_; }

 private:
  struct Buffered {  // one validated, voxelised hypothesis (merged when fused)
    VoxelKey key;
    bool has_force;
    double likelihood;
    double f_W[3];
  };
  struct VoxelRef {
    VoxelKey key;
    std::uint32_t index;  // storage index in the space (checked against key on use)
  };
  struct Generation {
    Timestamp stamp;
    std::vector<VoxelRef> refs;  // voxels written by one batch
  };
  struct Source {
    std::string name;
    SourceId id;
    SourceSettings settings;
    std::optional<HypothesisType> type;
    std::optional<Timestamp> plug_stamp;  // unset for configured sources before the first record
    std::optional<Timestamp> last_stamp;
    bool active{true};
    bool joins_next_cycle{false};
    // The buffered batch, validated and voxelised. In-batch merging happens when it is fused,
    // in the space itself: a separate merge index costs more than it saves (measured).
    bool buffered{false};
    std::uint64_t buffer_seq{0};
    Timestamp buffer_stamp;
    std::vector<Buffered> buffer;
    std::vector<Generation> generations;  // oldest first
    std::vector<std::vector<VoxelRef>> spare_refs;  // recycled Generation::refs
    std::uint64_t batches{0};
    RejectionCounts rejected;
  };

  Source* FindByName(std::string_view name);
  Source* FindById(SourceId id);
  void Count(Source* source, RejectReason reason, std::uint64_t n, UpdateResult* result);
  void AdvanceClock(Timestamp stamp);
  void AfterRecord(UpdateResult* result);
  bool ShouldFire() const;
  void FireCycle(bool partial, UpdateResult* result);
  void FuseBuffered(Source& source, UpdateResult* result);
  void RemoveGeneration(const Source& source, const Generation& generation);
  void RemoveAllEntries(Source& source);
  void Expire();
  void ApplyNullRegionsToStored(UpdateResult* result);
  bool InNullRegion(const Eigen::Vector3d& p_W) const;
  void EraseIfEmpty();
  void BufferBatch(Source& source, const HypothesisBatch& batch, UpdateResult* result);

  IntegratorSpec spec_;
  HypothesisSpace space_;
  std::vector<Source> sources_;  // sorted by id (ids increase)
  struct RegionState {
    std::shared_ptr<const NullRegion> region;
    std::optional<std::uint64_t> checked;  // version the stored voxels were last checked against
  };
  std::map<std::string, RegionState> null_regions_;
  std::vector<const NullRegion*> changed_regions_;  // scratch of ApplyNullRegionsToStored
  std::optional<Timestamp> now_;
  std::uint32_t next_id_{1};
  std::uint64_t next_seq_{1};
  std::uint64_t cycles_{0};
  std::uint64_t null_entries_{0};  // live Null entries in the space
  RejectionCounts rejected_total_;
  // Scratch reused across calls so a steady state allocates nothing.
  std::vector<std::uint64_t> maybe_empty_;
  std::vector<std::uint64_t> region_hits_;
  std::vector<Source*> fuse_order_;
};

}  // namespace contactfusion::fusion
