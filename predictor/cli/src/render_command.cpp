#include "contactfusion/cli/render_command.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "contactfusion/cli/data_dir.hpp"
#include "contactfusion/common/error.hpp"
#include "contactfusion/common/output_file.hpp"
#include "contactfusion/io/joint_assignments.hpp"
#include "contactfusion/io/robot_config_yaml.hpp"
#include "contactfusion/io/scene_config_yaml.hpp"
#include "contactfusion/scene/kinematics.hpp"
#include "contactfusion/scene/png_writer.hpp"
#include "contactfusion/scene/scene_renderer.hpp"

namespace contactfusion::predictor {

const char* const kReadyPose =
    "joint2=0.75,joint4=1.45,joint6=0.4,joint7=0.6,finger1_spread=0.35,finger1_proximal_joint=0.4,"
    "finger2_proximal_joint=0.4,finger3_proximal_joint=0.4,finger1_distal_joint=0.3,"
    "finger2_distal_joint=0.3,finger3_distal_joint=0.3";

namespace {

std::string Default(const std::string& value, const char* relative) {
  return value.empty() ? DataFile(relative) : value;
}

std::string WithSuffix(const std::string& path, const std::string& suffix, const std::string& ext) {
  const std::filesystem::path p(path);
  return (p.parent_path() / (p.stem().string() + suffix + ext)).string();
}

}  // namespace

int RunRender(const RenderOptions& options, std::ostream& out, std::ostream& err) {
  try {
    CF_THROW_UNLESS(options.width >= 16 && options.height >= 16 && options.width <= 8192 && options.height <= 8192,
                    "--width/--height: expected 16 to 8192 pixels");
    CF_THROW_UNLESS(options.fov_deg > 1 && options.fov_deg < 179, "--fov: got ", options.fov_deg,
                    ", expected a vertical field of view between 1 and 179 degrees");  // 0, 180 or NaN drew nothing
    CF_THROW_UNLESS(options.eye.empty() || options.eye.size() == 3, "--eye: expected x,y,z");
    CF_THROW_UNLESS(options.target.empty() || options.target.size() == 3, "--target: expected x,y,z");
    for (const std::vector<double>* point : {&options.eye, &options.target})
      for (double v : *point) CF_THROW_UNLESS(std::isfinite(v), "--eye/--target: got ", v, ", expected finite coordinates");
    const bool builtin = options.robot.empty();
    const scene::Robot robot = LoadRobot(Default(options.robot, "config/robots/builtin.yaml"));
    std::vector<scene::SceneObject> objects;
    if (options.objects != "none") objects = LoadObjects(Default(options.objects, "config/scenes/builtin_objects.yaml"));

    std::vector<std::string> names;
    std::vector<double> values;
    ParseJointAssignments(options.joints.empty() && builtin ? std::string(kReadyPose) : options.joints, &names, &values);
    Eigen::VectorXd q = Eigen::VectorXd::Zero(robot.model.num_positions());
    if (auto e = scene::SetJointPositions(robot.model, names, values, &q)) throw LoadError("--joints: " + e->detail);
    scene::KinematicsData data(robot.model);
    scene::ForwardKinematics(robot.model, robot.X_WB, q, &data);

    scene::RayCaster caster;
    caster.AddRobot(robot.model, /*visual=*/true);
    caster.SetRobotPoses(data);
    for (const auto& o : objects) caster.AddObject(o.name, o.shapes, o.X_WO);
    scene::RenderView view;
    view.width = options.width;
    view.height = options.height;
    view.vertical_fov_deg = options.fov_deg;
    if (!options.eye.empty()) view.eye = Eigen::Vector3d(options.eye[0], options.eye[1], options.eye[2]);
    if (!options.target.empty()) view.target = Eigen::Vector3d(options.target[0], options.target[1], options.target[2]);
    const scene::RenderResult image = scene::Render(caster, view);

    const std::string ids_png = WithSuffix(options.output, "_ids", ".png");
    const std::string legend_path = WithSuffix(options.output, "_ids", ".json");
    WriteAtomically(options.output, ".png", [&](const std::string& tmp) {
      scene::WritePngRgb(tmp, image.width, image.height, image.rgb);
    });
    WriteAtomically(ids_png, ".png", [&](const std::string& tmp) {
      scene::WritePngGray16(tmp, image.width, image.height, image.ids);
    });
    std::map<std::uint16_t, std::size_t> pixels;
    for (auto id : image.ids) ++pixels[id];
    nlohmann::ordered_json legend;
    legend["image"] = options.output;
    legend["ids"] = ids_png;
    nlohmann::ordered_json bodies = nlohmann::ordered_json::array();
    for (std::size_t l = 0; l < robot.model.links().size(); ++l) {
      if (robot.model.links()[l].visuals.empty()) continue;
      const auto id = scene::BodyIdValue({scene::BodyRef::Kind::kLink, static_cast<int>(l)});
      bodies.push_back({{"id", id}, {"kind", "link"}, {"name", robot.model.links()[l].name}, {"pixels", pixels[id]}});
    }
    for (std::size_t o = 0; o < objects.size(); ++o) {
      const auto id = scene::BodyIdValue({scene::BodyRef::Kind::kObject, static_cast<int>(o)});
      bodies.push_back({{"id", id}, {"kind", "object"}, {"name", objects[o].name}, {"pixels", pixels[id]}});
    }
    legend["bodies"] = std::move(bodies);
    WriteAtomically(legend_path, ".json", [&](const std::string& tmp) {
      std::ofstream f(tmp);
      f << legend.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
      f.close();
      CF_THROW_UNLESS(f.good(), legend_path, ": cannot write");
    });
    out << "contactfusion render: wrote " << options.output << ", " << ids_png << ", " << legend_path << '\n';
    return 0;
  } catch (const LoadError& e) {
    err << "contactfusion render: " << e.what() << '\n';
    return 2;
  }
}

}  // namespace contactfusion::predictor
