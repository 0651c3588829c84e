#include "contactfusion/cli/render_command.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>

namespace contactfusion::predictor {
namespace {

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::uint32_t U32(const std::string& s, std::size_t at) {
  return (std::uint32_t(std::uint8_t(s[at])) << 24) | (std::uint32_t(std::uint8_t(s[at + 1])) << 16) |
         (std::uint32_t(std::uint8_t(s[at + 2])) << 8) | std::uint32_t(std::uint8_t(s[at + 3]));
}

// The default view shows every link, finger and object of the built-in scene (≥ 200 px each).
TEST(RenderCommandTest, DefaultViewShowsEveryBody) {
  RenderOptions o;
  o.output = ::testing::TempDir() + "scene.png";
  std::ostringstream out, err;
  ASSERT_EQ(RunRender(o, out, err), 0) << err.str();
  const std::string png = Slurp(o.output);
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_EQ(U32(png, 16), 1280u);  // IHDR width, height
  EXPECT_EQ(U32(png, 20), 960u);
  const std::string ids = Slurp(::testing::TempDir() + "scene_ids.png");
  EXPECT_EQ(ids[24], 16);  // 16-bit grey
  std::ifstream legend_file(::testing::TempDir() + "scene_ids.json");
  const auto legend = nlohmann::json::parse(legend_file);
  int links = 0, objects = 0;
  for (const auto& b : legend["bodies"]) {
    EXPECT_GE(b["pixels"].get<int>(), 200) << b["name"];
    (b["kind"] == "link" ? links : objects) += 1;
  }
  EXPECT_EQ(links, 20);   // every link with geometry (the camera link has none)
  EXPECT_EQ(objects, 4);  // table, box, cylinder, sprayer
}

TEST(RenderCommandTest, BadJointsAndSizeExitTwo) {
  RenderOptions o;
  o.output = ::testing::TempDir() + "bad.png";
  o.joints = "wrist=1";
  std::ostringstream out, err;
  EXPECT_EQ(RunRender(o, out, err), 2);
  EXPECT_NE(err.str().find("unknown joint 'wrist'"), std::string::npos) << err.str();
  o.joints.clear();
  o.width = 3;
  EXPECT_EQ(RunRender(o, out, err), 2);
  // A field of view of 0, 180 or NaN drew an empty image and exited 0.
  o.width = 64;
  for (double fov : {0.0, 180.0, std::nan("")}) {
    o.fov_deg = fov;
    err.str("");
    EXPECT_EQ(RunRender(o, out, err), 2) << fov;
    EXPECT_NE(err.str().find("--fov: got"), std::string::npos) << err.str();
  }
  o.fov_deg = 46;
  o.eye = {0, std::nan(""), 1};
  EXPECT_EQ(RunRender(o, out, err), 2);
}

}  // namespace
}  // namespace contactfusion::predictor

#include "contactfusion/io/scene_config_yaml.hpp"
#include "contactfusion/io/robot_config_yaml.hpp"
#include "contactfusion/scene/kinematics.hpp"
#include "contactfusion/scene/scene_renderer.hpp"

namespace contactfusion::predictor {
namespace {

// The built-in depth camera on the head looks at the workspace: every object is in view.
TEST(RenderCommandTest, HeadCameraSeesTheObjects) {
  const std::string src = CONTACTFUSION_SOURCE_DIR;
  const scene::Robot robot = LoadRobot(src + "/config/robots/builtin.yaml");
  const auto objects = LoadObjects(src + "/config/scenes/builtin_objects.yaml");
  ASSERT_TRUE(robot.depth_camera);
  scene::KinematicsData d(robot.model);
  scene::ForwardKinematics(robot.model, robot.X_WB, Eigen::VectorXd::Zero(robot.model.num_positions()), &d);
  const Eigen::Isometry3d X_WC = d.X_WL[robot.depth_camera->link] * robot.depth_camera->X_LC;
  scene::RayCaster caster;
  caster.AddRobot(robot.model, true);
  caster.SetRobotPoses(d);
  for (const auto& o : objects) caster.AddObject(o.name, o.shapes, o.X_WO);
  const scene::RenderView view = scene::CameraView(*robot.depth_camera, X_WC);
  const scene::RenderResult r = scene::Render(caster, view);
  for (int o = 1; o <= 3; ++o) {
    const auto id = scene::BodyIdValue({scene::BodyRef::Kind::kObject, o});
    EXPECT_GT(std::count(r.ids.begin(), r.ids.end(), id), 500) << objects[o].name;
  }
}

}  // namespace
}  // namespace contactfusion::predictor
