#include "contactfusion/io/readings.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

#include <fstream>

#include "contactfusion/common/error.hpp"
#include "contactfusion/common/file_reader.hpp"
#include "contactfusion/io/fuse_config.hpp"
#include "contactfusion/io/json_line.hpp"
#include "contactfusion/scene/png_writer.hpp"

namespace contactfusion::predictor {
namespace {

using nlohmann::json;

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
  const std::optional<std::int64_t> ns = AsInt64(s);
  if (!ns) Fail(where, "stamp_ns", "expected an integer that fits in int64 (nanoseconds)");
  return Timestamp(*ns);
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

json V(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

// An image file named by a reading: beside the readings file or below it, never elsewhere (a
// recording names its images relative to itself; "/etc/shadow" or "../../x" would read any
// file the user may read).
std::filesystem::path ImageFile(const std::filesystem::path& dir, const std::string& name, const std::string& where,
                                const char* key) {
  std::error_code ec;
  const std::filesystem::path folder = std::filesystem::weakly_canonical(std::filesystem::absolute(dir.empty() ? "." : dir), ec);
  const std::filesystem::path file = std::filesystem::weakly_canonical(folder / name, ec);
  if (!IsInsideFolder(file, folder)) Fail(where, key, "'" + name + "' is outside the readings file's folder " + folder.string());
  return file;
}

std::shared_ptr<const generators::DepthImage> ReadDepth(const json& j, Timestamp stamp, const std::string& where,
                                                        const std::filesystem::path& dir) {
  auto image = std::make_shared<generators::DepthImage>();
  image->stamp = stamp;
  // Positive, and no larger than a 4K sensor's each way: a typo must not allocate gigabytes.
  constexpr std::int64_t kMaxSide = 4096;
  const auto side = [&](const char* key) {
    const json& v = Field(j, key, where, "pixels");
    const std::optional<std::int64_t> n = AsInt64(v);
    if (!n) Fail(where, key, "got " + v.dump().substr(0, 40) + ", expected a whole number of pixels");
    if (*n < 1 || *n > kMaxSide) Fail(where, key, "got " + std::to_string(*n) + ", expected 1.." + std::to_string(kMaxSide) + " pixels");
    return static_cast<int>(*n);
  };
  image->width = side("width");
  image->height = side("height");
  image->depth.resize(static_cast<std::size_t>(image->width) * image->height);
  if (j.contains("png")) {  // 16-bit PNG in millimetres, 0 = invalid
    if (!j["png"].is_string()) Fail(where, "png", "expected a file name");
    const std::filesystem::path p = ImageFile(dir, j["png"].get<std::string>(), where, "png");
    int w = 0, h = 0;
    std::vector<std::uint16_t> mm;
    try {
      mm = scene::ReadPngGray16(p.string(), &w, &h);
    } catch (const LoadError& e) {
      Fail(where, "png", e.what());
    }
    if (w != image->width || h != image->height)
      Fail(where, "png", p.string() + " is " + std::to_string(w) + "x" + std::to_string(h) + ", not width x height");
    for (std::size_t i = 0; i < mm.size(); ++i) image->depth[i] = static_cast<float>(mm[i]) * 0.001f;
  } else {
    const json& raw = Field(j, "raw", where, "a float32 file of width x height metres, or png");
    if (!raw.is_string()) Fail(where, "raw", "expected a file name");
    const std::filesystem::path p = ImageFile(dir, raw.get<std::string>(), where, "raw");
    std::ifstream f(p, std::ios::binary);
    if (!f.good()) Fail(where, "raw", "cannot open " + p.string());
    f.read(reinterpret_cast<char*>(image->depth.data()), static_cast<std::streamsize>(image->depth.size() * sizeof(float)));
    if (f.gcount() != static_cast<std::streamsize>(image->depth.size() * sizeof(float)))
      Fail(where, "raw", p.string() + " holds fewer than width x height float32 values");
  }
  return image;
}

}  // namespace

const std::vector<std::string>& Reading::names() const {
  static const std::vector<std::string> kNone;
  return joint_names ? *joint_names : kNone;
}

std::optional<Reading> ParseReading(const std::string& line, const std::string& where, const std::filesystem::path& dir) {
  if (line.find_first_not_of(" \t\r") == std::string::npos) return std::nullopt;
  const json j = ParseJsonLine(line, where);
  try {
    if (!j.is_object() || !j.contains("type") || !j["type"].is_string()) Fail(where, "type", "expected a reading type string");
    const std::string type = j["type"];
    Reading r;
    r.stamp = Stamp(j, where);
    const std::optional<Reading::Kind> kind = ParseEnumName<Reading::Kind>(type);
    if (!kind) Fail(where, "type", "got \"" + type + "\", expected joint_state, wrench, tactile, depth, object_pose, tare, reset, plug, unplug, depth_commit or shared_batch");
    r.kind = *kind;
    if (r.kind == Reading::Kind::kJointState) {
      const json& n = Field(j, "name", where, "an array of joint names");
      if (!n.is_array()) Fail(where, "name", "expected an array of joint names");
      auto names = std::make_shared<std::vector<std::string>>();
      for (const auto& v : n) {
        if (!v.is_string()) Fail(where, "name", "expected strings");
        names->push_back(v);
      }
      r.joint_positions = Numbers(j, "position", where, names->size());
      r.joint_names = std::move(names);
    } else if (r.kind == Reading::Kind::kWrench) {
      r.wrench.stamp = r.stamp;
      r.wrench.force_S = Vec3(j, "force", where);
      r.wrench.torque_S = Vec3(j, "torque", where);
    } else if (r.kind == Reading::Kind::kTactile) {
      r.tactile.stamp = r.stamp;
      const json& pads = Field(j, "pads", where, "an array of pads");
      if (!pads.is_array()) Fail(where, "pads", "expected an array of arrays of numbers");
      for (std::size_t i = 0; i < pads.size(); ++i) {
        json wrapper = {{"p", pads[i]}};
        r.tactile.pads.push_back(Numbers(wrapper, "p", where + ": pads[" + std::to_string(i) + "]", 0));
      }
    } else if (r.kind == Reading::Kind::kDepth) {
      r.depth = ReadDepth(j, r.stamp, where, dir);
      if (auto it = j.find("deferred"); it != j.end()) {
        if (!it->is_boolean()) Fail(where, "deferred", "expected true or false");
        r.deferred = it->get<bool>();
      }
    } else if (r.kind == Reading::Kind::kPlug || r.kind == Reading::Kind::kUnplug) {
      const json& source = Field(j, "source", where, "a source name");
      if (!source.is_string()) Fail(where, "source", "expected a source name");
      r.source = source.get<std::string>();
      if (r.kind == Reading::Kind::kPlug) {
        // As text (YAML or JSON) or an object; kept as text, so a recording writes it back as it came.
        auto it = j.find("settings");
        r.settings_text = it == j.end() ? "{}" : it->is_string() ? it->get<std::string>() : it->dump();
        std::vector<std::string> errors;  // checked here; parsed again on the service's defaults in Deliver
        ParseSourceSettings(r.settings_text, where + ": settings", {}, &errors);
        if (!errors.empty()) throw InputError(errors.front());
      }
    } else if (r.kind == Reading::Kind::kSharedBatch) {
      const json& source = Field(j, "source", where, "a source name");
      if (!source.is_string()) Fail(where, "source", "expected a source name");
      r.source = source.get<std::string>();
      const json& type = Field(j, "batch_type", where, "regular, support or null");
      const auto t = type.is_string() ? fusion::ParseType(type.get<std::string>()) : std::nullopt;
      if (!t) Fail(where, "batch_type", "expected regular, support or null");
      r.batch.type = *t;
      r.batch.stamp = r.stamp;
      const json& hs = Field(j, "hypotheses", where, "an array of [x, y, z, likelihood]");
      if (!hs.is_array()) Fail(where, "hypotheses", "expected an array of [x, y, z, likelihood]");
      for (std::size_t i = 0; i < hs.size(); ++i) {
        json wrapper = {{"h", hs[i]}};
        const auto v = Numbers(wrapper, "h", where + ": hypotheses[" + std::to_string(i) + "]", 4);
        r.batch.hypotheses.push_back({Eigen::Vector3d(v[0], v[1], v[2]), v[3], std::nullopt});
      }
    } else if (r.kind == Reading::Kind::kObjectPose) {
      const json& obj = Field(j, "object", where, "an object name");
      if (!obj.is_string()) Fail(where, "object", "expected a name");
      r.object = obj.get<std::string>();
      scene::PoseEstimate& e = r.object_pose;
      e.stamp = r.stamp;
      e.X_WO.translation() = Vec3(j, "position", where);
      const auto q = Numbers(j, "orientation", where, 4);  // x, y, z, w
      // A unit quaternion within 1 % (a zero one has no rotation to normalise to).
      const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
      if (!(std::abs(norm - 1.0) <= 0.01))
        Fail(where, "orientation", "got a quaternion of norm " + std::to_string(norm) + ", expected a unit quaternion [x, y, z, w]");
      e.X_WO.linear() = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized().toRotationMatrix();
      if (j.contains("covariance")) {
        const auto c = Numbers(j, "covariance", where, 36);
        for (int k = 0; k < 36; ++k) e.covariance(k / 6, k % 6) = c[static_cast<std::size_t>(k)];
      }
    }  // tare and reset carry nothing but their stamp
    return r;
  } catch (const json::exception& e) {
    throw InputError(where + ": " + e.what());
  }
}

std::string FormatReading(const Reading& r, const std::string& depth_file) {
  json j;
  j["type"] = ReadingTypeName(r.kind);
  j["stamp_ns"] = r.stamp.ns();
  switch (r.kind) {
    case Reading::Kind::kJointState:
      j["name"] = r.names();
      j["position"] = r.joint_positions;
      break;
    case Reading::Kind::kWrench:
      j["force"] = V(r.wrench.force_S);
      j["torque"] = V(r.wrench.torque_S);
      break;
    case Reading::Kind::kTactile: j["pads"] = r.tactile.pads; break;
    case Reading::Kind::kDepth:
      j["width"] = r.depth ? r.depth->width : 0;
      j["height"] = r.depth ? r.depth->height : 0;
      j["raw"] = depth_file;
      if (r.deferred) j["deferred"] = true;
      break;
    case Reading::Kind::kObjectPose: {
      j["object"] = r.object;
      j["position"] = V(r.object_pose.X_WO.translation());
      const Eigen::Quaterniond q(r.object_pose.X_WO.linear());
      j["orientation"] = {q.x(), q.y(), q.z(), q.w()};
      std::vector<double> c(36);
      for (int k = 0; k < 36; ++k) c[static_cast<std::size_t>(k)] = r.object_pose.covariance(k / 6, k % 6);
      j["covariance"] = c;
      break;
    }
    case Reading::Kind::kPlug:
      j["source"] = r.source;
      j["settings"] = r.settings_text;
      break;
    case Reading::Kind::kUnplug: j["source"] = r.source; break;
    case Reading::Kind::kSharedBatch: {
      j["source"] = r.source;
      j["batch_type"] = std::string(fusion::TypeName(r.batch.type));
      json hs = json::array();
      for (const fusion::Hypothesis& h : r.batch.hypotheses) hs.push_back({h.p_W.x(), h.p_W.y(), h.p_W.z(), h.likelihood});
      j["hypotheses"] = std::move(hs);
      break;
    }
    case Reading::Kind::kTare:
    case Reading::Kind::kReset:
    case Reading::Kind::kDepthCommit: break;
  }
  // A name that is not UTF-8 (a plug request's source, say) is written with U+FFFD, not
  // thrown: the recorder must never stop the server (the service refuses such names anyway).
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::optional<Refusal> Deliver(const Reading& r, PredictionService* service) {
  switch (r.kind) {
    case Reading::Kind::kJointState: return service->OnJointState(r.stamp, r.names(), r.joint_positions);
    case Reading::Kind::kWrench: return service->OnWrench(r.wrench);
    case Reading::Kind::kTactile: return service->OnTactile(r.tactile);
    case Reading::Kind::kDepth:
      if (!r.depth) return Refusal{RefusalKind::kInvalid, "no image"};
      return r.deferred ? service->DeferDepth(r.depth) : service->OnDepth(*r.depth);
    case Reading::Kind::kDepthCommit: return service->CommitDeferredDepth();
    case Reading::Kind::kSharedBatch: return service->OnSharedBatch(r.source, r.batch);
    case Reading::Kind::kObjectPose: return service->OnObjectPose(r.object, r.object_pose);
    case Reading::Kind::kTare: service->Tare(); return std::nullopt;
    case Reading::Kind::kReset: service->Reset(); return std::nullopt;
    case Reading::Kind::kPlug: {
      // Keys left out keep the settings the service built the source with (its gating, ttl).
      std::vector<std::string> errors;
      const fusion::SourceSettings settings = ParseSourceSettings(
          r.settings_text, "plug " + r.source + ": settings", service->BuiltSettings(r.source).value_or(fusion::SourceSettings{}), &errors);
      if (!errors.empty()) return Refusal{RefusalKind::kInvalid, errors.front()};
      return service->Plug(r.source, settings, r.stamp);
    }
    case Reading::Kind::kUnplug: return service->Unplug(r.source, r.stamp);
  }
  return std::nullopt;
}

}  // namespace contactfusion::predictor
