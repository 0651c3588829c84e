#include "contactfusion/server/message_readings.hpp"

#include <cmath>
#include <cstring>

#include <nlohmann/json.hpp>

#include "contactfusion/common/error.hpp"
#include "contactfusion/dds/entity.hpp"

namespace contactfusion::server {
namespace {

Refusal Refuse(RefusalKind kind, std::string detail) { return Refusal{kind, std::move(detail)}; }
Timestamp StampOf(const dds::msg::Header& h) { return Timestamp(dds::msg::NsFromTime(h.stamp)); }

}  // namespace

std::optional<Refusal> JointStateReader::Read(const dds::msg::JointState& m, Reading* out) {
  const std::uint32_t n = m.name._length;
  if (m.position._length != n)
    return Refuse(RefusalKind::kWrongSize, std::to_string(n) + " names but " + std::to_string(m.position._length) + " positions");
  bool same = names_ && names_->size() == n;
  for (std::uint32_t i = 0; same && i < n; ++i) same = (*names_)[i] == dds::Text(m.name._buffer[i]);
  if (!same) {
    auto names = std::make_shared<std::vector<std::string>>();
    for (std::uint32_t i = 0; i < n; ++i) names->push_back(dds::Text(m.name._buffer[i]));
    names_ = std::move(names);
  }
  out->kind = Reading::Kind::kJointState;
  out->stamp = StampOf(m.header);
  out->joint_names = names_;
  out->joint_positions.assign(m.position._buffer, m.position._buffer + n);
  return std::nullopt;
}

std::optional<Refusal> ReadWrench(const dds::msg::WrenchStamped& m, Reading* out) {
  out->kind = Reading::Kind::kWrench;
  out->stamp = StampOf(m.header);
  out->wrench.stamp = out->stamp;
  const auto& f = m.wrench.force;
  const auto& t = m.wrench.torque;
  out->wrench.force_S = Eigen::Vector3d(f.x, f.y, f.z);
  out->wrench.torque_S = Eigen::Vector3d(t.x, t.y, t.z);
  return std::nullopt;
}

TactileReader::TactileReader(const std::vector<scene::TactilePad>& pads) {
  for (const scene::TactilePad& p : pads) {
    names_.push_back(p.name);
    latest_.emplace_back(static_cast<std::size_t>(p.rows * p.cols), 0.0);
  }
}

std::optional<Refusal> TactileReader::Read(const dds::msg::TactileArray& m, Reading* out) {
  if (names_.empty()) return Refuse(RefusalKind::kNotConfigured, "the robot config has no tactile pads");
  // Checked whole before anything changes, so a refused message changes nothing.
  std::vector<int> index(m.pads._length, -1);
  for (std::uint32_t i = 0; i < m.pads._length; ++i) {
    const std::string name = dds::Text(m.pads._buffer[i].name);
    for (std::size_t k = 0; k < names_.size(); ++k)
      if (names_[k] == name) index[i] = static_cast<int>(k);
    if (index[i] < 0) return Refuse(RefusalKind::kUnknownName, "no tactile pad '" + name + "' in the robot config");
    const std::size_t want = latest_[static_cast<std::size_t>(index[i])].size();
    if (m.pads._buffer[i].values._length != want)
      return Refuse(RefusalKind::kWrongSize, "pad '" + name + "': " + std::to_string(m.pads._buffer[i].values._length) +
                                                 " taxels, expected " + std::to_string(want));
  }
  for (std::uint32_t i = 0; i < m.pads._length; ++i) {
    const auto& v = m.pads._buffer[i].values;
    latest_[static_cast<std::size_t>(index[i])].assign(v._buffer, v._buffer + v._length);
  }
  out->kind = Reading::Kind::kTactile;
  out->stamp = StampOf(m.header);
  out->tactile.stamp = out->stamp;
  out->tactile.pads = latest_;
  return std::nullopt;
}

std::optional<Refusal> ReadDepthImage(const dds::msg::Image& m, const scene::DepthCamera& camera, Reading* out) {
  const std::string encoding = dds::Text(m.encoding);
  const bool mm = encoding == "16UC1" || encoding == "mono16";
  const bool metres = encoding == "32FC1";
  if (!mm && !metres) return Refuse(RefusalKind::kInvalid, "encoding '" + encoding + "' (expected 16UC1 in mm or 32FC1 in m)");
  if (m.is_bigendian) return Refuse(RefusalKind::kInvalid, "big-endian depth images are not supported");
  if (static_cast<int>(m.width) != camera.width || static_cast<int>(m.height) != camera.height)
    return Refuse(RefusalKind::kWrongSize, std::to_string(m.width) + "x" + std::to_string(m.height) + " image, the camera is " +
                                               std::to_string(camera.width) + "x" + std::to_string(camera.height));
  const std::size_t pixel = mm ? 2 : 4;
  const std::size_t row = static_cast<std::size_t>(m.width) * pixel;
  if (m.step < row || static_cast<std::size_t>(m.data._length) < static_cast<std::size_t>(m.step) * m.height)
    return Refuse(RefusalKind::kWrongSize, "step " + std::to_string(m.step) + " and " + std::to_string(m.data._length) +
                                               " bytes do not hold " + std::to_string(m.height) + " rows of " + std::to_string(row) + " bytes");
  auto image = std::make_shared<generators::DepthImage>();
  image->stamp = StampOf(m.header);
  image->width = static_cast<int>(m.width);
  image->height = static_cast<int>(m.height);
  image->depth.resize(static_cast<std::size_t>(m.width) * m.height);
  for (std::uint32_t y = 0; y < m.height; ++y) {
    const std::uint8_t* src = m.data._buffer + static_cast<std::size_t>(y) * m.step;
    float* dst = image->depth.data() + static_cast<std::size_t>(y) * m.width;
    for (std::uint32_t x = 0; x < m.width; ++x) {
      if (mm) {
        std::uint16_t v;
        std::memcpy(&v, src + 2 * x, 2);
        dst[x] = static_cast<float>(v) * 0.001f;
      } else {
        float v;
        std::memcpy(&v, src + 4 * x, 4);
        dst[x] = std::isfinite(v) && v > 0 ? v : 0.0f;
      }
    }
  }
  out->kind = Reading::Kind::kDepth;
  out->stamp = image->stamp;
  out->depth = std::move(image);
  return std::nullopt;
}

std::optional<Refusal> ReadObjectPose(const std::string& object, const dds::msg::Header& header,
                                      const geometry_msgs_msg_dds__PoseWithCovariance_& pose, Reading* out,
                                      std::string* line) {
  const auto& p = pose.pose.position;
  const auto& q = pose.pose.orientation;
  nlohmann::json j;
  j["type"] = "object_pose";
  j["stamp_ns"] = dds::msg::NsFromTime(header.stamp);
  j["object"] = object;
  j["position"] = {p.x, p.y, p.z};
  j["orientation"] = {q.x, q.y, q.z, q.w};
  j["covariance"] = std::vector<double>(pose.covariance, pose.covariance + 36);
  for (double v : {p.x, p.y, p.z, q.x, q.y, q.z, q.w})
    if (!std::isfinite(v)) return Refuse(RefusalKind::kNotFinite, "object '" + object + "': a non-finite pose");
  for (double v : pose.covariance)
    if (!std::isfinite(v)) return Refuse(RefusalKind::kNotFinite, "object '" + object + "': a non-finite covariance");
  try {
    // The codec's parse: the same quaternion-to-rotation conversion as a replay of the recording.
    *line = j.dump();
    std::optional<Reading> r = predictor::ParseReading(*line, "object '" + object + "'", ".");
    *out = std::move(*r);
  } catch (const predictor::InputError& e) {
    return Refuse(RefusalKind::kInvalid, e.what());
  } catch (const nlohmann::json::exception&) {  // found by fuzzing: it escaped and stopped the server
    return Refuse(RefusalKind::kInvalid, "an object pose whose name is not UTF-8");
  }
  return std::nullopt;
}

std::optional<Refusal> ReadSharedBatch(const dds::msg::HypothesisBatch& m, const std::string& prefix,
                                       const Eigen::Isometry3d& X_WP, Reading* out) {
  out->kind = Reading::Kind::kSharedBatch;
  out->stamp = out->batch.stamp = Timestamp(dds::msg::NsFromTime(m.header.stamp));
  out->source = prefix + dds::Text(m.source);
  if (m.type > 2) return Refusal{RefusalKind::kInvalid, "batch type " + std::to_string(m.type) + " (expected 0, 1 or 2)"};
  out->batch.type = static_cast<fusion::HypothesisType>(m.type);
  out->batch.hypotheses.resize(m.hypotheses._length);
  for (std::uint32_t i = 0; i < m.hypotheses._length; ++i) {
    const auto& h = m.hypotheses._buffer[i];
    out->batch.hypotheses[i] = {X_WP * Eigen::Vector3d(h.position.x, h.position.y, h.position.z), h.likelihood, std::nullopt};
  }
  return std::nullopt;
}

}  // namespace contactfusion::server
