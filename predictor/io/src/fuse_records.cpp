#include "contactfusion/io/fuse_records.hpp"

#include <nlohmann/json.hpp>

#include "contactfusion/io/json_line.hpp"

#include <limits>
#include <set>

namespace contactfusion::predictor {
namespace {

using nlohmann::json;

[[noreturn]] void Fail(const std::string& where, const std::string& field, const std::string& what) {
  throw InputError(where + ": " + field + ": " + what);
}

std::string Brief(const json& j) {
  std::string s = j.dump();
  return s.size() > 40 ? s.substr(0, 37) + "..." : s;
}

void CheckKeys(const json& object, const std::set<std::string>& allowed, const std::string& where,
               const std::string& prefix) {
  for (auto it = object.begin(); it != object.end(); ++it) {
    if (allowed.count(it.key())) continue;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    Fail(where, prefix + it.key(), "unknown field (expected one of: " + list + ")");
  }
}

const json& Require(const json& object, const char* key, const std::string& where, const std::string& prefix,
                    const std::string& expected) {
  auto it = object.find(key);
  if (it == object.end()) Fail(where, prefix + key, "missing (expected " + expected + ")");
  return *it;
}

Timestamp ReadStamp(const json& object, const std::string& where) {
  const json& j = Require(object, "stamp_ns", where, "", "an integer, nanoseconds");
  const std::optional<std::int64_t> ns = AsInt64(j);
  if (!ns) Fail(where, "stamp_ns", "got " + Brief(j) + ", expected an integer that fits in int64 (nanoseconds)");
  return Timestamp(*ns);
}

std::string ReadString(const json& object, const char* key, const std::string& where) {
  const json& j = Require(object, key, where, "", "a string");
  if (!j.is_string()) Fail(where, key, "got " + Brief(j) + ", expected a string");
  return j.get<std::string>();
}

Eigen::Vector3d ReadVector(const json& j, const std::string& where, const std::string& field) {
  if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() || !j[2].is_number())
    Fail(where, field, "got " + Brief(j) + ", expected an array of three numbers");
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

}  // namespace

std::optional<FuseRecord> ParseFuseRecord(const std::string& line, const std::string& where) {
  if (line.find_first_not_of(" \t\r") == std::string::npos) return std::nullopt;
  const json j = ParseJsonLine(line, where);
  if (!j.is_object()) Fail(where, "(record)", "got " + Brief(j) + ", expected a JSON object");

  FuseRecord r;
  if (j.contains("event")) {
    const std::string event = ReadString(j, "event", where);
    r.stamp = ReadStamp(j, where);
    if (event == "tick") {
      CheckKeys(j, {"event", "stamp_ns"}, where, "");
      r.kind = FuseRecord::Kind::kTick;
    } else if (event == "plug" || event == "unplug") {
      r.kind = event == "plug" ? FuseRecord::Kind::kPlug : FuseRecord::Kind::kUnplug;
      r.source = ReadString(j, "source", where);
      if (r.kind == FuseRecord::Kind::kPlug) {
        CheckKeys(j, {"event", "stamp_ns", "source", "settings"}, where, "");
        if (j.contains("settings")) {
          if (!j["settings"].is_object()) Fail(where, "settings", "got " + Brief(j["settings"]) + ", expected an object");
          r.settings_json = j["settings"].dump();
        }
      } else {
        CheckKeys(j, {"event", "stamp_ns", "source"}, where, "");
      }
    } else {
      Fail(where, "event", "got \"" + event + "\", expected \"plug\", \"unplug\" or \"tick\"");
    }
    return r;
  }

  r.kind = FuseRecord::Kind::kBatch;
  CheckKeys(j, {"source", "type", "stamp_ns", "hypotheses"}, where, "");
  r.source = ReadString(j, "source", where);
  const std::string type = ReadString(j, "type", where);
  const auto parsed = fusion::ParseType(type);
  if (!parsed) Fail(where, "type", "got \"" + type + "\", expected \"regular\", \"support\" or \"null\"");
  r.type = *parsed;
  r.stamp = ReadStamp(j, where);
  const json& hs = Require(j, "hypotheses", where, "", "an array of hypotheses");
  if (!hs.is_array()) Fail(where, "hypotheses", "got " + Brief(hs) + ", expected an array of hypotheses");
  r.hypotheses.reserve(hs.size());
  for (std::size_t i = 0; i < hs.size(); ++i) {
    const std::string prefix = "hypotheses[" + std::to_string(i) + "].";
    const json& h = hs[i];
    if (!h.is_object()) Fail(where, prefix.substr(0, prefix.size() - 1), "got " + Brief(h) + ", expected an object");
    CheckKeys(h, {"p", "l", "force"}, where, prefix);
    fusion::Hypothesis hyp;
    hyp.p_W = ReadVector(Require(h, "p", where, prefix, "an array of three numbers"), where, prefix + "p");
    const json& l = Require(h, "l", where, prefix, "a number, the likelihood");
    if (!l.is_number()) Fail(where, prefix + "l", "got " + Brief(l) + ", expected a number, the likelihood");
    hyp.likelihood = l.get<double>();
    if (h.contains("force") && !h["force"].is_null()) hyp.f_W = ReadVector(h["force"], where, prefix + "force");
    r.hypotheses.push_back(std::move(hyp));
  }
  return r;
}

std::string FormatBatchRecord(const std::string& source, const fusion::HypothesisBatch& batch) {
  nlohmann::ordered_json j;
  j["source"] = source;
  j["type"] = std::string(fusion::TypeName(batch.type));
  j["stamp_ns"] = batch.stamp.ns();
  auto& hs = j["hypotheses"] = nlohmann::ordered_json::array();
  for (const auto& h : batch.hypotheses) {
    nlohmann::ordered_json o;
    o["p"] = {h.p_W.x(), h.p_W.y(), h.p_W.z()};
    o["l"] = h.likelihood;
    if (h.f_W) o["force"] = {h.f_W->x(), h.f_W->y(), h.f_W->z()};
    hs.push_back(std::move(o));
  }
  return j.dump();
}

std::string FormatPlugRecord(const std::string& source, const fusion::SourceSettings& s, Timestamp stamp) {
  auto seconds = [](Duration d) {
    return d == Duration::max() ? std::string("\".inf\"") : std::to_string(ToSeconds(d));
  };
  return std::string("{\"event\": \"plug\", \"source\": \"") + source + "\", \"stamp_ns\": " + std::to_string(stamp.ns()) +
         ", \"settings\": {\"type\": \"" + std::string(fusion::TypeName(*s.type)) + "\", \"ttl\": " + seconds(s.ttl) +
         ", \"silence_timeout\": " + seconds(s.silence_timeout) + ", \"gating\": " + (s.Gates(s.type) ? "true" : "false") +
         ", \"retention\": \"" + std::string(fusion::RetentionName(s.retention)) + "\", \"single_contact\": " +
         (s.single_contact ? "true" : "false") + "}}";
}

void JsonlBatchRecorder::OnPlug(const std::string& source, const fusion::SourceSettings& settings, Timestamp stamp) {
  *out_ << FormatPlugRecord(source, settings, stamp) << "\n";
}

void JsonlBatchRecorder::OnBatch(const std::string& source, const fusion::HypothesisBatch& batch) {
  *out_ << FormatBatchRecord(source, batch) << "\n";
}

}  // namespace contactfusion::predictor
