#pragma once
// The built-in robot and objects in a mirror, the arm in its ready pose with the fingertip of
// finger 1 at tip_: the fixture of the attribution and surprise tests.

#include <gtest/gtest.h>

#include "contactfusion/fusion/condenser.hpp"
#include "contactfusion/io/robot_config_yaml.hpp"
#include "contactfusion/io/scene_config_yaml.hpp"
#include "contactfusion/scene/scene_mirror.hpp"

namespace contactfusion::predictor {

class BuiltinMirrorTest : public ::testing::Test {
 protected:
  BuiltinMirrorTest()
      : mirror_(LoadRobot(std::string(CONTACTFUSION_SOURCE_DIR) + "/config/robots/builtin.yaml"),
                LoadObjects(std::string(CONTACTFUSION_SOURCE_DIR) + "/config/scenes/builtin_objects.yaml")) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(mirror_.model().num_positions());
    scene::SetJointPositions(mirror_.model(), {"joint2", "joint4", "joint6"}, {0.75, 1.45, 0.4}, &q);
    mirror_.SetConfiguration(q, Timestamp(1));
    cylinder_ = *mirror_.FindObject("cylinder");
    tip_link_ = *mirror_.model().FindLink("finger1_distal");
    tip_ = mirror_.kinematics().X_WL[tip_link_] * Eigen::Vector3d(0, 0, 0.056);
  }
  // The cylinder's top centre at `top` (r = 4 cm, 18 cm tall), with a 2 cm position σ.
  void PlaceCylinder(const Eigen::Vector3d& top) {
    scene::PoseEstimate e;
    e.X_WO.translation() = top - Eigen::Vector3d(0, 0, 0.18);
    e.covariance.diagonal().head<3>().setConstant(4e-4);
    ASSERT_FALSE(mirror_.SetObjectEstimate(cylinder_, e));
  }
  static fusion::Contact At(const Eigen::Vector3d& p) {
    fusion::Contact c;
    c.centroid_W = p;
    c.total_likelihood = 1.0;
    c.peak_likelihood = 0.8;
    c.voxel_count = 3;
    return c;
  }
  scene::SceneMirror mirror_;
  int cylinder_ = -1, tip_link_ = -1;
  Eigen::Vector3d tip_;
};

}  // namespace contactfusion::predictor
