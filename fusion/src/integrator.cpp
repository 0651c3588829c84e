#include "contactfusion/fusion/integrator.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <tuple>

#include "contactfusion/common/error.hpp"
#include "contactfusion/common/log.hpp"

namespace contactfusion::fusion {
namespace {

std::string SecondsText(Duration d) {
  if (d == Duration::max()) return "inf";
  std::ostringstream os;
  os << ToSeconds(d) << " s";
  return os.str();
}

// The entry of `source` in `voxel`, inserted (empty) if absent, keeping entries sorted by
// source id; `.second` tells whether it was inserted.
std::pair<Entry*, bool> UpsertEntry(Voxel& voxel, SourceId source) {
  // Linear: a voxel holds a handful of entries, and a scan predicts better than a bisection.
  auto it = voxel.entries.begin();
  while (it != voxel.entries.end() && it->source < source) ++it;
  if (it != voxel.entries.end() && it->source == source) return {&*it, false};
  it = voxel.entries.insert(it, Entry{});
  it->source = source;
  return {&*it, true};
}

// Removes `source`'s entry from `voxel` if its stamp is `stamp`; returns whether it did.
// Counts a removed Null entry off `null_entries`.
bool RemoveEntry(Voxel& voxel, SourceId source, Timestamp stamp, std::uint64_t* null_entries) {
  for (auto it = voxel.entries.begin(); it != voxel.entries.end(); ++it) {
    if (it->source != source) continue;
    if (it->stamp != stamp) return false;  // overwritten by a newer batch of the source
    if (it->type == HypothesisType::kNull) --*null_entries;
    voxel.entries.erase(it);
    return true;
  }
  return false;
}

}  // namespace

ConfigProblems Validate(const SourceSettings& s, const std::string& path) {
  ConfigProblems problems;
  if (s.ttl.count() <= 0)
    problems.push_back({path + ".ttl", SecondsText(s.ttl), "a duration > 0 s or .inf"});
  if (s.silence_timeout.count() <= 0)
    problems.push_back(
        {path + ".silence_timeout", SecondsText(s.silence_timeout), "a duration > 0 s or .inf"});
  return problems;
}

ConfigProblems Validate(const IntegratorSpec& spec) {
  ConfigProblems problems;
  const double v = spec.space.voxel_size;
  if (!(std::isfinite(v) && v >= 1e-4 && v <= 1.0)) {
    std::ostringstream got;
    got << v;
    problems.push_back({"space.voxel_size", got.str(), "a voxel edge in [0.0001, 1] m"});
  }
  const auto positive = [&](const char* key, int value) {
    if (value < 1) problems.push_back({std::string("limits.") + key, std::to_string(value), "a whole number >= 1"});
  };
  positive("max_sources", spec.limits.max_sources);
  positive("max_hypotheses_per_batch", spec.limits.max_hypotheses_per_batch);
  positive("max_voxels", spec.limits.max_voxels);
  if (spec.sources.size() > static_cast<std::size_t>(std::max(spec.limits.max_sources, 0)))
    problems.push_back({"sources", std::to_string(spec.sources.size()) + " sources", "at most limits.max_sources"});
  for (auto& p : Validate(spec.default_source, "default_source")) problems.push_back(p);
  for (const auto& [name, settings] : spec.sources) {
    if (name.empty()) problems.push_back({"sources", "an empty name", "a non-empty source name"});
    for (auto& p : Validate(settings, "sources." + name)) problems.push_back(p);
  }
  return problems;
}

namespace {
const IntegratorSpec& Validated(const IntegratorSpec& spec) {
  const ConfigProblems problems = Validate(spec);
  if (!problems.empty()) {
    std::ostringstream os;
    os << "invalid integrator configuration:";
    for (const auto& p : problems) os << "\n  " << p.path << ": got " << p.got << ", expected " << p.expected;
    throw LoadError(os.str());
  }
  return spec;
}
}  // namespace

Integrator::Integrator(const IntegratorSpec& spec) : spec_(Validated(spec)), space_(spec.space) {
  for (const auto& [name, settings] : spec.sources) {
    Source s;
    s.name = name;
    s.id = SourceId(next_id_++);
    s.settings = settings;
    s.type = settings.type;
    sources_.push_back(std::move(s));
  }
}

Integrator::Source* Integrator::FindByName(std::string_view name) {
  for (Source& s : sources_)
    if (s.name == name) return &s;
  return nullptr;
}

Integrator::Source* Integrator::FindById(SourceId id) {
  if (!id.is_valid()) return nullptr;
  // sources_ is sorted by id.
  auto it = std::lower_bound(sources_.begin(), sources_.end(), id,
                             [](const Source& s, SourceId i) { return s.id < i; });
  return it != sources_.end() && it->id == id ? &*it : nullptr;
}

std::optional<SourceId> Integrator::FindSource(std::string_view name) const {
  for (const Source& s : sources_)
    if (s.name == name) return s.id;
  return std::nullopt;
}

std::string_view Integrator::SourceName(SourceId id) const {
  for (const Source& s : sources_)
    if (s.id == id) return s.name;
  return {};
}

std::vector<SourceStatus> Integrator::Sources() const {
  std::vector<SourceStatus> out;
  for (const Source& s : sources_) {
    SourceStatus st;
    st.name = s.name;
    st.id = s.id;
    st.settings = s.settings;
    st.type = s.type;
    st.active = s.active;
    st.gating = s.active && s.settings.Gates(s.type) && !s.joins_next_cycle;
    st.last_stamp = s.last_stamp;
    st.batches = s.batches;
    st.rejected = s.rejected;
    out.push_back(std::move(st));
  }
  return out;
}

void Integrator::Count(Source* source, RejectReason reason, std::uint64_t n, UpdateResult* result) {
  if (n == 0) return;
  result->rejected[reason] += n;
  rejected_total_[reason] += n;
  if (source != nullptr) source->rejected[reason] += n;
  if (IsInvalidInput(reason)) {
    std::string key = std::string(ReasonName(reason)) + "/" + (source ? source->name : std::string());
    WarnOnce(key, "integrator: rejected input (" + std::string(ReasonName(reason)) + ") from source '" +
                      (source ? source->name : std::string("?")) + "'");
  }
}

void Integrator::AdvanceClock(Timestamp stamp) {
  if (!now_ || stamp > *now_) now_ = stamp;
  // Configured sources start their silence timer at the first record.
  for (Source& s : sources_)
    if (!s.plug_stamp) s.plug_stamp = *now_;
}

UpdateResult Integrator::Plug(std::string_view name, const SourceSettings& settings, Timestamp stamp) {
  UpdateResult result;
  if (Source* existing = FindByName(name); existing != nullptr) {
    Count(existing, RejectReason::kAlreadyPlugged, 1, &result);
    return result;
  }
  if (name.empty() || !Validate(settings, "settings").empty()) {
    Count(nullptr, RejectReason::kInvalidSettings, 1, &result);
    return result;
  }
  if (sources_.size() >= static_cast<std::size_t>(spec_.limits.max_sources)) {
    Count(nullptr, RejectReason::kTooManySources, 1, &result);
    return result;
  }
  result.accepted = true;
  AdvanceClock(stamp);
  Source s;
  s.name = std::string(name);
  s.id = SourceId(next_id_++);
  s.settings = settings;
  s.type = settings.type;
  s.plug_stamp = stamp;
  // A source plugged while a cycle is being assembled gates from the next cycle.
  s.joins_next_cycle = std::any_of(sources_.begin(), sources_.end(), [](const Source& o) { return o.buffered; });
  sources_.push_back(std::move(s));
  AfterRecord(&result);
  return result;
}

UpdateResult Integrator::Plug(std::string_view name, Timestamp stamp) {
  return Plug(name, spec_.default_source, stamp);
}

UpdateResult Integrator::Unplug(std::string_view name, Timestamp stamp) {
  UpdateResult result;
  Source* source = FindByName(name);
  if (source == nullptr) {
    Count(nullptr, RejectReason::kUnknownSource, 1, &result);
    return result;
  }
  result.accepted = true;
  AdvanceClock(stamp);
  RemoveAllEntries(*source);
  const SourceId id = source->id;
  sources_.erase(std::remove_if(sources_.begin(), sources_.end(), [&](const Source& s) { return s.id == id; }),
                 sources_.end());
  AfterRecord(&result);
  return result;
}

UpdateResult Integrator::Tick(Timestamp stamp) {
  UpdateResult result;
  result.accepted = true;
  AdvanceClock(stamp);
  AfterRecord(&result);
  return result;
}

UpdateResult Integrator::Flush() {
  UpdateResult result;
  result.accepted = true;
  if (std::any_of(sources_.begin(), sources_.end(), [](const Source& s) { return s.buffered; }))
    FireCycle(/*partial=*/true, &result);
  return result;
}

UpdateResult Integrator::Add(const HypothesisBatch& batch) {
  UpdateResult result;
  Source* source = FindById(batch.source);
  if (source == nullptr) {
    Count(nullptr, RejectReason::kUnknownSource, 1, &result);
    return result;
  }
  if (source->last_stamp && batch.stamp <= *source->last_stamp) {
    Count(source, RejectReason::kStaleStamp, 1, &result);
    return result;
  }
  if (source->type && *source->type != batch.type) {
    Count(source, RejectReason::kTypeMismatch, 1, &result);
    return result;
  }
  if (batch.hypotheses.size() > static_cast<std::size_t>(spec_.limits.max_hypotheses_per_batch)) {
    Count(source, RejectReason::kBatchTooLarge, 1, &result);
    return result;
  }
  result.accepted = true;
  AdvanceClock(batch.stamp);
  source->type = batch.type;
  source->last_stamp = batch.stamp;
  source->active = true;  // a valid batch reactivates a silent source
  ++source->batches;
  if (source->buffered) Count(source, RejectReason::kSuperseded, 1, &result);
  BufferBatch(*source, batch, &result);
  AfterRecord(&result);
  return result;
}

void Integrator::BufferBatch(Source& source, const HypothesisBatch& batch, UpdateResult* result) {
  source.buffer.clear();
  std::uint64_t nan = 0, range = 0, bounds = 0;
  for (const Hypothesis& h : batch.hypotheses) {
    const bool force_finite = !h.f_W || h.f_W->allFinite();
    if (!std::isfinite(h.likelihood) || !h.p_W.allFinite() || !force_finite) {
      ++nan;
      continue;
    }
    if (h.likelihood < 0.0 || h.likelihood > 1.0) {
      ++range;
      continue;
    }
    const std::optional<VoxelKey> key = space_.grid().KeyOf(h.p_W);
    if (!key) {
      ++bounds;
      continue;
    }
    Buffered& b = source.buffer.emplace_back();
    b.key = *key;
    b.likelihood = h.likelihood;
    b.has_force = h.f_W.has_value();
    for (int i = 0; i < 3; ++i) b.f_W[i] = b.has_force ? (*h.f_W)[i] : 0.0;
  }
  Count(&source, RejectReason::kNan, nan, result);
  Count(&source, RejectReason::kLikelihoodRange, range, result);
  Count(&source, RejectReason::kOutOfBounds, bounds, result);
  source.buffered = true;
  source.buffer_seq = next_seq_++;
  source.buffer_stamp = batch.stamp;
}

void Integrator::AfterRecord(UpdateResult* result) {
  // Silence: a source goes inactive once now − last stamp ≥ silence_timeout (from its plug
  // stamp if it never delivered).
  for (Source& s : sources_) {
    if (!s.active) continue;
    const std::optional<Timestamp> ref = s.last_stamp ? s.last_stamp : s.plug_stamp;
    if (ref && Elapsed(*ref, *now_, s.settings.silence_timeout)) s.active = false;
  }
  // Expiry follows the clock, so the space never holds an expired entry between cycles.
  Expire();
  EraseIfEmpty();
  if (ShouldFire()) FireCycle(/*partial=*/false, result);
}

bool Integrator::ShouldFire() const {
  bool any_buffered = false;
  for (const Source& s : sources_) {
    any_buffered = any_buffered || s.buffered;
    const bool gates = s.active && !s.joins_next_cycle && s.settings.Gates(s.type);
    if (gates && !s.buffered) return false;
  }
  return any_buffered;
}

void Integrator::FireCycle(bool partial, UpdateResult* result) {
  ++cycles_;
  result->cycle = true;
  result->partial = partial;
  result->cycle_stamp = *now_;
  // Fuse in arrival order, so "arriving" in the Null rules means what it says.
  fuse_order_.clear();
  for (Source& s : sources_)
    if (s.buffered) fuse_order_.push_back(&s);
  std::sort(fuse_order_.begin(), fuse_order_.end(),
            [](const Source* a, const Source* b) { return a->buffer_seq < b->buffer_seq; });
  maybe_empty_.clear();
  for (Source* s : fuse_order_) FuseBuffered(*s, result);
  Expire();
  ApplyNullRegionsToStored(result);
  EraseIfEmpty();
  for (Source& s : sources_) {
    s.buffered = false;
    s.joins_next_cycle = false;
  }
}

void Integrator::FuseBuffered(Source& source, UpdateResult* result) {
  Generation generation;
  const Timestamp stamp = source.buffer_stamp;
  generation.stamp = stamp;
  if (!source.spare_refs.empty()) {
    generation.refs = std::move(source.spare_refs.back());
    source.spare_refs.pop_back();
    generation.refs.clear();
  }
  const HypothesisType type = *source.type;
  const bool sum = source.settings.single_contact;
  const bool regions = !null_regions_.empty();
  std::uint64_t in_null = 0, nulled = 0, full = 0;
  const std::size_t max_voxels = static_cast<std::size_t>(spec_.limits.max_voxels);
  for (const Buffered& h : source.buffer) {
    if (regions && type != HypothesisType::kNull && InNullRegion(space_.grid().CenterOf(h.key))) {
      ++in_null;
      continue;
    }
    auto [voxel, index] = space_.FindIndexed(h.key);
    // null_entries_ spares the scan of the voxel's entries when no Null entry lives anywhere.
    if (type != HypothesisType::kNull && voxel != nullptr && null_entries_ > 0 && voxel->HasNull()) {
      ++in_null;
      continue;
    }
    if (voxel == nullptr) {
      if (space_.size() >= max_voxels) {
        ++full;
        continue;
      }
      std::tie(voxel, index) = space_.FindOrInsertIndexed(h.key);
    }
    auto [e, inserted] = UpsertEntry(*voxel, source.id);
    if (inserted || e->stamp != stamp) {
      // First hypothesis of this batch here: it replaces the source's older entry (the
      // newest value wins), and a Null deletes the voxel's other non-Null entries.
      if (type == HypothesisType::kNull) {
        const auto before = voxel->entries.size();
        voxel->entries.erase(std::remove_if(voxel->entries.begin(), voxel->entries.end(),
                                            [&](const Entry& o) {
                                              return o.type != HypothesisType::kNull && o.source != source.id;
                                            }),
                             voxel->entries.end());
        nulled += before - voxel->entries.size();
        e = &*std::find_if(voxel->entries.begin(), voxel->entries.end(),
                           [&](const Entry& o) { return o.source == source.id; });
      }
      if (!inserted && e->type == HypothesisType::kNull) --null_entries_;
      if (type == HypothesisType::kNull) ++null_entries_;
      *e = Entry{};
      e->source = source.id;
      e->stamp = stamp;
      e->type = type;
      generation.refs.push_back({h.key, index});
    }
    // In-batch merging: sum (capped at 1) for single-contact sources, max otherwise.
    e->likelihood = sum ? std::min(1.0, e->likelihood + h.likelihood) : std::max(e->likelihood, h.likelihood);
    if (h.has_force) {
      for (int i = 0; i < 3; ++i) e->f_sum[i] += static_cast<float>(h.likelihood * h.f_W[i]);
      e->f_weight += static_cast<float>(h.likelihood);
    }
  }
  Count(&source, RejectReason::kInNull, in_null, result);
  Count(&source, RejectReason::kSpaceFull, full, result);
  Count(&source, RejectReason::kNulled, nulled, result);
  if (source.settings.retention == Retention::kReplace) {
    // Remove the previous batches' entries. Done after inserting, so voxels the new batch
    // also covers are updated in place (their entries now carry the new stamp and are
    // skipped) instead of being deleted and re-created.
    for (const Generation& g : source.generations) RemoveGeneration(source, g);
    for (Generation& g : source.generations) source.spare_refs.push_back(std::move(g.refs));
    source.generations.clear();
  }
  source.generations.push_back(std::move(generation));
}

void Integrator::RemoveGeneration(const Source& source, const Generation& generation) {
  for (const VoxelRef& ref : generation.refs) {
    Voxel* voxel = space_.AtIndex(ref.index, ref.key);
    if (voxel == nullptr) continue;  // deleted meanwhile (Null, expiry)
    if (RemoveEntry(*voxel, source.id, generation.stamp, &null_entries_) && voxel->entries.empty())
      maybe_empty_.push_back(ref.key.Packed());
  }
}

void Integrator::RemoveAllEntries(Source& source) {
  maybe_empty_.clear();
  for (const Generation& g : source.generations) RemoveGeneration(source, g);
  source.generations.clear();
  source.buffered = false;
  EraseIfEmpty();
}

void Integrator::Expire() {
  // Entries expire when now − stamp ≥ ttl; a source's generations are in stamp order.
  for (Source& s : sources_) {
    std::size_t expired = 0;
    while (expired < s.generations.size() &&
           Elapsed(s.generations[expired].stamp, *now_, s.settings.ttl)) {
      RemoveGeneration(s, s.generations[expired]);
      ++expired;
    }
    if (expired == 0) continue;
    for (std::size_t i = 0; i < expired; ++i) s.spare_refs.push_back(std::move(s.generations[i].refs));
    s.generations.erase(s.generations.begin(), s.generations.begin() + static_cast<std::ptrdiff_t>(expired));
  }
}

bool Integrator::InNullRegion(const Eigen::Vector3d& p_W) const {
  for (const auto& [name, state] : null_regions_)
    if (state.region->Contains(p_W)) return true;
  return false;
}

void Integrator::ApplyNullRegionsToStored(UpdateResult* result) {
  // Stored voxels passed every region when they arrived: only a region set or changed since
  // the last check can hold one now.
  changed_regions_.clear();
  for (auto& [name, state] : null_regions_) {
    const std::uint64_t version = state.region->version();
    if (state.checked == version) continue;
    state.checked = version;
    changed_regions_.push_back(state.region.get());
  }
  if (changed_regions_.empty()) return;
  region_hits_.clear();
  space_.ForEachVoxel([&](const Voxel& v) {
    const Eigen::Vector3d p = space_.grid().CenterOf(v.key);
    for (const NullRegion* region : changed_regions_)
      if (region->Contains(p)) {
        region_hits_.push_back(v.key.Packed());
        break;
      }
  });
  for (std::uint64_t packed : region_hits_) {
    Voxel* v = space_.FindMutable(VoxelKey::FromPacked(packed));
    bool removed = false;
    for (const Entry& e : v->entries) {
      if (e.type == HypothesisType::kNull) continue;
      Count(FindById(e.source), RejectReason::kNulled, 1, result);
      removed = true;
    }
    if (!removed) continue;
    v->entries.erase(std::remove_if(v->entries.begin(), v->entries.end(),
                                    [](const Entry& e) { return e.type != HypothesisType::kNull; }),
                     v->entries.end());
    maybe_empty_.push_back(packed);
  }
}

void Integrator::EraseIfEmpty() {
  for (std::uint64_t packed : maybe_empty_) {
    const VoxelKey key = VoxelKey::FromPacked(packed);
    const Voxel* v = space_.Find(key);
    if (v != nullptr && v->entries.empty()) space_.Erase(key);
  }
  maybe_empty_.clear();
}

void Integrator::SetNullRegion(const std::string& name, std::shared_ptr<const NullRegion> region) {
  CF_DEMAND(region != nullptr);
  null_regions_[name] = RegionState{std::move(region), std::nullopt};
}

void Integrator::RemoveNullRegion(const std::string& name) { null_regions_.erase(name); }

}  // namespace contactfusion::fusion
