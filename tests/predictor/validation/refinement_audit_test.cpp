// The refinement audit on a linear-Gaussian world whose answers are known: a camera and a
// touch each measure a position; the posterior mean given both is the best estimator there is,
// and still leaves a share of the objects worse than the camera alone.
#include "contactfusion/validation/refinement_audit.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cmath>
#include <random>

namespace contactfusion::predictor {
namespace {

// `objects` positions x ~ N(0, prior); a camera y_c = x + N(0, camera), a touch y_t = x + N(0, touch).
// The camera's estimate and the refined one are the posterior means given y_c and given both;
// the refined one is then moved by `scale` times its own move (1: the posterior mean itself).
std::vector<RefinementSample> LinearGaussianWorld(int objects, double prior, double camera, double touch, double scale,
                                                  double claimed_factor = 1.0) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n;
  auto draw = [&](double sigma) { return Eigen::Vector3d(sigma * n(rng), sigma * n(rng), sigma * n(rng)); };
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d p_c = (I / (prior * prior) + I / (camera * camera)).inverse();
  const Eigen::Matrix3d p_r = (p_c.inverse() + I / (touch * touch)).inverse();
  std::vector<RefinementSample> out;
  for (int i = 0; i < objects; ++i) {
    const Eigen::Vector3d x = draw(prior);
    const Eigen::Vector3d y_c = x + draw(camera), y_t = x + draw(touch);
    const Eigen::Vector3d x_c = p_c * y_c / (camera * camera);
    const Eigen::Vector3d x_r = p_r * (y_c / (camera * camera) + y_t / (touch * touch));
    RefinementSample s;
    s.camera_error = x_c - x;
    s.refined_error = x_c + scale * (x_r - x_c) - x;
    s.refined_covariance = claimed_factor * p_r;
    out.push_back(s);
  }
  return out;
}

TEST(RefinementAudit, TheBestEstimatorMovesByScaleOneAndStillLeavesObjectsWorseAsItsCovariancePredicts) {
  // The validation's sizes: a 2 cm prior, the camera good to 2 mm, a touch to 4 mm per axis.
  const std::vector<RefinementSample> s = LinearGaussianWorld(1000, 0.02, 0.002, 0.004, 1.0);
  const RefinementAudit a = AuditRefinement(s, 0.0005, 2000);
  EXPECT_EQ(a.objects, 1000);
  EXPECT_NEAR(a.move_scale, 1.0, 3 * a.move_scale_se) << "±" << a.move_scale_se;
  EXPECT_LT(a.move_scale_se, 0.1);
  EXPECT_NEAR(a.nees_median, 2.37, 0.2) << "a consistent covariance";
  // The best there is leaves about a seventh worse by more than 0.5 mm: "never worse" is not reachable.
  EXPECT_GT(a.worse, 1000 / 10);
  EXPECT_NEAR(a.worse, a.worse_expected, 4 * std::sqrt(a.worse_expected));
  EXPECT_NEAR(a.worse_expected_calibrated, a.worse_expected, 0.1 * a.worse_expected);
}

TEST(RefinementAudit, AnEstimatorThatMovesTooFarIsToldByItsScaleAndByMoreObjectsWorse) {
  const std::vector<RefinementSample> best = LinearGaussianWorld(1000, 0.02, 0.002, 0.004, 1.0);
  const std::vector<RefinementSample> far = LinearGaussianWorld(1000, 0.02, 0.002, 0.004, 2.0);
  const RefinementAudit a = AuditRefinement(best, 0.0005, 2000), b = AuditRefinement(far, 0.0005, 2000);
  EXPECT_NEAR(b.move_scale, 0.5, 3 * b.move_scale_se) << "twice the move: half of it fits";
  EXPECT_GT(b.worse, a.worse + 4 * std::sqrt(a.worse_expected));
  EXPECT_GT(b.worse, b.worse_expected + 4 * std::sqrt(b.worse_expected)) << "the covariance does not explain it";
  const RefinementAudit c = AuditRefinement(LinearGaussianWorld(1000, 0.02, 0.002, 0.004, 0.5), 0.0005, 2000);
  EXPECT_NEAR(c.move_scale, 2.0, 3 * c.move_scale_se) << "half the move: twice it fits";
}

TEST(RefinementAudit, ACovarianceThatClaimsTooMuchIsCalibratedOnTheSameObjects) {
  // The best estimator claiming 4× the variance of its errors: NEES's median a quarter of
  // χ²₃'s; the claimed covariance predicts too many worse, the calibrated one as many as there are.
  const std::vector<RefinementSample> s = LinearGaussianWorld(1000, 0.02, 0.002, 0.004, 1.0, 4.0);
  const RefinementAudit a = AuditRefinement(s, 0.0005, 2000);
  EXPECT_NEAR(a.nees_median, 2.37 / 4, 0.1);
  EXPECT_GT(a.worse_expected, a.worse + 3 * std::sqrt(a.worse_expected));
  EXPECT_NEAR(a.worse, a.worse_expected_calibrated, 4 * std::sqrt(a.worse_expected_calibrated));
}

TEST(RefinementAudit, NoMoveLeavesNothingWorseAndNoScale) {
  std::vector<RefinementSample> s(3);
  for (RefinementSample& x : s) {
    x.camera_error = x.refined_error = Eigen::Vector3d(0.001, 0, 0);
    x.refined_covariance = 1e-6 * Eigen::Matrix3d::Identity();
  }
  const RefinementAudit a = AuditRefinement(s, 0.0005, 2000);
  EXPECT_TRUE(std::isnan(a.move_scale));
  EXPECT_EQ(a.worse, 0);
  EXPECT_DOUBLE_EQ(a.worse_expected, 0.0) << "with a margin, no move can leave an object worse";
  EXPECT_EQ(AuditRefinement({}, 0.0).objects, 0);
}

}  // namespace
}  // namespace contactfusion::predictor
