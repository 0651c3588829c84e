#include "contactfusion/generators/simulator_support_generator.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <random>

#include "contactfusion/io/robot_config_yaml.hpp"
#include "contactfusion/io/scene_config_yaml.hpp"
#include "contactfusion/scene/ray_caster.hpp"

namespace contactfusion::generators {
namespace {

const std::string kSource = CONTACTFUSION_SOURCE_DIR;

// The depth camera's free space: all of it seen through, or none (the hand in front).
struct SeenThroughEverywhere final : fusion::NullRegion {
  bool Contains(const Eigen::Vector3d&) const override { return true; }
  std::uint64_t version() const override { return 0; }
};
struct SeenThroughNowhere final : fusion::NullRegion {
  bool Contains(const Eigen::Vector3d&) const override { return false; }
  std::uint64_t version() const override { return 0; }
};

class SimulatorSupportGeneratorTest : public ::testing::Test {
 protected:
  SimulatorSupportGeneratorTest()
      : mirror_(predictor::LoadRobot(kSource + "/config/robots/builtin.yaml"), predictor::LoadObjects(kSource + "/config/scenes/builtin_objects.yaml")),
        grid_(0.005) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(mirror_.model().num_positions());
    scene::SetJointPositions(mirror_.model(), {"joint2", "joint4", "joint6"}, {0.75, 1.45, 0.4}, &q);
    mirror_.SetConfiguration(q, Timestamp(1));
    cylinder_ = *mirror_.FindObject("cylinder");
    const int tip_link = *mirror_.model().FindLink("finger1_distal");
    tip_ = mirror_.kinematics().X_WL[tip_link] * Eigen::Vector3d(0, 0, 0.056);
  }
  // The cylinder (r = 4 cm, 18 cm tall, base at its origin) just below the fingertip.
  void PlaceCylinder(const Eigen::Vector3d& top_centre, double sigma) {
    scene::PoseEstimate e;
    e.X_WO.translation() = top_centre - Eigen::Vector3d(0, 0, 0.18);
    e.covariance.diagonal().head<3>().setConstant(sigma * sigma);
    e.covariance.diagonal().tail<3>().setConstant(std::pow(2 * M_PI / 180, 2) * (sigma > 0));
    ASSERT_FALSE(mirror_.SetObjectEstimate(cylinder_, e));
  }
  scene::SceneMirror mirror_;
  fusion::VoxelGrid grid_;
  int cylinder_ = -1;
  Eigen::Vector3d tip_;
};

TEST_F(SimulatorSupportGeneratorTest, MeanPoseGivesBinarySupportAtTheNearContact) {
  SimulatorSupportConfig config;
  config.mode = SimulatorSupportConfig::Mode::kMeanPose;
  SimulatorSupportGenerator predictor(&mirror_, config, grid_);
  PlaceCylinder(tip_ - Eigen::Vector3d(0, 0, 0.005), 0.0);
  fusion::HypothesisBatch batch;
  const Eigen::VectorXd still = Eigen::VectorXd::Zero(mirror_.model().num_positions());
  predictor.Predict(Timestamp(2), mirror_.kinematics(), still, &batch);
  ASSERT_FALSE(batch.hypotheses.empty());
  EXPECT_EQ(batch.type, fusion::HypothesisType::kSupport);
  for (const auto& h : batch.hypotheses) {
    EXPECT_DOUBLE_EQ(h.likelihood, 0.5);
    EXPECT_LT((h.p_W - tip_).norm(), 0.06);
  }
  PlaceCylinder(tip_ + Eigen::Vector3d(0.5, 0.5, -0.3), 0.0);  // far away
  predictor.Predict(Timestamp(3), mirror_.kinematics(), still, &batch);
  EXPECT_TRUE(batch.hypotheses.empty());
}

TEST_F(SimulatorSupportGeneratorTest, PredictedMotionReachesAContactAhead) {
  SimulatorSupportConfig config;
  config.mode = SimulatorSupportConfig::Mode::kMeanPose;
  config.horizon = 0.5;
  SimulatorSupportGenerator predictor(&mirror_, config, grid_);
  PlaceCylinder(tip_ - Eigen::Vector3d(0, 0, 0.04), 0.0);  // 4 cm below: no near contact now
  fusion::HypothesisBatch batch;
  Eigen::VectorXd v = Eigen::VectorXd::Zero(mirror_.model().num_positions());
  predictor.Predict(Timestamp(2), mirror_.kinematics(), v, &batch);
  EXPECT_TRUE(batch.hypotheses.empty());
  v[1] = 0.15;  // shoulder pitch: the hand moves down towards the cylinder
  predictor.Predict(Timestamp(3), mirror_.kinematics(), v, &batch);
  EXPECT_FALSE(batch.hypotheses.empty());
}

TEST_F(SimulatorSupportGeneratorTest, SampledSpreadsOverPosesAndIsSeededByStamp) {
  SimulatorSupportGenerator predictor(&mirror_, {}, grid_);
  PlaceCylinder(tip_ - Eigen::Vector3d(0, 0, 0.005), 0.02);
  const Eigen::VectorXd still = Eigen::VectorXd::Zero(mirror_.model().num_positions());
  fusion::HypothesisBatch a, b, c;
  const auto start = std::chrono::steady_clock::now();
  predictor.Predict(Timestamp(2), mirror_.kinematics(), still, &a);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  predictor.Predict(Timestamp(2), mirror_.kinematics(), still, &b);
  predictor.Predict(Timestamp(3), mirror_.kinematics(), still, &c);
  ASSERT_FALSE(a.hypotheses.empty());
  double peak = 0, low = 1;
  for (const auto& h : a.hypotheses) {
    peak = std::max(peak, h.likelihood);
    low = std::min(low, h.likelihood);
  }
  EXPECT_DOUBLE_EQ(peak, 0.5);  // p = weight × fraction / max fraction
  EXPECT_LT(low, 0.5);          // poses disagree: some voxels get fewer samples
  ASSERT_EQ(a.hypotheses.size(), b.hypotheses.size());
  for (std::size_t i = 0; i < a.hypotheses.size(); ++i) EXPECT_EQ(a.hypotheses[i].p_W, b.hypotheses[i].p_W);
  bool differs = a.hypotheses.size() != c.hypotheses.size();
  for (std::size_t i = 0; !differs && i < a.hypotheses.size(); ++i) differs = a.hypotheses[i].likelihood != c.hypotheses[i].likelihood;
  EXPECT_TRUE(differs);
  std::printf("simulation predictor, sampled K = 16: %.2f ms per cycle\n", ms);
}

// Sampled Support is graded by the robot point's distance to the object (λ = 5 mm): with every
// pose sample alike, points in contact get the full weight, points up to 1 cm away less; with
// graded_lambda 0 it is binary like mean_pose.
TEST_F(SimulatorSupportGeneratorTest, SampledSupportIsGradedByDistance) {
  PlaceCylinder(tip_ - Eigen::Vector3d(0, 0, 0.002), 0.0);
  const Eigen::VectorXd still = Eigen::VectorXd::Zero(mirror_.model().num_positions());
  auto range = [&](double lambda) {
    SimulatorSupportConfig config;
    config.graded_lambda = lambda;
    SimulatorSupportGenerator predictor(&mirror_, config, grid_);
    fusion::HypothesisBatch batch;
    predictor.Predict(Timestamp(2), mirror_.kinematics(), still, &batch);
    double low = 1, high = 0;
    for (const auto& h : batch.hypotheses) {
      low = std::min(low, h.likelihood);
      high = std::max(high, h.likelihood);
    }
    EXPECT_FALSE(batch.hypotheses.empty());
    return std::make_pair(low, high);
  };
  const auto graded = range(0.005), binary = range(0.0);
  EXPECT_DOUBLE_EQ(graded.second, 0.5);
  EXPECT_LT(graded.first, 0.5 * 0.5);  // λ²/(λ² + d²) < 1/2 beyond 5 mm
  EXPECT_GE(graded.first, 0.5 * 0.2 - 1e-9);  // d ≤ 1 cm: at least 1/5
  EXPECT_DOUBLE_EQ(binary.first, 0.5);
  EXPECT_DOUBLE_EQ(binary.second, 0.5);
}

// Depth points of the true top face near the hand pull the sampled mode's distribution to the
// truth along what they constrain (the height) and leave the rest to the prior; points of
// something else barely move it; too few points, or a new estimate, fall back to the prior.
// At the σ these limits were set at, 1 cm per depth point; at the default 5 mm the other
// thing's 8 points move the posterior 8 mm along the face (which says nothing of x and y): the
// price of weighing the camera 4× more against the prior's 2 cm.
TEST_F(SimulatorSupportGeneratorTest, SampledDrawsFromThePosteriorGivenDepthPoints) {
  SimulatorSupportConfig config;
  config.depth_sigma = 0.01;
  SimulatorSupportGenerator predictor(&mirror_, config, grid_);
  const Eigen::Vector3d true_top = tip_ - Eigen::Vector3d(0, 0, 0.005);
  const Eigen::Vector3d believed_top = true_top + Eigen::Vector3d(0.01, -0.01, 0.015);
  PlaceCylinder(believed_top, 0.02);
  const scene::PoseEstimate prior = mirror_.Snapshot().objects[cylinder_];
  std::vector<Eigen::Vector3d> seen;
  for (double x = -0.03; x <= 0.03; x += 0.005)
    for (double y = -0.03; y <= 0.03; y += 0.005)
      if (std::hypot(x, y) < 0.035) seen.push_back(true_top + Eigen::Vector3d(x, y, 0));
  for (int i = 0; i < 8; ++i) seen.push_back(true_top + Eigen::Vector3d(0.045, 0.01 * i - 0.04, 0.03));  // another thing
  predictor.Observe(seen);
  const scene::PoseEstimate& post = predictor.SamplingEstimate(cylinder_);
  const Eigen::Vector3d moved = post.X_WO.translation() - prior.X_WO.translation();
  EXPECT_NEAR(post.X_WO.translation().z() + 0.18, true_top.z(), 0.003);
  EXPECT_LT(std::abs(moved.x()), 0.004);  // a flat face says little about x and y
  EXPECT_LT(std::abs(moved.y()), 0.004);
  EXPECT_LT(post.covariance(2, 2), 0.1 * prior.covariance(2, 2));
  // The Support follows: at least one sampled pose now touches the hand (none above 1 cm).
  fusion::HypothesisBatch batch;
  predictor.Predict(Timestamp(2), mirror_.kinematics(), Eigen::VectorXd::Zero(mirror_.model().num_positions()), &batch);
  EXPECT_FALSE(batch.hypotheses.empty());

  // An image with few or none of its points (the hand in front of it) keeps what earlier ones
  // saw, until an image sees through where the points were.
  const Eigen::Matrix4d seen_pose = post.X_WO.matrix();
  const SeenThroughEverywhere seen_through{};
  const SeenThroughNowhere occluded{};
  predictor.Observe(std::vector<Eigen::Vector3d>(seen.begin(), seen.begin() + 5), &occluded);  // too few alone
  const Eigen::Matrix4d partly = predictor.SamplingEstimate(cylinder_).X_WO.matrix();
  EXPECT_NEAR(partly(2, 3) + 0.18, true_top.z(), 0.003);  // still on the seen top, not the prior's
  predictor.Observe({}, &occluded);  // all of it hidden: the same points, the same pose
  EXPECT_EQ(predictor.SamplingEstimate(cylinder_).X_WO.matrix(), partly);
  predictor.Observe({}, &seen_through);
  EXPECT_EQ(predictor.SamplingEstimate(cylinder_).X_WO.matrix(), prior.X_WO.matrix());
  predictor.Observe(seen);
  EXPECT_EQ(predictor.SamplingEstimate(cylinder_).X_WO.matrix(), seen_pose);
  PlaceCylinder(believed_top + Eigen::Vector3d(0, 0, 0.001), 0.02);  // a new estimate: the posterior is stale
  EXPECT_EQ(predictor.SamplingEstimate(cylinder_).X_WO.matrix(), mirror_.Snapshot().objects[cylinder_].X_WO.matrix());
}

// Tracking (each solve from where the last for the same estimate ended) changes where a
// solve starts, not what it solves: a box seen on two faces (its −x side and its top, 60
// points an image, each image its own N(0, 5 mm) noise), its estimate 6.4 cm and 3° off,
// touched from above four times, ends each image within millimetres of where solving from
// the estimate does, no further from the truth and moving no more between images. (The case
// where they differ — solves from the estimate 1–2 cm apart from image to image, seen in the
// surprise experiment on a box seen from one side — no small case here reproduced.)
TEST_F(SimulatorSupportGeneratorTest, ATrackedPosteriorSolvesWhatAnUntrackedOneDoes) {
  const int box = *mirror_.FindObject("box");
  const Eigen::Isometry3d truth = mirror_.Snapshot().objects[box].X_WO;
  scene::PoseEstimate e;
  e.X_WO = truth;
  e.X_WO.translation() += truth.linear() * Eigen::Vector3d(0.04, 0.05, 0);
  e.X_WO.linear() = Eigen::AngleAxisd(3 * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix() * truth.linear();
  e.covariance.diagonal() << 4e-4, 4e-4, 4e-4, std::pow(2 * M_PI / 180, 2), std::pow(2 * M_PI / 180, 2), std::pow(2 * M_PI / 180, 2);
  ASSERT_FALSE(mirror_.SetObjectEstimate(box, e));
  SimulatorSupportConfig config, untracked_config;
  config.hand_eye_sigma = untracked_config.hand_eye_sigma = 0.004;  // the touches' offset is tracked too
  // 1 cm per depth point, as when measured: at the default 5 mm the two end up to 10 mm and
  // 1.6° apart (tracked the nearer to the truth, 5.1 against 5.5 mm in the mean).
  config.depth_sigma = untracked_config.depth_sigma = 0.01;
  untracked_config.track_posterior = false;
  SimulatorSupportGenerator tracked(&mirror_, config, grid_), untracked(&mirror_, untracked_config, grid_);
  std::vector<Eigen::Vector3d> places;  // a fingertip's pad from above: a disc of 3 cm radius
  std::vector<scene::TouchPatch> patches;
  for (const Eigen::Vector3d& c : {Eigen::Vector3d(0.02, 0.03, 0.2), Eigen::Vector3d(-0.02, -0.03, 0.2), Eigen::Vector3d(0.02, -0.04, 0.2),
                                   Eigen::Vector3d(-0.01, 0.02, 0.2)}) {
    places.push_back(truth * c);
    patches.emplace_back();
    for (double x = -0.03; x <= 0.03; x += 0.003)
      for (double y = -0.03; y <= 0.03; y += 0.003)
        if (std::hypot(x, y) <= 0.03) patches.back().points_W.push_back(truth * (c + Eigen::Vector3d(x, y, 0.001)));
  }
  tracked.SetTouches(box, places, 0.01, patches);
  untracked.SetTouches(box, places, 0.01, patches);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.005);
  double worst = 0, worst_angle = 0, moved = 0, moved_u = 0, err_t = 0, err_u = 0;
  std::optional<Eigen::Vector3d> last, last_u;
  for (int i = 0; i < 30; ++i) {
    std::vector<Eigen::Vector3d> points;  // box frame: 8 × 12 × 20 cm, origin at the base centre
    for (int j = 0; j < 30; ++j) points.push_back(Eigen::Vector3d(-0.04, 0.06 * u(rng), 0.1 + 0.1 * u(rng)));
    for (int j = 0; j < 30; ++j) points.push_back(Eigen::Vector3d(0.04 * u(rng), 0.06 * u(rng), 0.2));
    for (Eigen::Vector3d& p : points) p = truth * p + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    tracked.Observe(points);
    untracked.Observe(points);
    const scene::PoseEstimate &a = tracked.SamplingEstimate(box), &b = untracked.SamplingEstimate(box);
    worst = std::max(worst, (a.X_WO.translation() - b.X_WO.translation()).norm());
    worst_angle = std::max(worst_angle, Eigen::AngleAxisd(a.X_WO.linear() * b.X_WO.linear().transpose()).angle());
    if (last) moved += (a.X_WO.translation() - *last).norm(), moved_u += (b.X_WO.translation() - *last_u).norm();
    last = a.X_WO.translation();
    last_u = b.X_WO.translation();
    err_t += (a.X_WO.translation() - truth.translation()).norm();
    err_u += (b.X_WO.translation() - truth.translation()).norm();
  }
  std::printf("30 images: tracked vs from the estimate at most %.2f mm, %.3f deg apart; change between images %.2f vs %.2f mm; "
              "error %.2f vs %.2f mm (means)\n",
              1e3 * worst, worst_angle * 180 / M_PI, 1e3 * moved / 29, 1e3 * moved_u / 29, 1e3 * err_t / 30, 1e3 * err_u / 30);
  EXPECT_LT(worst, 0.005);  // measured 2.9 mm: the solves stop after 15 iterations, from different starts
  EXPECT_LT(worst_angle, 0.5 * M_PI / 180);
  EXPECT_LT(err_t, err_u + 30 * 0.0005) << "tracked, no further from the truth";
  EXPECT_LT(moved, moved_u + 29 * 0.0005) << "nor jumping more from image to image";
}

// A new estimate far off: the bottle of the other objects' scene (r = 3.5 cm, a shoulder and
// a neck) seen by the head camera from where it truly stands, its estimate 5 cm off in eight
// directions. Solved from the estimate's mean alone, the robust solve can end in a wrong
// minimum further off than it began (the other objects' surprise experiment: 5.2 cm off, put
// 7.2 cm off); the posterior of a new estimate is solved from its mean and ±1σ along each
// axis and keeps the lowest posterior cost, so it ends near the truth from every direction.
TEST(SimulatorSupportGeneratorFarOffTest, ANewEstimate5cmOffIsSolvedToTheTruthFromEveryDirection) {
  scene::SceneMirror mirror(predictor::LoadRobot(kSource + "/config/robots/builtin.yaml"),
                            predictor::LoadObjects(kSource + "/config/scenes/other_objects.yaml"));
  Eigen::VectorXd q = Eigen::VectorXd::Zero(mirror.model().num_positions());
  mirror.SetConfiguration(q, Timestamp(1));
  const int bottle = *mirror.FindObject("bottle");
  const Eigen::Isometry3d truth = mirror.Snapshot().objects[bottle].X_WO;
  const Eigen::Vector3d camera = mirror.kinematics().X_WL[*mirror.model().FindLink("head_camera")].translation();
  scene::RayCaster caster;
  caster.AddObject("bottle", mirror.objects()[bottle].shapes, truth);
  std::vector<Eigen::Vector3d> seen;  // a grid of rays at the bottle, 5 mm apart across it
  const Eigen::Vector3d aim = truth * Eigen::Vector3d(0, 0, 0.12);
  const Eigen::Vector3d side = (aim - camera).cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d up = side.cross(aim - camera).normalized();
  for (double a = -0.05; a <= 0.05; a += 0.005)
    for (double b = -0.14; b <= 0.14; b += 0.005) {
      const scene::RayHit hit = caster.Cast(camera, camera + 3 * (aim + a * side + b * up - camera));
      if (hit.hit) seen.push_back(hit.p_W);
    }
  ASSERT_GT(seen.size(), 100u);
  fusion::VoxelGrid grid(0.005);
  SimulatorSupportConfig config;
  SimulatorSupportGenerator predictor(&mirror, config, grid);  // each estimate below a new one
  int single_start_off = 0;
  for (int k = 0; k < 8; ++k) {
    const double azimuth = k * M_PI / 4;
    scene::PoseEstimate e;
    e.X_WO = truth;
    e.X_WO.translation() += 0.05 * Eigen::Vector3d(std::cos(azimuth), std::sin(azimuth), 0);
    e.covariance.diagonal() << 4e-4, 4e-4, 4e-4, std::pow(2 * M_PI / 180, 2), std::pow(2 * M_PI / 180, 2), std::pow(2 * M_PI / 180, 2);
    ASSERT_FALSE(mirror.SetObjectEstimate(bottle, e));
    const auto t0 = std::chrono::steady_clock::now();
    predictor.Observe(seen);  // seven starts
    const auto t1 = std::chrono::steady_clock::now();
    predictor.Observe(seen);  // the next image: tracked, one start
    const auto t2 = std::chrono::steady_clock::now();
    const double error = (predictor.SamplingEstimate(bottle).X_WO.translation() - truth.translation()).norm();
    // The same solve from the mean alone, as the posterior was solved before.
    std::vector<Eigen::Vector3d> points;
    for (std::size_t i = 0; i < seen.size() && static_cast<int>(points.size()) < config.depth_max_points; ++i)
      points.push_back(seen[static_cast<std::size_t>(i * seen.size() / config.depth_max_points)]);
    scene::RefinerConfig single;
    single.robust_scale = config.depth_robust_scale;
    single.multi_start = false;
    single.max_iterations = 15;
    const scene::RefinedPose from_mean = scene::RefinePose(*predictor.Sdf(bottle), e, points, single,
                                                           std::vector<double>(points.size(), config.depth_sigma));
    const double error_from_mean = (from_mean.estimate.X_WO.translation() - truth.translation()).norm();
    std::printf("estimate 5 cm off at %3.0f deg: posterior %.2f cm off (from the mean alone %.2f cm); Observe %.2f ms new, %.2f ms tracked\n",
                azimuth * 180 / M_PI, 100 * error, 100 * error_from_mean, std::chrono::duration<double, std::milli>(t1 - t0).count(),
                std::chrono::duration<double, std::milli>(t2 - t1).count());
    single_start_off += error_from_mean > 0.02;
    EXPECT_LT(error, 0.01) << "azimuth " << azimuth * 180 / M_PI << " deg";
  }
  EXPECT_GT(single_start_off, 0) << "no direction where the mean alone goes wrong: the case tests nothing";
}

// Scene refinement: places touched on the true cylinder's side pull the belief of an estimate
// 5 cm off (σ 2 cm, no depth points) toward the truth, and it becomes more certain.
TEST_F(SimulatorSupportGeneratorTest, TouchesMoveTheBeliefOfAnEstimate5cmOffTowardTheTruth) {
  SimulatorSupportGenerator predictor(&mirror_, {}, grid_);
  const Eigen::Vector3d true_top = tip_ + Eigen::Vector3d(0.1, 0, 0);
  PlaceCylinder(true_top + Eigen::Vector3d(0.05, 0, 0), 0.02);
  const scene::PoseEstimate prior = mirror_.Snapshot().objects[cylinder_];
  std::vector<Eigen::Vector3d> places;
  for (double a : {100.0, 140.0, 180.0, 220.0, 260.0}) {
    const double r = a * M_PI / 180;
    places.push_back(true_top + Eigen::Vector3d(0.04 * std::cos(r), 0.04 * std::sin(r), -0.09));
  }
  auto error = [&](const scene::PoseEstimate& e) {
    return (e.X_WO.translation().head<2>() - (true_top - Eigen::Vector3d(0, 0, 0.18)).head<2>()).norm();
  };
  EXPECT_NEAR(error(predictor.SamplingEstimate(cylinder_)), 0.05, 1e-9);
  predictor.SetTouches(cylinder_, places, 0.01);
  const scene::PoseEstimate& refined = predictor.SamplingEstimate(cylinder_);
  EXPECT_LT(error(refined), 0.02);  // from 5 cm
  EXPECT_LT(refined.covariance(0, 0), prior.covariance(0, 0));
  EXPECT_EQ(mirror_.Snapshot().objects[cylinder_].X_WO.matrix(), prior.X_WO.matrix());  // the mirror keeps perception's
  predictor.SetTouches(cylinder_, {}, 0.01);  // dropped: the prior again
  EXPECT_EQ(predictor.SamplingEstimate(cylinder_).X_WO.matrix(), prior.X_WO.matrix());
}

// The camera seeing through where an object's centre should be, with none of its points
// found, makes it absent where believed; found, it is present; out of view, it stays.
TEST_F(SimulatorSupportGeneratorTest, AnObjectSeenThroughWhereBelievedIsAbsent) {
  const SeenThroughEverywhere seen_through{};
  const SeenThroughNowhere occluded{};
  SimulatorSupportGenerator predictor(&mirror_, {}, grid_);
  scene::SphereModel robot(mirror_.model());
  robot.Update(mirror_.kinematics());
  const Eigen::Vector3d top = tip_ + Eigen::Vector3d(0.3, 0, 0);  // well away from the hand
  PlaceCylinder(top, 0.02);
  EXPECT_FALSE(predictor.Absent(cylinder_));
  predictor.Observe({});
  predictor.ObserveFreeSpace(occluded, robot);
  EXPECT_FALSE(predictor.Absent(cylinder_));  // not in view: unknown, as before
  predictor.ObserveFreeSpace(seen_through, robot);
  EXPECT_TRUE(predictor.Absent(cylinder_));
  EXPECT_TRUE(predictor.AbsentNeverFound(cylinder_));  // no image found it since its estimate
  predictor.ObserveFreeSpace(occluded, robot);
  EXPECT_TRUE(predictor.Absent(cylinder_));  // the hand in front of it now: still absent
  EXPECT_TRUE(predictor.AbsentNeverFound(cylinder_));
  std::vector<Eigen::Vector3d> seen;
  for (double x = -0.03; x <= 0.03; x += 0.005)
    for (double y = -0.03; y <= 0.03; y += 0.005)
      if (std::hypot(x, y) < 0.035) seen.push_back(top + Eigen::Vector3d(x, y, 0));
  predictor.Observe(seen);
  predictor.ObserveFreeSpace(seen_through, robot);
  EXPECT_FALSE(predictor.Absent(cylinder_));  // its points were found
  EXPECT_FALSE(predictor.AbsentNeverFound(cylinder_));
  // Taken away once found: absent where believed, but found since its estimate (its belief
  // is where it was found, not the estimate the camera now sees through).
  predictor.Observe({});
  predictor.ObserveFreeSpace(seen_through, robot);
  EXPECT_TRUE(predictor.Absent(cylinder_));
  EXPECT_FALSE(predictor.AbsentNeverFound(cylinder_));
  // Points by the hand do not find an object: the hand inside the believed volume is seen there.
  PlaceCylinder(tip_ - Eigen::Vector3d(0, 0, 0.005), 0.02);
  predictor.Observe({});
  predictor.ObserveFreeSpace(seen_through, robot);
  ASSERT_TRUE(predictor.Absent(cylinder_));
  EXPECT_TRUE(predictor.AbsentNeverFound(cylinder_));  // a new estimate: not found since it came
  std::vector<Eigen::Vector3d> by_the_hand;
  for (const Eigen::Vector3d& p : seen) by_the_hand.push_back(p - top + tip_ - Eigen::Vector3d(0, 0, 0.005));
  predictor.Observe(by_the_hand);
  predictor.ObserveFreeSpace(seen_through, robot);
  EXPECT_TRUE(predictor.Absent(cylinder_));
}

// Seen through everywhere but within 1 cm of some points (the arm in front of them).
struct SeenThroughBut final : fusion::NullRegion {
  std::vector<Eigen::Vector3d> hidden;
  bool Contains(const Eigen::Vector3d& p) const override {
    for (const Eigen::Vector3d& h : hidden)
      if ((p - h).norm() < 0.01) return false;
    return true;
  }
  std::uint64_t version() const override { return 0; }
};

// An object standing on the table spans the table's top to its height there, wherever the
// estimate puts it: a core point hidden is ruled out by the one above or below it seen
// through, where the object's cross-sections at both heights are the same.
TEST_F(SimulatorSupportGeneratorTest, AnObjectOnItsSupportIsAbsentWithOneCornerOfItsCoreHidden) {
  SimulatorSupportGenerator predictor(&mirror_, {}, grid_);
  scene::SphereModel robot(mirror_.model());
  robot.Update(mirror_.kinematics());
  // The cylinder (r = 4 cm, 18 cm tall, base at its origin): its core's lower corner
  // (−2, +2, 4.5) cm and the one above it (−2, +2, 13.5) cm.
  const Eigen::Vector3d lower(-0.02, 0.02, 0.045), upper(-0.02, 0.02, 0.135);
  int estimates = 0;
  auto observe = [&](const Eigen::Isometry3d& X_WO, std::vector<Eigen::Vector3d> hidden_O) {
    scene::PoseEstimate e;
    e.X_WO = X_WO;
    e.X_WO.translation().x() += 1e-6 * ++estimates;  // a new estimate: what earlier images saw through is forgotten
    e.covariance.diagonal().head<3>().setConstant(0.02 * 0.02);
    e.covariance.diagonal().tail<3>().setConstant(std::pow(2 * M_PI / 180, 2));
    EXPECT_FALSE(mirror_.SetObjectEstimate(cylinder_, e));
    SeenThroughBut seen_through;
    for (const Eigen::Vector3d& p : hidden_O) seen_through.hidden.push_back(X_WO * p);
    predictor.Observe({});
    predictor.ObserveFreeSpace(seen_through, robot);
    return predictor.Absent(cylinder_);
  };
  Eigen::Isometry3d on_table = Eigen::Isometry3d::Identity();
  on_table.translation() = Eigen::Vector3d(0.95, 0.3, 0.75 + 0.015);  // the table's top is 0.75 m; 1.5 cm high
  EXPECT_TRUE(observe(on_table, {lower}));
  EXPECT_TRUE(observe(on_table, {upper}));
  EXPECT_FALSE(observe(on_table, {lower, upper}));  // a column hidden: a present object may stand there
  Eigen::Isometry3d floating = on_table;
  floating.translation().z() += 0.15;  // 15 cm above: beyond 3σ + 1 cm of the table, on no support
  EXPECT_FALSE(observe(floating, {lower}));
  Eigen::Isometry3d off_table = on_table;
  off_table.translation().y() = 0.7;  // beside the table (it spans y ±0.5 m)
  EXPECT_FALSE(observe(off_table, {lower}));
  Eigen::Isometry3d tilted = on_table;
  tilted.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()).toRotationMatrix();  // lying at a slant
  EXPECT_FALSE(observe(tilted, {lower}));
  Eigen::Isometry3d upside_down = on_table;
  upside_down.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  upside_down.translation().z() += 0.18;  // its base up, standing on its top
  EXPECT_TRUE(observe(upside_down, {lower}));
  EXPECT_TRUE(observe(on_table, {Eigen::Vector3d::Zero()}));  // its base's centre is no core point
}

// Where an object's cross-sections differ (the sprayer's head above its body), a core point
// hidden stays unknown however much is seen through above or below it.
TEST_F(SimulatorSupportGeneratorTest, AnObjectWhoseCrossSectionsDifferNeedsItsWholeCoreSeenThrough) {
  SimulatorSupportGenerator predictor(&mirror_, {}, grid_);
  scene::SphereModel robot(mirror_.model());
  robot.Update(mirror_.kinematics());
  const int sprayer = *mirror_.FindObject("sprayer");
  scene::PoseEstimate e;
  e.X_WO.translation() = Eigen::Vector3d(0.62, -0.24, 0.75);
  e.covariance.diagonal().setConstant(1e-4);
  ASSERT_FALSE(mirror_.SetObjectEstimate(sprayer, e));
  const Eigen::AlignedBox3d bounds = scene::Bounds(mirror_.objects()[sprayer].shapes);
  const Eigen::Vector3d c = bounds.center(), h = 0.25 * bounds.sizes();
  SeenThroughBut seen_through;
  seen_through.hidden.push_back(e.X_WO * (c + Eigen::Vector3d(-h.x(), h.y(), -h.z())));
  predictor.Observe({});
  predictor.ObserveFreeSpace(seen_through, robot);
  EXPECT_FALSE(predictor.Absent(sprayer));
  seen_through.hidden.clear();
  predictor.ObserveFreeSpace(seen_through, robot);
  EXPECT_TRUE(predictor.Absent(sprayer));
}

}  // namespace
}  // namespace contactfusion::generators
