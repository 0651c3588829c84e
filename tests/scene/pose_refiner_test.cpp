#include "contactfusion/scene/pose_refiner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "contactfusion/scene/mesh_loader.hpp"

namespace contactfusion::scene {
namespace {

// What a fuzzed stream can hand the refiner: a NaN contact is left out (the result is the one
// without it), a prior it cannot solve from keeps the prior, and the distance field answers a
// NaN point with NaN and no gradient (casting NaN to a cell index is undefined: UBSan found it).
TEST(SceneRefinerTest, NonFiniteInputsLeaveAFiniteEstimate) {
  const std::vector<scene::PlacedGeometry> shapes{{scene::Geometry::Box({0.08, 0.12, 0.2}), Eigen::Isometry3d::Identity()}};
  const scene::ObjectSdf sdf(shapes, 0.005, 0.05);
  Eigen::Vector3d gradient(1, 1, 1);
  EXPECT_TRUE(std::isnan(sdf.Distance(Eigen::Vector3d(std::nan(""), 0, 0), &gradient)));
  EXPECT_EQ(gradient, Eigen::Vector3d::Zero());
  scene::PoseEstimate prior;
  prior.X_WO.translation() = Eigen::Vector3d(0.61, 0.25, 0.75);
  prior.covariance.diagonal() << 4e-4, 4e-4, 4e-4, 1e-3, 1e-3, 1e-3;
  const std::vector<Eigen::Vector3d> contacts{{0.66, 0.25, 0.75}, {0.62, 0.19, 0.76}, {0.6, 0.26, 0.86}};
  std::vector<Eigen::Vector3d> with_nan = contacts;
  with_nan.insert(with_nan.begin() + 1, Eigen::Vector3d(std::nan(""), 0.2, 0.7));
  const RefinedPose clean = RefinePose(sdf, prior, contacts), dirty = RefinePose(sdf, prior, with_nan);
  ASSERT_TRUE(dirty.estimate.X_WO.matrix().allFinite());
  EXPECT_TRUE(dirty.estimate.X_WO.isApprox(clean.estimate.X_WO, 1e-12));
  EXPECT_NEAR(dirty.rms_distance, clean.rms_distance, 1e-12);
  scene::PoseEstimate absurd = prior;
  absurd.X_WO.translation().x() = 1e300;
  absurd.covariance(0, 0) = 1e300;
  const RefinedPose r = RefinePose(sdf, absurd, contacts);
  EXPECT_TRUE(r.estimate.X_WO.matrix().allFinite());
  EXPECT_TRUE(r.estimate.covariance.allFinite());
}

// Issue 5: positions perturbed by N(0, 2 cm) per axis (and 2° rotation); 3 contacts with
// N(0, 3 mm) noise whose normals span 3D; position error < 5 mm in ≥ 90 % of 50 trials.
TEST(SceneRefinerTest, ThreeContactsFixTheBoxPosition) {
  const std::string src = CONTACTFUSION_SOURCE_DIR;
  const std::vector<scene::PlacedGeometry> shapes{
      {scene::Geometry::Mesh(scene::LoadMesh(src + "/meshes/box.stl")), Eigen::Isometry3d::Identity()}};
  const scene::ObjectSdf sdf(shapes, 0.005, 0.05);
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
  truth.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  truth.translation() = Eigen::Vector3d(0.62, 0.24, 0.75);
  // Three faces of the 8 × 12 × 20 cm box: +x, −y and the top (normals span 3D, σ_min = 1).
  const std::vector<Eigen::Vector3d> on_box{{0.04, 0.01, 0.12}, {-0.01, -0.06, 0.08}, {0.01, 0.02, 0.2}};
  const double deg = M_PI / 180;
  std::mt19937 rng(50);
  std::normal_distribution<double> position(0.0, 0.02), angle(0.0, 2 * deg), noise(0.0, 0.003);
  int good = 0;
  double worst = 0;
  std::vector<double> errors;
  for (int trial = 0; trial < 50; ++trial) {
    scene::PoseEstimate prior;
    prior.X_WO = truth;
    prior.X_WO.translation() += Eigen::Vector3d(position(rng), position(rng), position(rng));
    const Eigen::Vector3d w(angle(rng), angle(rng), angle(rng));
    prior.X_WO.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() * truth.linear();
    prior.covariance.setZero();
    prior.covariance.diagonal() << 4e-4, 4e-4, 4e-4, std::pow(2 * deg, 2), std::pow(2 * deg, 2), std::pow(2 * deg, 2);
    std::vector<Eigen::Vector3d> contacts;
    for (const auto& p : on_box) contacts.push_back(truth * p + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
    const RefinedPose r = RefinePose(sdf, prior, contacts);
    const double error = (r.estimate.X_WO.translation() - truth.translation()).norm();
    worst = std::max(worst, error);
    good += error < 0.005;
    errors.push_back(error);
    EXPECT_LT(r.estimate.covariance.diagonal().head<3>().maxCoeff(), 4e-4);  // the contacts shrank it
  }
  std::sort(errors.begin(), errors.end());
  const int within_1cm = static_cast<int>(std::count_if(errors.begin(), errors.end(), [](double e) { return e < 0.01; }));
  std::printf("refinement: %d of 50 within 5 mm, %d within 1 cm, median %.1f mm, worst %.1f mm\n", good, within_1cm,
              errors[25] * 1e3, worst * 1e3);
  // Issue 5 asks for < 5 mm in 90 %. Not reachable (the bound below): three contacts each fix
  // one direction, and the rotation, known only to 2°, moves the origin too; a few trials also
  // slide to a wrong local minimum. These guards hold the measured level.
  EXPECT_LT(errors[25], 0.008);
  EXPECT_GE(within_1cm, 40);

  // What any estimator can reach here (Cramér–Rao, linearised at the truth): each contact d =
  // n·(δp + δθ × r) + noise, prior 2 cm / 2°. The origin's error is Gaussian with the
  // translation block of (Σ JᵀJ / σ² + prior information)⁻¹; its chance of < 5 mm bounds the
  // fraction of trials any unbiased estimator gets within 5 mm.
  const std::vector<Eigen::Vector3d> normals{Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()};
  scene::Matrix6d information = scene::Matrix6d::Zero();
  information.diagonal() << 1 / 4e-4, 1 / 4e-4, 1 / 4e-4, 1 / std::pow(2 * deg, 2), 1 / std::pow(2 * deg, 2), 1 / std::pow(2 * deg, 2);
  for (std::size_t i = 0; i < on_box.size(); ++i) {
    const Eigen::Vector3d n = truth.linear() * normals[i], r = truth.linear() * on_box[i];
    Eigen::Matrix<double, 6, 1> J;
    J << n, r.cross(n);
    information += J * J.transpose() / (0.003 * 0.003);
  }
  const Eigen::Matrix3d bound = information.inverse().topLeftCorner<3, 3>();
  const Eigen::Matrix3d L = bound.llt().matrixL();
  std::mt19937 mc(7);
  std::normal_distribution<double> z(0.0, 1.0);
  int reachable = 0;
  const int draws = 20000;
  for (int i = 0; i < draws; ++i) reachable += (L * Eigen::Vector3d(z(mc), z(mc), z(mc))).norm() < 0.005;
  const double best = static_cast<double>(reachable) / draws;
  std::printf("Cramér–Rao: σ of the origin %.1f / %.1f / %.1f mm; at best %.0f %% of trials within 5 mm (issue 5 asks 90 %%)\n",
              std::sqrt(bound(0, 0)) * 1e3, std::sqrt(bound(1, 1)) * 1e3, std::sqrt(bound(2, 2)) * 1e3, 100 * best);
  EXPECT_LT(best, 0.9);  // the target is beyond any estimator with this information
  EXPECT_GE(good, static_cast<int>(0.5 * best * 50));  // and ours is not far from the bound
}

// A fingertip (a 1 cm sphere) touches three faces of a box; each touch is known only as a
// place on the fingertip 50° around from where it really touched (a contact localised 8 mm
// off), so the place lies 3.6 mm outside the face. As points, the places pull the box out by
// that much; as the fingertip's surface around them (TouchPatch: touches somewhere, penetrates
// nowhere) the touches are unbiased.
TEST(SceneRefinerTest, ATouchAsTheRobotsSurfaceAroundItsPlaceIsUnbiasedWhereThePlaceIsNot) {
  const std::vector<scene::PlacedGeometry> shapes{{scene::Geometry::Box({0.08, 0.12, 0.2}), Eigen::Isometry3d::Identity()}};
  const scene::ObjectSdf sdf(shapes, 0.005, 0.05);
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
  truth.translation() = Eigen::Vector3d(0.6, 0.25, 0.75);
  const double r = 0.01, off = 50 * M_PI / 180;
  // Each face: its outward normal and a point on it (object frame).
  const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> faces{
      {{1, 0, 0}, {0.04, 0.01, 0.02}}, {{0, -1, 0}, {-0.01, -0.06, 0.03}}, {{0, 0, 1}, {0.01, 0.02, 0.1}}};
  std::vector<Eigen::Vector3d> places;
  std::vector<TouchPatch> patches;
  for (const auto& [n, on_face] : faces) {
    const Eigen::Vector3d centre = truth * (on_face + r * n);
    const Eigen::Vector3d t = n.unitOrthogonal();
    places.push_back(centre + r * (-std::cos(off) * n + std::sin(off) * t));
    TouchPatch patch;
    for (int i = 0; i < 24; ++i)  // the fingertip's surface: a 15° latitude–longitude grid
      for (int j = 0; j < 12; ++j) {
        const double lon = i * M_PI / 12, lat = -M_PI / 2 + (j + 0.5) * M_PI / 12;
        const Eigen::Vector3d q = centre + r * Eigen::Vector3d(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat));
        if ((q - places.back()).norm() <= 0.03) patch.points_W.push_back(q);
      }
    patches.push_back(patch);
  }
  for (const Eigen::Vector3d& place : places) EXPECT_NEAR(sdf.Distance(truth.inverse() * place), r * (1 - std::cos(off)), 5e-4);
  scene::PoseEstimate prior;
  prior.X_WO = truth;
  prior.X_WO.translation() += Eigen::Vector3d(0.015, -0.01, 0.012);
  prior.covariance.setZero();
  prior.covariance.diagonal() << 4e-4, 4e-4, 4e-4, 1e-6, 1e-6, 1e-6;  // position free, rotation known
  RefinerConfig config;
  config.contact_sigma = 0.003;
  const double as_points = (RefinePose(sdf, prior, places, config).estimate.X_WO.translation() - truth.translation()).norm();
  const double as_patches = (RefinePose(sdf, prior, {}, config, {}, patches).estimate.X_WO.translation() - truth.translation()).norm();
  std::printf("three touches 8 mm off their contacts: position error as points %.1f mm, as patches %.1f mm\n", as_points * 1e3,
              as_patches * 1e3);
  EXPECT_GT(as_points, 0.005) << "each place pulls its face out by 3.6 mm";
  EXPECT_LT(as_patches, 0.0015) << "the fingertip's surface touches the face where it really did";
}

// A warm start (RefinerConfig::warm_start) from a solve's own result is that result: one
// iteration from it moves nothing — its pose, its rotation (the start is read back as
// Log(R R0ᵀ)) and the touches' offset (nine unknowns) are carried exactly — and a solve from
// the prior that stopped early goes on from where it stopped.
TEST(SceneRefinerTest, AWarmStartGoesOnFromWhereTheLastSolveEnded) {
  const std::vector<scene::PlacedGeometry> shapes{{scene::Geometry::Box({0.08, 0.12, 0.2}), Eigen::Isometry3d::Identity()}};
  const scene::ObjectSdf sdf(shapes, 0.005, 0.05);
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
  truth.translation() = Eigen::Vector3d(0.6, 0.25, 0.75);
  std::vector<Eigen::Vector3d> points;  // the −x face and the top, seen
  for (double y = -0.05; y <= 0.05; y += 0.02)
    for (double z = -0.08; z <= 0.08; z += 0.04) points.push_back(truth * Eigen::Vector3d(-0.04, y, z));
  for (double x = -0.03; x <= 0.03; x += 0.02)
    for (double y = -0.05; y <= 0.05; y += 0.02) points.push_back(truth * Eigen::Vector3d(x, y, 0.1));
  std::vector<TouchPatch> patches(1);  // a touch on the top, felt by a hand 3 mm above it
  for (double x = -0.02; x <= 0.02; x += 0.004)
    for (double y = -0.02; y <= 0.02; y += 0.004) patches[0].points_W.push_back(truth * Eigen::Vector3d(x, y, 0.103));
  scene::PoseEstimate prior;
  prior.X_WO = truth;
  prior.X_WO.translation() += Eigen::Vector3d(0.02, -0.015, 0.01);
  prior.X_WO.linear() = Eigen::AngleAxisd(0.05, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  prior.covariance.diagonal() << 4e-4, 4e-4, 4e-4, 1e-3, 1e-3, 1e-3;
  RefinerConfig config;
  config.contact_sigma = 0.005;
  config.multi_start = false;
  config.touch_offset_sigma = 0.004;
  const RefinedPose full = RefinePose(sdf, prior, points, config, {}, patches);
  ASSERT_LT((full.estimate.X_WO.translation() - truth.translation()).norm(), 0.5 * (prior.X_WO.translation() - truth.translation()).norm());
  ASSERT_GT(full.touch_offset.norm(), 0.001);
  RefinerConfig warm = config;
  warm.warm_start = true;
  warm.start_X_WO = full.estimate.X_WO;
  warm.start_touch_offset = full.touch_offset;
  warm.max_iterations = 1;
  const RefinedPose again = RefinePose(sdf, prior, points, warm, {}, patches);
  EXPECT_LT((again.estimate.X_WO.translation() - full.estimate.X_WO.translation()).norm(), 1e-6);
  EXPECT_LT(Eigen::AngleAxisd(again.estimate.X_WO.linear() * full.estimate.X_WO.linear().transpose()).angle(), 1e-6);
  EXPECT_LT((again.touch_offset - full.touch_offset).norm(), 1e-6);
  RefinerConfig cold = config;  // two iterations, then two more from there
  cold.max_iterations = 2;
  const RefinedPose early = RefinePose(sdf, prior, points, cold, {}, patches);
  ASSERT_GT((early.estimate.X_WO.translation() - full.estimate.X_WO.translation()).norm(), 1e-4) << "not converged yet";
  RefinerConfig on = cold;
  on.warm_start = true;
  on.start_X_WO = early.estimate.X_WO;
  on.start_touch_offset = early.touch_offset;
  cold.max_iterations = 4;
  const RefinedPose four = RefinePose(sdf, prior, points, cold, {}, patches), two_more = RefinePose(sdf, prior, points, on, {}, patches);
  EXPECT_LT((two_more.estimate.X_WO.translation() - four.estimate.X_WO.translation()).norm(), 1e-9);
  EXPECT_LT((two_more.touch_offset - four.touch_offset).norm(), 1e-9);
}

// The hand–eye offset: a camera sees three faces of a box where it is; a hand whose kinematics
// is 6 mm off touches the same faces (each touch the hand's surface there, a disc tangent to
// the face, in the hand's frame). Taken in one frame the touches drag the box toward the hand;
// with their common offset estimated (σ 4 mm per axis) most of the disagreement is the
// offset's: one touch per face at σ 3 mm gives it σ_b² / (σ_b² + σ²) = 64 % of it, and the box,
// seen by the camera, moves far less. As touched, the box is near where the hand finds it.
TEST(SceneRefinerTest, TheHandsOffsetFromTheCameraIsTheRobotsNotTheObjects) {
  const std::vector<scene::PlacedGeometry> shapes{{scene::Geometry::Box({0.08, 0.12, 0.2}), Eigen::Isometry3d::Identity()}};
  const scene::ObjectSdf sdf(shapes, 0.005, 0.05);
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
  truth.translation() = Eigen::Vector3d(0.6, 0.25, 0.75);
  const Eigen::Vector3d hand_error(0.004, -0.003, 0.0035);  // the hand's kinematics, against the camera
  const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> faces{  // outward normal, a point on it (O)
      {{1, 0, 0}, {0.04, 0.01, 0.02}}, {{0, -1, 0}, {-0.01, -0.06, 0.03}}, {{0, 0, 1}, {0.01, 0.02, 0.1}}};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> across(-0.03, 0.03);
  std::normal_distribution<double> depth_noise(0.0, 0.002);
  std::vector<Eigen::Vector3d> seen;
  std::vector<TouchPatch> touches;
  for (const auto& [n, on_face] : faces) {
    const Eigen::Vector3d t = n.unitOrthogonal(), s = n.cross(t);
    for (int i = 0; i < 20; ++i)  // the camera: points on the face, off it by its noise
      seen.push_back(truth * (on_face + across(rng) * t + across(rng) * s + depth_noise(rng) * n));
    TouchPatch patch;
    for (int i = -4; i <= 4; ++i)
      for (int j = -4; j <= 4; ++j) patch.points_W.push_back(truth * (on_face + 0.003 * (i * t + j * s)) + hand_error);
    touches.push_back(patch);
  }
  scene::PoseEstimate prior;
  prior.X_WO = truth;
  prior.X_WO.translation() += Eigen::Vector3d(0.015, -0.01, 0.012);
  prior.covariance.setZero();
  prior.covariance.diagonal() << 4e-4, 4e-4, 4e-4, 1e-6, 1e-6, 1e-6;
  RefinerConfig config;
  config.multi_start = false;
  const std::vector<double> sigmas(seen.size(), 0.01);
  const RefinedPose one_frame = RefinePose(sdf, prior, seen, config, sigmas, touches);
  config.touch_offset_sigma = 0.004;
  const RefinedPose offset = RefinePose(sdf, prior, seen, config, sigmas, touches);
  const double camera_alone = (RefinePose(sdf, prior, seen, config, sigmas).estimate.X_WO.translation() - truth.translation()).norm();
  const double dragged = (one_frame.estimate.X_WO.translation() - truth.translation()).norm();
  const double kept = (offset.estimate.X_WO.translation() - truth.translation()).norm();
  const double as_touched = (offset.as_touched.X_WO.translation() - (truth.translation() + hand_error)).norm();
  std::printf("hand 6.2 mm off: box error camera alone %.1f mm, touches in one frame %.1f mm, with the offset %.1f mm; "
              "as touched %.1f mm from where the hand finds it, offset (%.1f, %.1f, %.1f) mm\n",
              camera_alone * 1e3, dragged * 1e3, kept * 1e3, as_touched * 1e3, offset.touch_offset.x() * 1e3,
              offset.touch_offset.y() * 1e3, offset.touch_offset.z() * 1e3);
  EXPECT_GT(dragged, 0.0015) << "in one frame the touches pull the box toward the hand";
  EXPECT_LT(kept, 0.5 * dragged) << "the offset takes the disagreement";
  EXPECT_NEAR(-offset.touch_offset.dot(hand_error) / hand_error.squaredNorm(), 0.64, 0.15);
  EXPECT_LT(as_touched, (offset.estimate.X_WO.translation() - (truth.translation() + hand_error)).norm());
  // Without touches there is nothing to offset: the estimate is the one-frame one.
  EXPECT_TRUE(RefinePose(sdf, prior, seen, config, sigmas).as_touched.X_WO.isApprox(
      RefinePose(sdf, prior, seen, config, sigmas).estimate.X_WO, 1e-12));
}

// A robot's touches err by different amounts at different configurations: each patch's offset
// B_k z for shared coordinates z ~ N(0, I), B_k = σ [R_k1 … R_k4] — four joint origins, each
// turned by that touch's configuration (random rotations here). Two touches per face of the
// camera-seen box. Where every B_k is alike the basis is the common offset of σ_b = 2σ (the
// same estimate); where they differ, weighing each touch by its own offset finds the box
// better than one common offset of the same size per touch, over 30 draws of z and of the
// camera's noise — by what the model says it should here, about 5 %: the camera gives a face
// σ 2.2 mm (20 points at 1 cm), its two touches 5 mm each (3 mm, offset 4 mm), nearly
// independent (own) or one shared (common) — 1.86 against 1.96 mm.
TEST(SceneRefinerTest, TouchesThatErrByConfigurationAreWeighedByTheirOwnOffsets) {
  const std::vector<scene::PlacedGeometry> shapes{{scene::Geometry::Box({0.08, 0.12, 0.2}), Eigen::Isometry3d::Identity()}};
  const scene::ObjectSdf sdf(shapes, 0.005, 0.05);
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
  truth.translation() = Eigen::Vector3d(0.6, 0.25, 0.75);
  const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> faces{  // outward normal, a point on it (O)
      {{1, 0, 0}, {0.04, 0.01, 0.02}}, {{0, -1, 0}, {-0.01, -0.06, 0.03}}, {{0, 0, 1}, {0.01, 0.02, 0.1}}};
  const double sigma = 0.002;  // per joint origin and axis
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> across(-0.03, 0.03);
  std::normal_distribution<double> depth_noise(0.0, 0.01), n(0.0, 1.0);  // as the σ the refiner is given
  const auto rotation = [&] {
    const Eigen::Vector3d w(n(rng), n(rng), n(rng));
    return Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  };
  const auto camera = [&] {
    std::vector<Eigen::Vector3d> seen;
    for (const auto& [normal, on_face] : faces) {
      const Eigen::Vector3d t = normal.unitOrthogonal(), s = normal.cross(t);
      for (int i = 0; i < 20; ++i) seen.push_back(truth * (on_face + across(rng) * t + across(rng) * s + depth_noise(rng) * normal));
    }
    return seen;
  };
  const std::vector<Eigen::Vector3d> seen = camera();
  // Six touches, two per face, each with its configuration's basis.
  std::vector<TouchPatch> touches;
  std::vector<Eigen::Matrix<double, 3, Eigen::Dynamic>> bases;
  for (int k = 0; k < 6; ++k) {
    const auto& [normal, on_face] = faces[k % 3];
    const Eigen::Vector3d t = normal.unitOrthogonal(), s = normal.cross(t);
    TouchPatch patch;
    const Eigen::Vector3d centre = on_face + (k < 3 ? 0.015 : -0.015) * t;
    for (int i = -4; i <= 4; ++i)
      for (int j = -4; j <= 4; ++j) patch.points_W.push_back(truth * (centre + 0.003 * (i * t + j * s)));
    touches.push_back(patch);
    Eigen::Matrix<double, 3, Eigen::Dynamic> B(3, 12);
    for (int j = 0; j < 4; ++j) B.block<3, 3>(0, 3 * j) = sigma * rotation();
    bases.push_back(B);
  }
  scene::PoseEstimate prior;
  prior.X_WO = truth;
  prior.covariance.setZero();
  prior.covariance.diagonal() << 4e-4, 4e-4, 4e-4, 1e-6, 1e-6, 1e-6;
  const std::vector<double> sigmas(seen.size(), 0.01);
  RefinerConfig common;
  common.multi_start = false;
  common.touch_offset_sigma = 2 * sigma;  // the same size per touch: √4 joints · σ
  RefinerConfig basis = common;
  basis.touch_offset_sigma = 0;
  // Every B_k alike: the common offset's estimate, whatever the coordinates' names.
  {
    std::vector<TouchPatch> alike = touches;
    const Eigen::Vector3d error(0.004, -0.003, 0.0035);
    for (TouchPatch& patch : alike) {
      for (Eigen::Vector3d& q : patch.points_W) q -= error;
      patch.offset_basis.resize(3, 12);
      for (int j = 0; j < 4; ++j) patch.offset_basis.block<3, 3>(0, 3 * j) = sigma * Eigen::Matrix3d::Identity();
    }
    const RefinedPose as_basis = RefinePose(sdf, prior, seen, basis, sigmas, alike);
    for (TouchPatch& patch : alike) patch.offset_basis.resize(3, 0);
    const RefinedPose as_common = RefinePose(sdf, prior, seen, common, sigmas, alike);
    EXPECT_LT((as_basis.estimate.X_WO.translation() - as_common.estimate.X_WO.translation()).norm(), 1e-6);
    EXPECT_LT((as_basis.touch_offset - as_common.touch_offset).norm(), 1e-6);
    EXPECT_GT(as_common.touch_offset.dot(error), 0.5 * error.squaredNorm());  // most of it is the offset's
    EXPECT_EQ(as_basis.basis_coordinates.size(), 12);
    EXPECT_TRUE(as_basis.as_touched.X_WO.isApprox(as_common.as_touched.X_WO, 1e-6));
  }
  int better = 0;
  double sum_common = 0, sum_basis = 0;
  for (int trial = 0; trial < 30; ++trial) {
    Eigen::VectorXd z(12);
    for (int i = 0; i < 12; ++i) z[i] = n(rng);
    std::vector<TouchPatch> felt = touches;
    for (std::size_t k = 0; k < felt.size(); ++k) {
      for (Eigen::Vector3d& q : felt[k].points_W) q -= bases[k] * z;  // the kinematics' error: q + B z is true
      felt[k].offset_basis = bases[k];
    }
    scene::PoseEstimate start = prior;
    start.X_WO.translation() += 0.01 * Eigen::Vector3d(n(rng), n(rng), n(rng));
    const std::vector<Eigen::Vector3d> seen = camera();  // the camera's noise drawn anew too
    const double e_basis = (RefinePose(sdf, start, seen, basis, sigmas, felt).estimate.X_WO.translation() - truth.translation()).norm();
    for (TouchPatch& patch : felt) patch.offset_basis.resize(3, 0);
    const double e_common = (RefinePose(sdf, start, seen, common, sigmas, felt).estimate.X_WO.translation() - truth.translation()).norm();
    better += e_basis < e_common;
    sum_common += e_common;
    sum_basis += e_basis;
  }
  std::printf("30 draws: box error with one common offset %.2f mm, with each touch's own %.2f mm (better in %d)\n",
              sum_common / 30 * 1e3, sum_basis / 30 * 1e3, better);
  EXPECT_LT(sum_basis, 0.97 * sum_common);
  EXPECT_GE(better, 18);
}

// The bounded search for a patch's minimum skips points, never the result: on the offset
// test's box and touches, from a prior 2 cm off, every pose and covariance is that of the
// search over every point, to the bit.
TEST(SceneRefinerTest, TheBoundedPatchSearchGivesTheFullSearchsResultExactly) {
  const std::vector<scene::PlacedGeometry> shapes{{scene::Geometry::Box({0.08, 0.12, 0.2}), Eigen::Isometry3d::Identity()}};
  const scene::ObjectSdf sdf(shapes, 0.005, 0.05);
  EXPECT_GT(sdf.lipschitz(), 1.9);  // a distance field: slope 1 along each axis, +1 beyond the grid
  EXPECT_LT(sdf.lipschitz(), 2.8);
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
    truth.linear() = Eigen::AngleAxisd(0.2 * n(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    truth.translation() = Eigen::Vector3d(0.6, 0.25, 0.75);
    std::vector<TouchPatch> touches;
    for (const Eigen::Vector3d& centre : {Eigen::Vector3d(0.05, 0.0, 0.02), Eigen::Vector3d(0.0, -0.07, 0.0), Eigen::Vector3d(0.0, 0.0, 0.11)}) {
      TouchPatch patch;  // a 1 cm fingertip near each face, its surface within 3 cm
      for (int i = 0; i < 24; ++i)
        for (int j = 0; j < 12; ++j) {
          const double lon = i * M_PI / 12, lat = -M_PI / 2 + (j + 0.5) * M_PI / 12;
          patch.points_W.push_back(truth * (centre + 0.01 * Eigen::Vector3d(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat))));
        }
      touches.push_back(patch);
    }
    scene::PoseEstimate prior;
    prior.X_WO = truth;
    prior.X_WO.translation() += 0.02 * Eigen::Vector3d(n(rng), n(rng), n(rng));
    prior.covariance.setZero();
    prior.covariance.diagonal() << 4e-4, 4e-4, 4e-4, 1e-3, 1e-3, 1e-3;
    for (double offset_sigma : {0.0, 0.004}) {
      RefinerConfig config;
      config.touch_offset_sigma = offset_sigma;
      config.robust_scale = 0.01;
      const RefinedPose bounded = RefinePose(sdf, prior, {}, config, {}, touches);
      config.bound_patch_search = false;
      const RefinedPose full = RefinePose(sdf, prior, {}, config, {}, touches);
      EXPECT_EQ(bounded.estimate.X_WO.matrix(), full.estimate.X_WO.matrix()) << "trial " << trial;
      EXPECT_EQ(bounded.estimate.covariance, full.estimate.covariance) << "trial " << trial;
      EXPECT_EQ(bounded.touch_offset, full.touch_offset) << "trial " << trial;
      EXPECT_EQ(bounded.iterations, full.iterations);
    }
  }
}

}  // namespace
}  // namespace contactfusion::scene
