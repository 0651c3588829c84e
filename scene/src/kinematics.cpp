#include "contactfusion/scene/kinematics.hpp"

#include <sstream>

#include <cmath>

namespace contactfusion::scene {
namespace {

// Pose of the child frame in the joint frame for joint value v.
Eigen::Isometry3d Motion(const Joint& j, double v) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (j.type == JointType::kRevolute || j.type == JointType::kContinuous) {
    X.linear() = Eigen::AngleAxisd(v, j.axis).toRotationMatrix();
  } else if (j.type == JointType::kPrismatic) {
    X.translation() = v * j.axis;
  }
  return X;
}

}  // namespace

KinematicsData::KinematicsData(const RobotModel& model)
    : q(Eigen::VectorXd::Zero(model.num_positions())),
      joint_value(model.joints().size(), 0.0),
      X_WL(model.links().size(), Eigen::Isometry3d::Identity()) {}

std::optional<Refusal> SetJointPositions(const RobotModel& model, const std::vector<std::string>& names,
                                                 const std::vector<double>& values, Eigen::VectorXd* q) {
  if (names.size() != values.size()) return Refusal{RefusalKind::kWrongSize, "names and values differ in length"};
  // Validate everything first, so a refused state leaves q unchanged; then write.
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::optional<int> j = model.FindJoint(names[i]);
    if (!j) return Refusal{RefusalKind::kUnknownName, "unknown joint '" + names[i] + "'"};
    if (model.joints()[*j].q_index < 0)
      return Refusal{RefusalKind::kInvalid, "joint '" + names[i] + "' is fixed or mimics another joint: it has no position"};
    if (!std::isfinite(values[i])) return Refusal{RefusalKind::kNotFinite, "joint '" + names[i] + "': value is not finite"};
    const Joint& joint = model.joints()[*j];
    if (joint.limited && (values[i] < joint.lower - kJointLimitTolerance || values[i] > joint.upper + kJointLimitTolerance)) {
      std::ostringstream os;
      os << "joint '" << names[i] << "': " << values[i] << " is beyond its limits [" << joint.lower << ", " << joint.upper << "]";
      return Refusal{RefusalKind::kOutOfRange, os.str()};
    }
  }
  for (std::size_t i = 0; i < names.size(); ++i) (*q)[model.joints()[*model.FindJoint(names[i])].q_index] = values[i];
  return std::nullopt;
}

void ForwardKinematics(const RobotModel& model, const Eigen::Isometry3d& X_WB, const Eigen::VectorXd& q,
                       KinematicsData* data) {
  data->q = q;
  data->X_WB = X_WB;
  const auto& joints = model.joints();
  data->X_WL[model.root_link()] = X_WB;
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const Joint& joint = joints[j];
    double v = 0.0;
    if (joint.q_index >= 0) {
      v = q[joint.q_index];
    } else if (joint.mimic) {
      v = joint.mimic->multiplier * q[joints[joint.mimic->master].q_index] + joint.mimic->offset;
    }
    data->joint_value[j] = v;
    data->X_WL[joint.child_link] = data->X_WL[joint.parent_link] * joint.X_PJ * Motion(joint, v);
  }
}

Eigen::Matrix<double, 6, Eigen::Dynamic> PointJacobian(const RobotModel& model, const KinematicsData& data, int link,
                                                       const Eigen::Vector3d& p_LP) {
  Eigen::Matrix<double, 6, Eigen::Dynamic> J = Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, model.num_positions());
  const Eigen::Vector3d p_WP = data.X_WL[link] * p_LP;
  const auto& joints = model.joints();
  for (int l = link; model.links()[l].parent_joint >= 0; l = joints[model.links()[l].parent_joint].parent_link) {
    const int j = model.links()[l].parent_joint;
    const Joint& joint = joints[j];
    if (joint.type == JointType::kFixed) continue;
    int column = joint.q_index;
    double scale = 1.0;
    if (joint.mimic) {
      column = joints[joint.mimic->master].q_index;
      scale = joint.mimic->multiplier;
    }
    // The joint axis in the world: the child frame's rotation applies to the axis in J.
    const Eigen::Isometry3d& X_WC = data.X_WL[joint.child_link];
    const Eigen::Vector3d axis_W = X_WC.linear() * joint.axis;
    if (joint.type == JointType::kPrismatic) {
      J.block<3, 1>(0, column) += scale * axis_W;
    } else {
      J.block<3, 1>(0, column) += scale * axis_W.cross(p_WP - X_WC.translation());
      J.block<3, 1>(3, column) += scale * axis_W;
    }
  }
  return J;
}

namespace {
// Calls f(joint, parent link's world rotation) for each joint on the path from the root to
// `link` (none for the world, −1): the joints whose origin's translation moves the link.
template <class F>
void ForEachJointToLink(const RobotModel& model, const KinematicsData& data, int link, F f) {
  if (link < 0) return;
  const auto& joints = model.joints();
  for (int l = link; model.links()[l].parent_joint >= 0; l = joints[model.links()[l].parent_joint].parent_link) {
    const int j = model.links()[l].parent_joint;
    f(j, data.X_WL[joints[j].parent_link].linear());
  }
}
}  // namespace

Eigen::Matrix<double, 3, Eigen::Dynamic> JointOriginJacobian(const RobotModel& model, const KinematicsData& data, int link) {
  Eigen::Matrix<double, 3, Eigen::Dynamic> J =
      Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, 3 * static_cast<int>(model.joints().size()));
  ForEachJointToLink(model, data, link, [&](int j, const Eigen::Matrix3d& R) { J.block<3, 3>(0, 3 * j) = R; });
  return J;
}

Eigen::Vector3d JointOriginDisplacement(const RobotModel& model, const KinematicsData& data, int link, const Eigen::VectorXd& t) {
  Eigen::Vector3d d = Eigen::Vector3d::Zero();
  ForEachJointToLink(model, data, link, [&](int j, const Eigen::Matrix3d& R) { d += R * t.segment<3>(3 * j); });
  return d;
}

void ClampToLimits(const RobotModel& model, Eigen::VectorXd* q) {
  for (int i = 0; i < model.num_positions(); ++i) {
    const Joint& j = model.joints()[model.position_joints()[i]];
    if (j.limited) (*q)[i] = std::min(std::max((*q)[i], j.lower), j.upper);
  }
}

}  // namespace contactfusion::scene
