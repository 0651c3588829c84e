#include "contactfusion/scene/scene_mirror.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

namespace contactfusion::scene {

std::optional<Refusal> CheckCovariance(const Matrix6d& c) {
  if (!c.allFinite()) return Refusal{RefusalKind::kNotFinite, "covariance has non-finite entries"};
  const double scale = std::max(1e-300, c.cwiseAbs().maxCoeff());
  if ((c - c.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) return Refusal{RefusalKind::kInvalid, "covariance is not symmetric"};
  if (c.diagonal().maxCoeff() > kMaxVariance) {
    std::ostringstream os;
    os << "covariance has a variance of " << c.diagonal().maxCoeff() << ", above " << kMaxVariance << " (σ 100 m or 100 rad)";
    return Refusal{RefusalKind::kInvalid, os.str()};
  }
  Eigen::SelfAdjointEigenSolver<Matrix6d> eig(c);
  const double smallest = eig.eigenvalues().minCoeff();
  if (smallest < -1e-12 * scale) {
    std::ostringstream os;
    os << "covariance is not positive semi-definite (smallest eigenvalue " << smallest << ")";
    return Refusal{RefusalKind::kInvalid, os.str()};
  }
  return std::nullopt;
}

SceneMirror::SceneMirror(Robot robot, std::vector<SceneObject> objects)
    : robot_(std::move(robot)), objects_(std::move(objects)), kinematics_(robot_.model) {
  collision_ = std::make_unique<CollisionWorld>(robot_.model);
  rays_ = std::make_unique<RayCaster>();
  rays_->AddRobot(robot_.model);
  for (const auto& o : objects_) {
    collision_->AddObject(o.name, o.shapes, o.X_WO, o.environment);
    rays_->AddObject(o.name, o.shapes, o.X_WO);
    PoseEstimate e;
    e.X_WO = o.X_WO;
    e.covariance = o.covariance;
    estimates_.push_back(e);
  }
  ForwardKinematics(robot_.model, robot_.X_WB, Eigen::VectorXd::Zero(robot_.model.num_positions()), &kinematics_);
  collision_->SetRobotPoses(kinematics_);
  rays_->SetRobotPoses(kinematics_);
  Publish();
}

std::optional<int> SceneMirror::FindObject(const std::string& name) const {
  for (std::size_t i = 0; i < objects_.size(); ++i)
    if (objects_[i].name == name) return static_cast<int>(i);
  return std::nullopt;
}

std::optional<Refusal> SceneMirror::SetJointPositions(const std::vector<std::string>& names,
                                                          const std::vector<double>& values, Timestamp stamp) {
  q_scratch_ = kinematics_.q;
  if (robot_.joint_map.empty() && robot_.ignore_joints.empty()) {
    if (auto e = scene::SetJointPositions(robot_.model, names, values, &q_scratch_)) return e;
    return SetConfiguration(q_scratch_, stamp);
  }
  // The driver's names: renamed by joint_map, the ignored ones skipped (storage reused).
  if (names.size() != values.size()) return Refusal{RefusalKind::kWrongSize, "names and values differ in length"};
  names_scratch_.clear();
  values_scratch_.clear();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (std::find(robot_.ignore_joints.begin(), robot_.ignore_joints.end(), names[i]) != robot_.ignore_joints.end()) continue;
    const auto it = robot_.joint_map.find(names[i]);
    names_scratch_.push_back(it == robot_.joint_map.end() ? names[i] : it->second);
    values_scratch_.push_back(values[i]);
  }
  if (auto e = scene::SetJointPositions(robot_.model, names_scratch_, values_scratch_, &q_scratch_)) return e;
  return SetConfiguration(q_scratch_, stamp);
}

std::optional<Refusal> SceneMirror::SetConfiguration(const Eigen::VectorXd& q, Timestamp stamp) {
  if (q.size() != robot_.model.num_positions()) return Refusal{RefusalKind::kWrongSize, "configuration has the wrong size"};
  if (!q.allFinite()) return Refusal{RefusalKind::kNotFinite, "configuration is not finite"};
  ForwardKinematics(robot_.model, robot_.X_WB, q, &kinematics_);
  joint_stamp_ = stamp;
  collision_->SetRobotPoses(kinematics_);
  rays_->SetRobotPoses(kinematics_);
  Publish();
  return std::nullopt;
}

std::optional<Refusal> SceneMirror::SetObjectEstimate(int object, const PoseEstimate& estimate) {
  if (object < 0 || object >= static_cast<int>(objects_.size()))
    return Refusal{RefusalKind::kUnknownName, "unknown object index " + std::to_string(object)};
  if (!estimate.X_WO.matrix().allFinite()) return Refusal{RefusalKind::kNotFinite, "object '" + objects_[object].name + "': pose is not finite"};
  const Eigen::Matrix3d R = estimate.X_WO.linear();
  if ((R * R.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 || R.determinant() < 0)
    return Refusal{RefusalKind::kInvalid, "object '" + objects_[object].name + "': rotation is not orthonormal"};
  // Finite is not enough: a position of 1e300 m overflows the products downstream (the
  // refiner's residuals became NaN, found by fuzzing the server's messages).
  if (estimate.X_WO.translation().cwiseAbs().maxCoeff() > kMaxObjectDistance)
    return Refusal{RefusalKind::kInvalid, "object '" + objects_[object].name + "': position beyond " +
                                              std::to_string(static_cast<int>(kMaxObjectDistance)) + " m of the world origin"};
  if (auto why = CheckCovariance(estimate.covariance)) return Refusal{why->kind, "object '" + objects_[object].name + "': " + why->detail};
  estimates_[object] = estimate;
  collision_->SetObjectPose(object, estimate.X_WO);
  rays_->SetObjectPose(object, estimate.X_WO);
  Publish();
  return std::nullopt;
}

std::vector<Eigen::Isometry3d> SceneMirror::SampleObjectPoses(int object, int count, std::uint64_t seed) const {
  std::vector<Eigen::Isometry3d> out;
  SampleObjectPoses(object, count, seed, &out);
  return out;
}

void SceneMirror::SampleObjectPoses(int object, int count, std::uint64_t seed, std::vector<Eigen::Isometry3d>* out) const {
  SamplePoses(estimates_.at(object), count, seed, out);
}

double PositionSigma(const PoseEstimate& e) {
  const Eigen::Matrix3d P = e.covariance.topLeftCorner<3, 3>();
  return std::sqrt(std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(P, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff()));
}

void SamplePoses(const PoseEstimate& e, int count, std::uint64_t seed, std::vector<Eigen::Isometry3d>* out_ptr) {
  std::vector<Eigen::Isometry3d>& out = *out_ptr;
  // δ = V √Λ z: valid for singular (PSD) covariances too.
  Eigen::SelfAdjointEigenSolver<Matrix6d> eig(e.covariance);
  const Eigen::Matrix<double, 6, 1> sd = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  out.clear();
  out.reserve(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) {
    Eigen::Matrix<double, 6, 1> z;
    for (int i = 0; i < 6; ++i) z[i] = normal(rng);
    const Eigen::Matrix<double, 6, 1> d = eig.eigenvectors() * sd.cwiseProduct(z);
    Eigen::Isometry3d X = e.X_WO;
    X.translation() += d.head<3>();
    const Eigen::Vector3d w = d.tail<3>();
    if (w.norm() > 0) X.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() * e.X_WO.linear();
    out.push_back(X);
  }
}

void SceneMirror::Publish() {
  std::lock_guard<std::mutex> lock(mutex_);
  ++published_.version;
  published_.q = kinematics_.q;
  published_.joint_stamp = joint_stamp_;
  published_.X_WL = kinematics_.X_WL;
  published_.objects = estimates_;
}

MirrorSnapshot SceneMirror::Snapshot() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return published_;
}

void SceneMirror::Snapshot(MirrorSnapshot* out) const {
  std::lock_guard<std::mutex> lock(mutex_);
  out->version = published_.version;
  out->q = published_.q;  // same size after the first copy: no allocation
  out->joint_stamp = published_.joint_stamp;
  out->X_WL.assign(published_.X_WL.begin(), published_.X_WL.end());
  out->objects.assign(published_.objects.begin(), published_.objects.end());
}

}  // namespace contactfusion::scene
