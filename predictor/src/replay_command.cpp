#include "contactfusion/predictor/replay_command.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>

#include "contactfusion/common/error.hpp"
#include "contactfusion/predictor/fuse_records.hpp"
#include "contactfusion/predictor/prediction_service.hpp"
#include "contactfusion/scene/png_writer.hpp"

namespace contactfusion::predictor {
namespace {

using nlohmann::json;
using Json = nlohmann::ordered_json;

[[noreturn]] void Fail(const std::string& where, const std::string& field, const std::string& what) {
  throw InputError(where + ": " + field + ": " + what);
}

const json& Field(const json& j, const char* key, const std::string& where, const char* expected) {
  auto it = j.find(key);
  if (it == j.end()) Fail(where, key, std::string("missing (expected ") + expected + ")");
  return *it;
}

Timestamp Stamp(const json& j, const std::string& where) {
  const json& s = Field(j, "stamp_ns", where, "an integer, nanoseconds");
  if (!s.is_number_integer()) Fail(where, "stamp_ns", "expected an integer (int64 nanoseconds)");
  return Timestamp(s.get<std::int64_t>());
}

std::vector<double> Numbers(const json& j, const char* key, const std::string& where, std::size_t size) {
  const json& a = Field(j, key, where, "an array of numbers");
  if (!a.is_array() || (size > 0 && a.size() != size)) Fail(where, key, "expected an array of " + (size ? std::to_string(size) + " " : std::string()) + "numbers");
  std::vector<double> out;
  for (const auto& v : a) {
    if (!v.is_number()) Fail(where, key, "expected numbers only");
    out.push_back(v.get<double>());
  }
  return out;
}

Eigen::Vector3d Vec3(const json& j, const char* key, const std::string& where) {
  const auto v = Numbers(j, key, where, 3);
  return {v[0], v[1], v[2]};
}

Json V(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }

}  // namespace

int RunReplay(const ReplayOptions& options, std::istream& stdin_stream, std::ostream& out, std::ostream& err) {
  const std::string config = options.config.empty() ? std::string(CONTACTFUSION_SOURCE_DIR) + "/config/service.yaml" : options.config;
  std::unique_ptr<PredictionService> service;
  try {
    service = std::make_unique<PredictionService>(config);
  } catch (const LoadError& e) {
    err << "contactfusion replay: " << e.what() << '\n';
    return 2;
  }
  std::ifstream file;
  std::istream* in = &stdin_stream;
  const std::string name = options.input == "-" ? "<stdin>" : options.input;
  if (options.input != "-") {
    file.open(options.input);
    if (!file.good()) {
      err << "contactfusion replay: " << options.input << ": cannot open the readings\n";
      return 2;
    }
    in = &file;
  }
  const std::filesystem::path dir = std::filesystem::absolute(options.input == "-" ? "." : options.input).parent_path();
  std::ofstream record;
  if (!options.record.empty()) {
    record.open(options.record);
    service->Record(&record);
  }
  const auto& model = service->mirror().model();
  std::string text = "{\"cycles\": [";
  std::size_t cycles = 0;
  std::map<std::string, std::uint64_t> refused;
  std::string line;
  std::uint64_t line_number = 0;
  try {
    while (std::getline(*in, line)) {
      ++line_number;
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      const std::string where = name + ":" + std::to_string(line_number);
      json j;
      try {
        j = json::parse(line);
      } catch (const json::parse_error& e) {
        throw InputError(where + ": not valid JSON (" + e.what() + ")");
      }
      if (!j.is_object() || !j.contains("type") || !j["type"].is_string()) Fail(where, "type", "expected a reading type string");
      const std::string type = j["type"];
      const Timestamp stamp = Stamp(j, where);
      std::optional<std::string> why;
      if (type == "joint_state") {
        const json& n = Field(j, "name", where, "an array of joint names");
        if (!n.is_array()) Fail(where, "name", "expected an array of joint names");
        std::vector<std::string> names;
        for (const auto& v : n) {
          if (!v.is_string()) Fail(where, "name", "expected strings");
          names.push_back(v);
        }
        why = service->OnJointState(stamp, names, Numbers(j, "position", where, names.size()));
      } else if (type == "wrench") {
        generators::WrenchReading r;
        r.stamp = stamp;
        r.force_S = Vec3(j, "force", where);
        r.torque_S = Vec3(j, "torque", where);
        why = service->OnWrench(r);
      } else if (type == "tactile") {
        generators::TactileReading r;
        r.stamp = stamp;
        const json& pads = Field(j, "pads", where, "an array of pads");
        if (!pads.is_array()) Fail(where, "pads", "expected an array of arrays of numbers");
        for (std::size_t i = 0; i < pads.size(); ++i) {
          json wrapper = {{"p", pads[i]}};
          r.pads.push_back(Numbers(wrapper, "p", where + ": pads[" + std::to_string(i) + "]", 0));
        }
        why = service->OnTactile(r);
      } else if (type == "depth") {
        generators::DepthImage image;
        image.stamp = stamp;
        image.width = Field(j, "width", where, "pixels").get<int>();
        image.height = Field(j, "height", where, "pixels").get<int>();
        image.depth.resize(static_cast<std::size_t>(image.width) * image.height);
        if (j.contains("png")) {  // 16-bit PNG in millimetres, 0 = invalid
          if (!j["png"].is_string()) Fail(where, "png", "expected a file name");
          const std::filesystem::path p = dir / j["png"].get<std::string>();
          int w = 0, h = 0;
          std::vector<std::uint16_t> mm;
          try {
            mm = scene::ReadPngGray16(p.string(), &w, &h);
          } catch (const LoadError& e) {
            Fail(where, "png", e.what());
          }
          if (w != image.width || h != image.height)
            Fail(where, "png", p.string() + " is " + std::to_string(w) + "x" + std::to_string(h) + ", not width x height");
          for (std::size_t i = 0; i < mm.size(); ++i) image.depth[i] = static_cast<float>(mm[i]) * 0.001f;
        } else {
          const json& raw = Field(j, "raw", where, "a float32 file of width x height metres, or png");
          if (!raw.is_string()) Fail(where, "raw", "expected a file name");
          const std::filesystem::path p = dir / raw.get<std::string>();
          std::ifstream f(p, std::ios::binary);
          if (!f.good()) Fail(where, "raw", "cannot open " + p.string());
          f.read(reinterpret_cast<char*>(image.depth.data()), static_cast<std::streamsize>(image.depth.size() * sizeof(float)));
          if (f.gcount() != static_cast<std::streamsize>(image.depth.size() * sizeof(float)))
            Fail(where, "raw", p.string() + " holds fewer than width x height float32 values");
        }
        why = service->OnDepth(image);
      } else if (type == "object_pose") {
        const json& obj = Field(j, "object", where, "an object name");
        if (!obj.is_string()) Fail(where, "object", "expected a name");
        scene::PoseEstimate e;
        e.stamp = stamp;
        e.X_WO.translation() = Vec3(j, "position", where);
        const auto q = Numbers(j, "orientation", where, 4);  // x, y, z, w
        e.X_WO.linear() = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized().toRotationMatrix();
        if (j.contains("covariance")) {
          const auto c = Numbers(j, "covariance", where, 36);
          for (int k = 0; k < 36; ++k) e.covariance(k / 6, k % 6) = c[static_cast<std::size_t>(k)];
        }
        why = service->OnObjectPose(obj, e);
      } else if (type == "tare") {
        service->Tare();
      } else if (type == "reset") {
        service->Reset();
      } else {
        Fail(where, "type", "got \"" + type + "\", expected joint_state, wrench, tactile, depth, object_pose, tare or reset");
      }
      if (why) ++refused[type + ": " + *why];
      for (const CycleOutput& c : service->TakeCycles()) {
        Json cycle;
        cycle["stamp_ns"] = c.stamp.ns();
        Json contacts = Json::array();
        for (const auto& a : c.contacts) {
          Json o;
          o["id"] = a.id;
          o["link"] = a.link >= 0 ? Json(model.links()[a.link].name) : Json(nullptr);
          o["object"] = a.object >= 0 ? Json(service->mirror().objects()[a.object].name) : Json(nullptr);
          o["centroid"] = V(a.contact.centroid_W);
          o["point_in_link"] = V(a.p_L);
          o["normal"] = V(a.n_W);
          o["sigma_m"] = a.contact.sigma_m;
          o["peak_likelihood"] = a.contact.peak_likelihood;
          o["total_likelihood"] = a.contact.total_likelihood;
          o["force"] = a.contact.f_W ? V(*a.contact.f_W) : Json(nullptr);
          contacts.push_back(std::move(o));
        }
        cycle["contacts"] = std::move(contacts);
        Json events = Json::array();
        for (const auto& e : c.events)
          events.push_back({{"kind", e.kind == ContactEvent::Kind::kMade ? "made" : "broken"}, {"id", e.id}});
        cycle["events"] = std::move(events);
        Json surprises = Json::array();
        for (const auto& s : c.surprises)
          surprises.push_back({{"kind", s.kind == SurpriseEvent::Kind::kUnexpected ? "unexpected" : "missing"},
                               {"position", V(s.p_W)}, {"magnitude", s.magnitude}});
        cycle["surprises"] = std::move(surprises);
        text += (cycles++ ? ",\n  " : "\n  ") + cycle.dump();
      }
    }
  } catch (const InputError& e) {
    err << "contactfusion replay: " << e.what() << '\n';
    return 2;
  } catch (const json::exception& e) {
    err << "contactfusion replay: " << name << ":" << line_number << ": " << e.what() << '\n';
    return 2;
  }
  text += cycles ? "\n],\n" : "],\n";
  Json health = Json::array();
  for (const auto& s : service->Health())
    health.push_back({{"source", s.name}, {"active", s.active}, {"batches", s.batches},
                      {"last_stamp_ns", s.last_stamp ? Json(s.last_stamp->ns()) : Json(nullptr)}});
  Json refused_json = Json::object();
  for (const auto& [k, v] : refused) refused_json[k] = v;
  text += "\"health\": " + health.dump() + ",\n\"refused\": " + refused_json.dump() + "}\n";
  if (options.output.empty()) {
    out << text;
  } else {
    std::ofstream f(options.output);
    f << text;
  }
  err << "contactfusion replay: " << line_number << " lines, " << cycles << " cycles\n";
  return 0;
}

}  // namespace contactfusion::predictor
