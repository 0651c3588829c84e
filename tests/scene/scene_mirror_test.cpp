#include "contactfusion/scene/scene_mirror.hpp"

#include <gtest/gtest.h>

#include "contactfusion/common/error.hpp"
#include "test_utils.hpp"

#include <limits>

#include "contactfusion/io/robot_config_yaml.hpp"
#include "contactfusion/io/scene_config_yaml.hpp"

namespace contactfusion::scene {
namespace {

const std::string kSource = CONTACTFUSION_SOURCE_DIR;

SceneMirror MakeMirror() {
  return SceneMirror(predictor::LoadRobot(kSource + "/config/robots/builtin.yaml"),
                     predictor::LoadObjects(kSource + "/config/scenes/builtin_objects.yaml"));
}

TEST(SceneMirrorTest, JointUpdatesMoveFclAndBulletTogether) {
  SceneMirror mirror = MakeMirror();
  const auto v0 = mirror.Snapshot().version;
  ASSERT_FALSE(mirror.SetJointPositions({"joint2", "joint4"}, {1.0, 1.2}, Timestamp(5)));
  const MirrorSnapshot s = mirror.Snapshot();
  EXPECT_EQ(s.version, v0 + 1);
  EXPECT_EQ(s.joint_stamp, Timestamp(5));
  const int palm = *mirror.model().FindLink("palm");
  const Eigen::Vector3d p = s.X_WL[palm].translation();
  // A ray from above onto the palm hits it in Bullet; FCL says the point above is near it.
  const RayHit hit = mirror.rays().Cast(p + Eigen::Vector3d(0, 0, 0.5), p);
  ASSERT_TRUE(hit.hit);
  EXPECT_EQ(hit.body.kind, BodyRef::Kind::kLink);
  // The Bullet hit lies on the FCL robot surface (both moved by the same update).
  EXPECT_LT(mirror.collision().DistanceToRobot(hit.p_W - 1e-4 * hit.n_W), 1e-6);
  EXPECT_NEAR(mirror.collision().DistanceToRobot(hit.p_W + 0.01 * hit.n_W), 0.01, 1e-3);
}

TEST(SceneMirrorTest, RefusesBadJointStatesAndChangesNothing) {
  SceneMirror mirror = MakeMirror();
  const auto before = mirror.Snapshot();
  auto e = mirror.SetJointPositions({"elbow"}, {1.0}, Timestamp(1));
  ASSERT_TRUE(e);
  EXPECT_EQ(e->detail, "unknown joint 'elbow'");
  e = mirror.SetJointPositions({"joint1"}, {std::numeric_limits<double>::quiet_NaN()}, Timestamp(1));
  ASSERT_TRUE(e);
  EXPECT_EQ(mirror.Snapshot().version, before.version);
  EXPECT_EQ(mirror.Snapshot().q, before.q);
}

TEST(SceneMirrorTest, ObjectEstimatesAreCheckedAndSampled) {
  SceneMirror mirror = MakeMirror();
  const int box = *mirror.FindObject("box");
  PoseEstimate e = mirror.Snapshot().objects[box];
  e.covariance.setZero();
  e.covariance.diagonal() << 4e-4, 4e-4, 4e-4, 1.2e-3, 1.2e-3, 1.2e-3;  // 2 cm, 2°
  e.stamp = Timestamp(7);
  ASSERT_FALSE(mirror.SetObjectEstimate(box, e));
  // Seeded sampling: same seed, same poses; statistics match the covariance.
  const auto a = mirror.SampleObjectPoses(box, 4000, 11);
  const auto b = mirror.SampleObjectPoses(box, 4000, 11);
  ASSERT_EQ(a.size(), 4000u);
  EXPECT_TRUE(a[17].isApprox(b[17]));
  Eigen::Vector3d mean = Eigen::Vector3d::Zero(), sq = Eigen::Vector3d::Zero();
  for (const auto& X : a) {
    const Eigen::Vector3d d = X.translation() - e.X_WO.translation();
    mean += d;
    sq += d.cwiseProduct(d);
  }
  mean /= 4000;
  sq /= 4000;
  // 4,000 samples: the sample sd is within ~3 % of 2 cm (3σ of its sampling error ≈ 3.4 %).
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(mean[i], 0.0, 0.0015);
    EXPECT_NEAR(std::sqrt(sq[i]), 0.02, 0.0007);
  }
  // Not symmetric, not PSD, not finite: refused, the estimate is kept.
  PoseEstimate bad = e;
  bad.covariance(0, 1) = 1e-4;
  EXPECT_NE(mirror.SetObjectEstimate(box, bad)->detail.find("not symmetric"), std::string::npos);
  bad = e;
  bad.covariance(2, 2) = -1e-3;
  EXPECT_NE(mirror.SetObjectEstimate(box, bad)->detail.find("not positive semi-definite"), std::string::npos);
  bad = e;
  bad.covariance(3, 3) = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(mirror.SetObjectEstimate(box, bad));
  // Finite but absurd (fuzzing the server's messages: a position of 1e300 m made the
  // refiner's residuals NaN): refused where it enters, naming the bound.
  bad = e;
  bad.X_WO.translation().x() = 1e300;
  EXPECT_NE(mirror.SetObjectEstimate(box, bad)->detail.find("beyond 10000 m"), std::string::npos);
  bad = e;
  bad.covariance(0, 0) = 1e300;
  EXPECT_NE(mirror.SetObjectEstimate(box, bad)->detail.find("above 10000"), std::string::npos);
  EXPECT_TRUE(mirror.SetObjectEstimate(99, e));
  EXPECT_EQ(mirror.Snapshot().objects[box].stamp, Timestamp(7));
}

TEST(SceneMirrorTest, MovingAnObjectMovesItInBothWorlds) {
  SceneMirror mirror = MakeMirror();
  const int cyl = *mirror.FindObject("cylinder");
  PoseEstimate e = mirror.Snapshot().objects[cyl];
  e.X_WO.translation() += Eigen::Vector3d(0.1, 0, 0);
  ASSERT_FALSE(mirror.SetObjectEstimate(cyl, e));
  const RayHit hit = mirror.rays().Cast({1.2, 0, 0.85}, {0.4, 0, 0.85});
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.p_W.x(), 0.82, 1e-3);
  EXPECT_NEAR(mirror.collision().DistanceToObject({0.9, 0, 0.85}, cyl), 0.08, 1e-3);
}

// An object's pose uncertainty given in the scene YAML is the mirror's starting covariance.
TEST(SceneMirrorTest, ObjectPoseSigmaFromTheSceneFile) {
  const std::string yaml = test::WriteTempFile(
      "objects.yaml", "objects:\n  - {name: can, cylinder: [0.03, 0.1], pose: {xyz: [0.6, 0, 0.8], rpy: [0, 0, 0]},"
                      " position_sigma: 0.02, rotation_sigma: 0.035}\n");
  SceneMirror mirror(predictor::LoadRobot(kSource + "/config/robots/builtin.yaml"), predictor::LoadObjects(yaml));
  const PoseEstimate e = mirror.Snapshot().objects[0];  // a copy: the snapshot is a temporary
  EXPECT_DOUBLE_EQ(e.covariance(0, 0), 4e-4);
  EXPECT_DOUBLE_EQ(e.covariance(5, 5), 0.035 * 0.035);
  EXPECT_DOUBLE_EQ(e.covariance(0, 1), 0.0);
  const std::string bad = test::WriteTempFile("bad.yaml", "objects:\n  - {name: can, sphere: 0.03, position_sigma: -1}\n");
  EXPECT_THROWS_MESSAGE(predictor::LoadObjects(bad), contactfusion::LoadError, "objects\\[0\\] \\('can'\\)\\.position_sigma: expected a standard deviation from 0 to 100");
  const std::string huge = test::WriteTempFile("huge.yaml", "objects:\n  - {name: can, sphere: 0.03, rotation_sigma: 1e200}\n");
  EXPECT_THROWS_MESSAGE(predictor::LoadObjects(huge), contactfusion::LoadError, "\\.rotation_sigma: expected a standard deviation from 0 to 100");
  const std::string far = test::WriteTempFile("far.yaml", "objects:\n  - {name: can, sphere: 0.03, pose: {xyz: [1e300, 0, 0]}}\n");
  EXPECT_THROWS_MESSAGE(predictor::LoadObjects(far), contactfusion::LoadError, "\\.pose\\.xyz: expected within 10000 m");
}

}  // namespace
}  // namespace contactfusion::scene
