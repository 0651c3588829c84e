#include "contactfusion/cli/fuse_command.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <iostream>

#include "contactfusion/cli/command_input.hpp"
#include "contactfusion/cli/data_dir.hpp"
#include "contactfusion/common/output_file.hpp"
#include "contactfusion/common/error.hpp"
#include "contactfusion/fusion/condenser.hpp"
#include "contactfusion/fusion/integrator.hpp"
#include "contactfusion/fusion/space_export.hpp"
#include "contactfusion/io/fuse_config.hpp"
#include "contactfusion/io/fuse_records.hpp"

namespace contactfusion::predictor {
namespace {

using Json = nlohmann::ordered_json;
using fusion::RejectReason;

Json Vec(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }

Json Rejected(const fusion::RejectionCounts& counts, bool include_zero) {
  Json j = Json::object();
  for (RejectReason r : fusion::kAllRejectReasons)
    if (include_zero || counts[r] > 0) j[std::string(fusion::ReasonName(r))] = counts[r];
  return j;
}

std::vector<std::string> SortedNames(const fusion::Integrator& integrator, const std::vector<fusion::SourceId>& ids) {
  std::vector<std::string> names;
  for (auto id : ids) names.emplace_back(integrator.SourceName(id));
  std::sort(names.begin(), names.end());
  return names;
}

Json CycleJson(const fusion::Integrator& integrator, const FuseConfig& config, const fusion::UpdateResult& result,
               const fusion::RejectionCounts& rejected, bool with_voxels, fusion::CondenseScratch* scratch,
               std::vector<fusion::Contact>* contacts) {
  fusion::Condense(config.condenser, integrator.space(), scratch, contacts);
  Json cycle;
  cycle["stamp_ns"] = result.cycle_stamp.ns();
  if (result.partial) cycle["partial"] = true;
  Json cs = Json::array();
  for (const fusion::Contact& c : *contacts) {
    Json o;
    o["centroid"] = Vec(c.centroid_W);
    o["sigma_m"] = c.sigma_m;
    o["peak_likelihood"] = c.peak_likelihood;
    o["total_likelihood"] = c.total_likelihood;
    o["voxel_count"] = c.voxel_count;
    o["sources"] = SortedNames(integrator, c.sources);
    o["force"] = c.f_W ? Vec(*c.f_W) : Json(nullptr);
    cs.push_back(std::move(o));
  }
  cycle["contacts"] = std::move(cs);
  cycle["rejected"] = Rejected(rejected, false);
  if (with_voxels) {
    const fusion::HypothesisSpace& space = integrator.space();
    std::vector<fusion::VoxelKey> keys;
    space.SortedKeys(&keys);
    Json vs = Json::array();
    for (const auto& key : keys) {
      const fusion::Voxel& v = *space.Find(key);
      const fusion::HypothesisType shown = v.ShownType();
      if (shown == fusion::HypothesisType::kSupport) continue;  // Support alone is never reported
      Json o;
      o["center"] = Vec(space.grid().CenterOf(key));
      o["likelihood"] = v.Likelihood();
      o["type"] = std::string(fusion::TypeName(shown));
      Json src = Json::object();
      std::vector<std::pair<std::string, double>> named;
      for (const auto& e : v.entries) named.emplace_back(std::string(integrator.SourceName(e.source)), e.likelihood);
      std::sort(named.begin(), named.end());
      for (const auto& [n, p] : named) src[n] = p;
      o["sources"] = std::move(src);
      vs.push_back(std::move(o));
    }
    cycle["voxels"] = std::move(vs);
  }
  return cycle;
}

std::string Extension(const std::string& path) {
  const auto dot = path.rfind('.');
  return dot == std::string::npos ? std::string() : path.substr(dot);
}

std::string Plural(std::uint64_t n, const char* unit) { return std::to_string(n) + " " + unit + (n == 1 ? "" : "s"); }

}  // namespace

int RunFuse(const FuseOptions& options, std::istream& stdin_stream, std::ostream& out, std::ostream& err) {
  FuseConfig config;
  try {
    config = LoadFuseConfig(options.config, options.overrides);
  } catch (const LoadError& e) {
    err << "contactfusion fuse: " << e.what() << '\n';
    return 2;
  }
  if (!options.octomap.empty() && Extension(options.octomap) != ".bt" && Extension(options.octomap) != ".ot") {
    err << "contactfusion fuse: --octomap " << options.octomap << ": expected a file name ending in .bt or .ot\n";
    return 2;
  }

  if (const std::string same = OutputThatIsTheInput(options.input, {options.output, options.octomap, options.ply});
      !same.empty()) {
    err << "contactfusion fuse: " << same << ": is the input; refusing to write over it\n";
    return 2;
  }
  if (const std::string twice = OutputNamedTwice({options.output, options.octomap, options.ply}); !twice.empty()) {
    err << "contactfusion fuse: " << twice << ": named by two of --output, --octomap, --ply\n";
    return 2;
  }
  CommandInput input(options.input, stdin_stream);
  if (!input.ok()) {
    err << "contactfusion fuse: " << options.input << ": cannot open the input file\n";
    return 2;
  }
  const std::string& name = input.name();

  fusion::Integrator integrator(config.integrator);
  fusion::CondenseScratch scratch;
  std::vector<fusion::Contact> contacts;
  Json cycles = Json::array();
  fusion::RejectionCounts pending;  // since the previous cycle

  auto on_result = [&](const fusion::UpdateResult& r, const std::string& where) -> bool {
    pending += r.rejected;
    if (options.strict && r.rejected.InvalidTotal() > 0) {
      std::string reasons;
      for (RejectReason reason : fusion::kAllRejectReasons)
        if (fusion::IsInvalidInput(reason) && r.rejected[reason] > 0)
          reasons += (reasons.empty() ? "" : ", ") + std::string(fusion::ReasonName(reason)) + " (" +
                     std::to_string(r.rejected[reason]) + ")";
      err << "contactfusion fuse: " << where << ": rejected (--strict): " << reasons << '\n';
      return false;
    }
    if (r.cycle) {
      cycles.push_back(CycleJson(integrator, config, r, pending, options.voxels, &scratch, &contacts));
      pending = {};
    }
    return true;
  };

  std::string line;
  std::uint64_t line_number = 0;
  std::uint64_t records = 0, accepted = 0;
  std::set<std::string> unknown_sources;  // each named once on standard error
  try {
    while (input.NextLine(&line)) {
      ++line_number;
      const std::string where = name + ":" + std::to_string(line_number);
      std::optional<FuseRecord> record = ParseFuseRecord(line, where);
      if (!record) continue;
      ++records;
      fusion::UpdateResult result;
      switch (record->kind) {
        case FuseRecord::Kind::kTick: result = integrator.Tick(record->stamp); break;
        case FuseRecord::Kind::kUnplug: result = integrator.Unplug(record->source, record->stamp); break;
        case FuseRecord::Kind::kPlug: {
          if (record->settings_json) {
            std::vector<std::string> errors;
            const fusion::SourceSettings settings = ParseSourceSettings(
                *record->settings_json, where + ": settings", config.integrator.default_source, &errors);
            if (!errors.empty()) throw InputError(errors.front());
            result = integrator.Plug(record->source, settings, record->stamp);
          } else {
            result = integrator.Plug(record->source, record->stamp);
          }
          break;
        }
        case FuseRecord::Kind::kBatch: {
          fusion::HypothesisBatch batch;
          batch.source = integrator.FindSource(record->source).value_or(fusion::SourceId{});
          batch.stamp = record->stamp;
          batch.type = record->type;
          batch.hypotheses = std::move(record->hypotheses);
          result = integrator.Add(batch);
          break;
        }
      }
      if (result.accepted) ++accepted;
      if (result.rejected[RejectReason::kUnknownSource] > 0 && unknown_sources.insert(record->source).second)
        err << "contactfusion fuse: " << where << ": source '" << record->source
            << "' is not plugged: plug it with a plug event, or declare it under integrator.sources in --config"
               " (config/integrator.yaml declares ft, tactile, motion and base)\n";
      if (!on_result(result, where)) return 2;
    }
    if (input.stream().bad()) {
      err << "contactfusion fuse: " << name << ": read error after line " << line_number << '\n';
      return 2;
    }
    if (options.flush && !on_result(integrator.Flush(), name + ": end of input")) return 2;
  } catch (const InputError& e) {
    err << "contactfusion fuse: " << e.what() << '\n';
    return 2;
  }

  // One cycle per line: readable, diffable, and still one JSON document.
  std::string text = "{\"cycles\": [";
  for (std::size_t i = 0; i < cycles.size(); ++i) text += (i ? ",\n  " : "\n  ") + cycles[i].dump();
  text += cycles.empty() ? "],\n" : "\n],\n";
  text += "\"rejected_total\": " + Rejected(integrator.rejected_total(), true).dump() + "}\n";
  try {
    if (!options.octomap.empty())
      WriteAtomically(options.octomap, Extension(options.octomap), [&](const std::string& tmp) {
        fusion::WriteOctomap(integrator.space(), config.condenser.t_low, tmp);
      });
    if (!options.ply.empty())
      WriteAtomically(options.ply, ".ply", [&](const std::string& tmp) { fusion::WritePly(integrator.space(), tmp); });
    if (options.output.empty()) {
      out << text;
      out.flush();
    } else {
      WriteAtomically(options.output, ".json", [&](const std::string& tmp) {
        std::ofstream f(tmp, std::ios::binary);
        f << text;
        f.close();
        CF_THROW_UNLESS(f.good(), options.output, ": cannot write");
      });
    }
  } catch (const LoadError& e) {
    err << "contactfusion fuse: " << e.what() << '\n';
    return 1;
  }
  err << "contactfusion fuse: " << Plural(records, "record") << ", " << Plural(integrator.cycle_count(), "cycle")
      << ", " << Plural(integrator.rejected_total().InvalidTotal(), "invalid input") << '\n';
  if (records > 0 && accepted == 0) {  // nothing fused: loud, whatever was written
    err << "contactfusion fuse: every record was rejected; nothing was fused\n";
    return 3;
  }
  return 0;
}

}  // namespace contactfusion::predictor
