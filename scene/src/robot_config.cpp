#include "contactfusion/scene/robot_config.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "contactfusion/common/error.hpp"
#include "contactfusion/scene/mesh_loader.hpp"
#include "contactfusion/scene/urdf_loader.hpp"

namespace contactfusion::scene {
namespace {

namespace fs = std::filesystem;

std::string Resolve(const std::string& path, const std::string& dir) {
  const fs::path p(path);
  return p.is_absolute() ? p.string() : (fs::path(dir) / p).lexically_normal().string();
}

std::string Text(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

int RequireLink(const RobotModel& m, const std::string& name, const std::string& where) {
  const auto link = m.FindLink(name);
  if (!link) {
    std::string names;
    for (const auto& l : m.links()) names += (names.empty() ? "" : ", ") + l.name;
    CF_THROW_UNLESS(false, where, ": link '", name, "' is not in the robot (links: ", names, ")");
  }
  return *link;
}

}  // namespace

Eigen::Isometry3d PoseConfig::ToIsometry() const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  X.translation() = xyz;
  return X;
}

Eigen::Vector3d TactilePad::TaxelInPad(int row, int col) const {
  return Eigen::Vector3d((col - (cols - 1) / 2.0) * pitch, (row - (rows - 1) / 2.0) * pitch, 0.0);
}

ConfigProblems Validate(const RobotConfig& c) {
  ConfigProblems p;
  if (c.urdfs.empty()) p.push_back({"urdfs", "none", "at least one URDF"});
  if (c.max_mesh_triangles < 1) p.push_back({"max_mesh_triangles", std::to_string(c.max_mesh_triangles), "a whole number >= 1"});
  for (std::size_t i = 0; i < c.urdfs.size(); ++i) {
    const std::string at = "urdfs[" + std::to_string(i) + "]";
    if (c.urdfs[i].file.empty()) p.push_back({at + ".file", "nothing", "a URDF path"});
    if (i == 0 && !c.urdfs[i].attach_to.empty()) p.push_back({at + ".attach_to", c.urdfs[i].attach_to, "nothing for the first (root) URDF"});
    if (i > 0 && c.urdfs[i].attach_to.empty()) p.push_back({at + ".attach_to", "nothing", "the link this URDF is attached to"});
  }
  for (std::size_t i = 0; i < c.tactile_pads.size(); ++i) {
    const auto& t = c.tactile_pads[i];
    const std::string at = "tactile_pads[" + std::to_string(i) + "]";
    if (t.rows < 1) p.push_back({at + ".rows", std::to_string(t.rows), "an integer >= 1"});
    if (t.cols < 1) p.push_back({at + ".cols", std::to_string(t.cols), "an integer >= 1"});
    if (!(t.pitch > 0)) p.push_back({at + ".pitch", Text(t.pitch), "a spacing > 0 m"});
    if (!(t.full_scale > 0)) p.push_back({at + ".full_scale", Text(t.full_scale), "a value > 0 (sensor units)"});
  }
  if (c.depth_camera) {
    const auto& d = *c.depth_camera;
    // Each intrinsic by name, "missing" when left out (a camera never borrows another's values).
    auto need = [&](const char* key, double v, bool ok, const char* what) {
      if (!ok) p.push_back({std::string("depth_camera.") + key, v == 0 || v == -1 ? std::string("missing") : Text(v), what});
    };
    need("width", d.width, d.width >= 1, "the image width in pixels (>= 1)");
    need("height", d.height, d.height >= 1, "the image height in pixels (>= 1)");
    need("fx", d.fx, d.fx > 0, "the focal length in pixels (> 0)");
    need("fy", d.fy, d.fy > 0, "the focal length in pixels (> 0)");
    need("cx", d.cx, d.cx >= 0 && (d.width < 1 || d.cx <= d.width), "the principal point in pixels, within the width");
    need("cy", d.cy, d.cy >= 0 && (d.height < 1 || d.cy <= d.height), "the principal point in pixels, within the height");
    if (!(d.hand_eye_sigma >= 0 && d.hand_eye_sigma < 1))
      p.push_back({"depth_camera.hand_eye_sigma", Text(d.hand_eye_sigma), "a σ in m, >= 0 and < 1"});
  }
  if (!(c.joint_origin_sigma >= 0 && c.joint_origin_sigma < 1))
    p.push_back({"joint_origin_sigma", Text(c.joint_origin_sigma), "a σ in m, >= 0 and < 1"});
  for (std::size_t i = 0; i < c.compliant_joints.size(); ++i)
    if (!(c.compliant_joints[i].stiffness > 0))
      p.push_back({"compliant_joints[" + std::to_string(i) + "].stiffness", Text(c.compliant_joints[i].stiffness), "a stiffness > 0"});
  return p;
}

Robot BuildRobot(const RobotConfig& config, const std::string& config_dir, const std::string& source) {
  const ConfigProblems problems = Validate(config);
  if (!problems.empty()) {
    std::string m = source + ": invalid robot configuration:";
    for (const auto& p : problems) m += "\n  " + p.path + ": got " + p.got + ", expected " + p.expected;
    throw LoadError(m);
  }
  UrdfOptions options;
  for (const auto& p : config.package_paths) options.package_paths.push_back(Resolve(p, config_dir));
  for (const auto& p : config.allowed_paths) options.allowed_paths.push_back(Resolve(p, config_dir));
  options.max_mesh_triangles = config.max_mesh_triangles;
  Robot robot;
  for (std::size_t i = 0; i < config.urdfs.size(); ++i) {
    const UrdfPartConfig& part = config.urdfs[i];
    // A URDF may be named like a mesh: package://NAME/rest through the package paths (how
    // ROS users have e.g. franka_description), file://, or a path relative to the config.
    std::string file;
    try {
      file = part.file.rfind("package://", 0) == 0 || part.file.rfind("file://", 0) == 0
                 ? ResolveMeshUri(part.file, MeshSearch{config_dir, options.package_paths, true, options.allowed_paths})
                 : Resolve(part.file, config_dir);
    } catch (const LoadError& e) {
      throw LoadError(source + ": urdfs[" + std::to_string(i) + "].file: " + std::string(e.what()).replace(0, 4, "URDF"));
    }
    RobotModel model = LoadUrdf(file, options);
    if (i == 0) {
      robot.model = std::move(model);
      continue;
    }
    const std::string joint = part.joint_name.empty()
                                  ? part.attach_to + "_to_" + model.links()[model.root_link()].name
                                  : part.joint_name;
    try {
      robot.model.Attach(model, part.attach_to, part.offset.ToIsometry(), joint);
    } catch (const LoadError& e) {
      throw LoadError(source + ": urdfs[" + std::to_string(i) + "].attach_to: " + e.what());
    }
  }
  robot.X_WB = config.base_pose.ToIsometry();
  const RobotModel& m = robot.model;
  if (config.force_torque) {
    const ForceTorqueConfig& ft = *config.force_torque;
    robot.force_torque = std::make_pair(RequireLink(m, ft.link, source + ": force_torque.link"), ft.pose.ToIsometry());
    robot.wrench_convention = ft.wrench;
    CF_THROW_UNLESS(!ft.hand_com || ft.hand_mass, source, ": force_torque.hand_com: expected hand_mass too");
    CF_THROW_UNLESS(!ft.hand_mass || (*ft.hand_mass >= 0 && std::isfinite(*ft.hand_mass)), source,
                    ": force_torque.hand_mass: expected a mass >= 0 (kg), got ", ft.hand_mass.value_or(0));
    CF_THROW_UNLESS(!ft.hand_com || ft.hand_com->allFinite(), source, ": force_torque.hand_com: expected finite numbers");
    robot.hand_mass = ft.hand_mass;
    robot.hand_com_S = ft.hand_com;
  }
  for (std::size_t i = 0; i < config.tactile_pads.size(); ++i) {
    const auto& t = config.tactile_pads[i];
    TactilePad pad;
    pad.name = t.name.empty() ? "pad" + std::to_string(i) : t.name;
    pad.link = RequireLink(m, t.link, source + ": tactile_pads[" + std::to_string(i) + "].link");
    pad.X_LP = t.pose.ToIsometry();
    pad.rows = t.rows;
    pad.cols = t.cols;
    pad.pitch = t.pitch;
    pad.full_scale = t.full_scale;
    robot.tactile_pads.push_back(pad);
  }
  if (config.depth_camera) {
    const auto& d = *config.depth_camera;
    DepthCamera cam;
    cam.link = d.link.empty() ? -1 : RequireLink(m, d.link, source + ": depth_camera.link");
    cam.X_LC = d.pose.ToIsometry();
    cam.width = d.width;
    cam.height = d.height;
    cam.fx = d.fx;
    cam.fy = d.fy;
    cam.cx = d.cx;
    cam.cy = d.cy;
    cam.hand_eye_sigma = d.hand_eye_sigma;
    robot.depth_camera = cam;
  }
  for (std::size_t i = 0; i < config.compliant_joints.size(); ++i) {
    const auto& c = config.compliant_joints[i];
    const auto j = m.FindJoint(c.joint);
    CF_THROW_UNLESS(j.has_value(), source, ": compliant_joints[", i, "].joint: joint '", c.joint, "' is not in the robot");
    CF_THROW_UNLESS(m.joints()[*j].q_index >= 0, source, ": compliant_joints[", i, "].joint: joint '", c.joint,
                    "' is fixed or a mimic");
    robot.compliant_joints.emplace_back(*j, c.stiffness);
  }
  for (const auto& [from, to] : config.joint_map) {
    const auto j = m.FindJoint(to);
    CF_THROW_UNLESS(j.has_value() && m.joints()[*j].q_index >= 0, source, ": joint_map.", from, ": '", to,
                    "' is not a movable joint of the robot");
  }
  for (std::size_t i = 0; i < config.ignore_joints.size(); ++i)
    CF_THROW_UNLESS(!m.FindJoint(config.ignore_joints[i]), source, ": ignore_joints[", i, "]: '", config.ignore_joints[i],
                    "' is a joint of the robot: it cannot be ignored");
  robot.joint_origin_sigma = config.joint_origin_sigma;
  robot.joint_map = config.joint_map;
  robot.ignore_joints = config.ignore_joints;
  return robot;
}

}  // namespace contactfusion::scene
