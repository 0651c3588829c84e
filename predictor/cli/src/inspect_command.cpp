#include "contactfusion/cli/inspect_command.hpp"

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <iostream>
#include <sstream>

#include "contactfusion/common/error.hpp"
#include "contactfusion/generators/hand_model.hpp"
#include "contactfusion/io/joint_assignments.hpp"
#include "contactfusion/io/robot_config_yaml.hpp"
#include "contactfusion/scene/kinematics.hpp"

namespace contactfusion::predictor {
namespace {

using Json = nlohmann::ordered_json;

Json Vec(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }

Json Rows(const Eigen::Matrix3d& R) {
  Json rows = Json::array();
  for (int i = 0; i < 3; ++i) rows.push_back(Json::array({R(i, 0), R(i, 1), R(i, 2)}));
  return rows;
}

Json ShapeJson(const scene::PlacedGeometry& s) {
  Json o;
  o["kind"] = s.geometry.KindName();
  switch (s.geometry.kind) {
    case scene::Geometry::Kind::kBox: o["size"] = Vec(s.geometry.size); break;
    case scene::Geometry::Kind::kCylinder:
      o["radius"] = s.geometry.radius;
      o["length"] = s.geometry.length;
      break;
    case scene::Geometry::Kind::kSphere: o["radius"] = s.geometry.radius; break;
    case scene::Geometry::Kind::kMesh:
      o["uri"] = s.geometry.mesh_uri;
      o["path"] = s.geometry.mesh_path;
      o["scale"] = Vec(s.geometry.scale);
      o["vertices"] = s.geometry.mesh->vertices.size();
      o["triangles"] = s.geometry.mesh->triangles.size();
      break;
  }
  o["origin"] = Vec(s.X_BS.translation());
  return o;
}

}  // namespace

int RunInspect(const InspectOptions& options, std::ostream& out, std::ostream& err) {
  try {
    const scene::Robot robot = LoadRobot(options.robot, options.package_paths, options.allowed_paths);
    const scene::RobotModel& m = robot.model;
    std::vector<std::string> names;
    std::vector<double> values;
    ParseJointAssignments(options.joints, &names, &values);
    Eigen::VectorXd q = Eigen::VectorXd::Zero(m.num_positions());
    if (auto e = scene::SetJointPositions(m, names, values, &q)) throw LoadError("--joints: " + e->detail);
    scene::KinematicsData data(m);
    scene::ForwardKinematics(m, robot.X_WB, q, &data);

    Json doc;
    doc["robot"] = m.name();
    doc["root"] = m.links()[m.root_link()].name;
    doc["positions"] = m.PositionNames();
    Json joints = Json::array();
    for (std::size_t j = 0; j < m.joints().size(); ++j) {
      const scene::Joint& joint = m.joints()[j];
      Json o;
      o["name"] = joint.name;
      o["type"] = scene::JointTypeName(joint.type);
      o["parent"] = m.links()[joint.parent_link].name;
      o["child"] = m.links()[joint.child_link].name;
      o["axis"] = Vec(joint.axis);
      o["limits"] = joint.limited ? Json::array({joint.lower, joint.upper}) : Json(nullptr);
      if (joint.mimic)
        o["mimic"] = {{"joint", m.joints()[joint.mimic->master].name}, {"multiplier", joint.mimic->multiplier},
                      {"offset", joint.mimic->offset}};
      o["value"] = data.joint_value[j];
      joints.push_back(std::move(o));
    }
    doc["joints"] = std::move(joints);
    Json links = Json::array();
    for (std::size_t l = 0; l < m.links().size(); ++l) {
      const scene::Link& link = m.links()[l];
      Json o;
      o["name"] = link.name;
      o["position"] = Vec(data.X_WL[l].translation());
      o["rotation"] = Rows(data.X_WL[l].linear());
      o["mass"] = link.mass;
      Json collisions = Json::array(), visuals = Json::array();
      for (const auto& s : link.collisions) collisions.push_back(ShapeJson(s));
      for (const auto& s : link.visuals) visuals.push_back(ShapeJson(s));
      o["collisions"] = std::move(collisions);
      o["visuals"] = std::move(visuals);
      links.push_back(std::move(o));
    }
    doc["links"] = std::move(links);
    Json meshes = Json::array();
    for (const auto& link : m.links())
      for (const auto* shapes : {&link.collisions, &link.visuals})
        for (const auto& s : *shapes)
          if (s.geometry.kind == scene::Geometry::Kind::kMesh)
            meshes.push_back({{"link", link.name}, {"path", s.geometry.mesh_path},
                              {"vertices", s.geometry.mesh->vertices.size()},
                              {"triangles", s.geometry.mesh->triangles.size()}});
    doc["meshes"] = std::move(meshes);
    Json sensors = Json::object();
    auto pose = [](const Eigen::Isometry3d& X) { return Json{{"position", Vec(X.translation())}, {"rotation", Rows(X.linear())}}; };
    if (robot.force_torque) {
      // The hand as the F/T compensation sees it: its links, mass and centre of mass, and where
      // those come from (URDF inertials are placeholders in many models).
      const generators::HandModel hand(robot, 0.005);
      Json links = Json::array();
      for (int l : hand.links()) links.push_back(m.links()[l].name);
      const Eigen::Isometry3d X_WS = hand.SensorPose(data);
      sensors["force_torque"] = {{"link", m.links()[robot.force_torque->first].name},
                                 {"pose_in_world", pose(X_WS)},
                                 {"wrench", std::string(NameOfEnum(robot.wrench_convention))},
                                 {"hand_links", std::move(links)},
                                 {"hand_mass_kg", hand.total_mass()},
                                 {"hand_com_in_sensor", Vec(hand.CenterOfMassInSensor(data))},
                                 {"hand_mass_from", hand.mass_from_config() ? "robot config (hand_mass, hand_com)" : "URDF inertials"}};
    }
    Json pads = Json::array();
    for (const auto& p : robot.tactile_pads)
      pads.push_back({{"name", p.name}, {"link", m.links()[p.link].name}, {"rows", p.rows}, {"cols", p.cols},
                      {"pitch", p.pitch},
                      {"center", Vec(data.X_WL[p.link] * p.X_LP.translation())},
                      {"pose_in_world", pose(data.X_WL[p.link] * p.X_LP)}});
    sensors["tactile_pads"] = std::move(pads);
    if (robot.depth_camera) {
      const scene::DepthCamera& c = *robot.depth_camera;
      const Eigen::Isometry3d X_WC = c.link < 0 ? c.X_LC : Eigen::Isometry3d(data.X_WL[c.link] * c.X_LC);
      sensors["depth_camera"] = {{"link", c.link < 0 ? "world" : m.links()[c.link].name},
                                 {"pose_in_world", pose(X_WC)},
                                 {"width", c.width}, {"height", c.height},
                                 {"fx", c.fx}, {"fy", c.fy}, {"cx", c.cx}, {"cy", c.cy}};
    }
    doc["sensors"] = std::move(sensors);
    out << doc.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
    return 0;
  } catch (const LoadError& e) {
    err << "contactfusion inspect: " << e.what() << '\n';
    return 2;
  }
}

}  // namespace contactfusion::predictor
