#include "contactfusion/cli/replay_command.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <cstdio>

#include "contactfusion/cli/command_input.hpp"
#include "contactfusion/cli/data_dir.hpp"
#include "contactfusion/common/output_file.hpp"
#include "contactfusion/common/error.hpp"
#include "contactfusion/io/fuse_records.hpp"
#include "contactfusion/io/readings.hpp"
#include "contactfusion/io/service_config_yaml.hpp"
#include "contactfusion/prediction/prediction_service.hpp"

namespace contactfusion::predictor {
namespace {

using Json = nlohmann::ordered_json;

Json V(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }

// One cycle as replay writes it: contacts (frames: world unless named), events, surprises.
Json CycleJson(const PredictionService& service, const CycleOutput& c) {
  const auto& model = service.mirror().model();
  Json cycle;
  cycle["stamp_ns"] = c.stamp.ns();
  Json contacts = Json::array();
  for (const auto& a : c.contacts) {
    Json o;
    o["id"] = a.id;
    o["link"] = a.link ? Json(model.links()[static_cast<std::size_t>(a.link->value())].name) : Json(nullptr);
    o["object"] = a.object ? Json(service.mirror().objects()[static_cast<std::size_t>(a.object->value())].name) : Json(nullptr);
    o["centroid"] = V(a.contact.centroid_W);
    o["point_in_link"] = V(a.p_L);
    o["normal"] = V(a.n_W);
    o["sigma_m"] = a.contact.sigma_m;
    o["peak_likelihood"] = a.contact.peak_likelihood;
    o["total_likelihood"] = a.contact.total_likelihood;
    o["confidence"] = a.confidence;
    o["force"] = a.force_W ? V(*a.force_W) : Json(nullptr);
    Json sources = Json::array();
    for (fusion::SourceId id : a.contact.sources) sources.push_back(std::string(service.SourceName(id)));
    o["sources"] = std::move(sources);
    contacts.push_back(std::move(o));
  }
  cycle["contacts"] = std::move(contacts);
  Json events = Json::array();
  for (const auto& e : c.events) events.push_back({{"kind", e.kind == ContactEvent::Kind::kMade ? "made" : "broken"}, {"id", e.id}});
  cycle["events"] = std::move(events);
  Json surprises = Json::array();
  const auto object_name = [&](std::optional<scene::ObjectIndex> o) {
    return o ? Json(service.mirror().objects()[static_cast<std::size_t>(o->value())].name) : Json(nullptr);
  };
  for (const auto& s : c.surprises)
    surprises.push_back({{"kind", s.kind == SurpriseEvent::Kind::kUnexpected ? "unexpected" : "missing"},
                         {"position", V(s.p_W)},
                         {"magnitude", s.magnitude},
                         {"object", object_name(s.object)},
                         {"link", s.link ? Json(model.links()[static_cast<std::size_t>(s.link->value())].name) : Json(nullptr)}});
  cycle["surprises"] = std::move(surprises);
  // Objects whose belief this cycle refined from their touches: position, orientation (x, y,
  // z, w) and the position σ along the least certain direction.
  Json refined = Json::array();
  for (const auto& [object, estimate] : c.refined) {
    const Eigen::Quaterniond q(estimate.X_WO.linear());
    refined.push_back({{"object", object_name(object)},
                       {"position", V(estimate.X_WO.translation())},
                       {"orientation", Json::array({q.x(), q.y(), q.z(), q.w()})},
                       {"position_sigma_m", scene::PositionSigma(estimate)}});
  }
  cycle["refined"] = std::move(refined);
  return cycle;
}

}  // namespace

int RunReplay(const ReplayOptions& options, std::istream& stdin_stream, std::ostream& out, std::ostream& err) {
  std::unique_ptr<PredictionService> service;
  try {
    const std::string config = options.config.empty() ? DataFile("config/service.yaml") : options.config;
    service = std::make_unique<PredictionService>(LoadServiceSetup(config));
  } catch (const LoadError& e) {
    err << "contactfusion replay: " << e.what() << '\n';
    return 2;
  }
  if (const std::string same = OutputThatIsTheInput(options.input, {options.output, options.record}); !same.empty()) {
    err << "contactfusion replay: " << same << ": is the input; refusing to write over it\n";
    return 2;
  }
  if (const std::string twice = OutputNamedTwice({options.output, options.record}); !twice.empty()) {
    err << "contactfusion replay: " << twice << ": named by both --output and --record\n";
    return 2;
  }
  CommandInput input(options.input, stdin_stream);
  if (!input.ok()) {
    err << "contactfusion replay: " << options.input << ": cannot open the readings\n";
    return 2;
  }
  const std::string& name = input.name();
  const std::filesystem::path& dir = input.dir();
  // Files are written beside their destination and renamed onto it only when the run ends
  // without a malformed line, so a failed run leaves an existing file as it was.
  PendingFiles pending;
  std::ofstream record;
  std::unique_ptr<JsonlBatchRecorder> recorder;
  if (!options.record.empty()) {
    record.open(pending.Add(options.record));
    if (!record.good()) {  // it used to record nothing and exit 0
      err << "contactfusion replay: " << options.record << ": cannot write the recording\n";
      return 1;
    }
    recorder = std::make_unique<JsonlBatchRecorder>(&record);
    service->Record(recorder.get());
  }
  // Each cycle is written as soon as it completes, so `replay -` works in a pipe; a file given
  // with --output is written the same way, under its temporary name.
  std::ofstream out_file;
  std::ostream* o = &out;
  if (!options.output.empty()) {
    out_file.open(pending.Add(options.output));
    if (!out_file.good()) {
      err << "contactfusion replay: " << options.output << ": cannot write the output\n";
      return 1;
    }
    o = &out_file;
  }
  *o << "{\"cycles\": [";
  std::size_t cycles = 0;
  std::map<std::string, std::uint64_t> refused;
  std::string line;
  std::uint64_t line_number = 0;
  std::vector<CycleOutput> taken;
  try {
    while (input.NextLine(&line)) {
      ++line_number;
      const std::string where = name + ":" + std::to_string(line_number);
      const std::optional<Reading> reading = ParseReading(line, where, dir);
      if (!reading) continue;
      const std::optional<Refusal> why = Deliver(*reading, service.get());
      const std::string type = ReadingTypeName(reading->kind);
      if (why && ++refused[type + ": " + why->detail] == 1)  // each reason once, where it first happened
        err << "contactfusion replay: " << where << ": " << type << " refused (" << NameOfEnum(why->kind) << "): " << why->detail << '\n';
      service->TakeCycles(&taken);
      for (const CycleOutput& c : taken) {
        *o << (cycles++ ? ",\n  " : "\n  ") << CycleJson(*service, c).dump(-1, ' ', false, Json::error_handler_t::replace);
        o->flush();
      }
    }
  } catch (const InputError& e) {
    err << "contactfusion replay: " << e.what() << '\n';
    return 2;
  }
  *o << (cycles ? "\n],\n" : "],\n");
  Json health = Json::array();
  std::string never_sent;
  for (const auto& s : service->Health()) {
    // A source that never delivered is not active, whatever its silence timeout says.
    const bool sent = s.batches > 0;
    health.push_back({{"source", s.name}, {"active", s.active && sent}, {"batches", s.batches},
                      {"last_stamp_ns", s.last_stamp ? Json(s.last_stamp->ns()) : Json(nullptr)}});
    if (!sent && s.name != "simulator" && s.name != "motion") never_sent += (never_sent.empty() ? "" : ", ") + s.name;
  }
  Json refused_json = Json::object();
  std::uint64_t refused_total = 0;
  for (const auto& [k, v] : refused) {
    refused_json[k] = v;
    refused_total += v;
  }
  *o << "\"health\": " << health.dump(-1, ' ', false, Json::error_handler_t::replace) << ",\n\"refused\": " << refused_json.dump(-1, ' ', false, Json::error_handler_t::replace) << "}\n";
  o->flush();
  record.close();
  out_file.close();
  if (!record.good() && !options.record.empty()) {
    err << "contactfusion replay: " << options.record << ": cannot write the recording\n";
    return 1;
  }
  if (!out_file.good() && !options.output.empty()) {
    err << "contactfusion replay: " << options.output << ": cannot write the output\n";
    return 1;
  }
  if (auto failed = pending.Commit()) {
    err << "contactfusion replay: " << *failed << '\n';
    return 1;
  }
  err << "contactfusion replay: " << line_number << " lines, " << cycles << " cycles\n";
  if (!never_sent.empty())
    err << "contactfusion replay: warning: plugged but never sent a reading: " << never_sent
        << " (the robot config describes the sensor; the input has none of its readings)\n";
  if (refused_total > 0) {
    err << "contactfusion replay: " << refused_total << " reading" << (refused_total == 1 ? " was" : "s were")
        << " refused (listed under \"refused\"); exit 3\n";
    return 3;
  }
  if (options.strict && !never_sent.empty()) return 3;
  return 0;
}

}  // namespace contactfusion::predictor
