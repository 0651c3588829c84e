#include "contactfusion/cli/calibrate_ft_command.hpp"

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>

#include "contactfusion/cli/command_input.hpp"
#include "contactfusion/common/error.hpp"
#include "contactfusion/generators/hand_calibration.hpp"
#include "contactfusion/generators/hand_model.hpp"
#include "contactfusion/io/readings.hpp"
#include "contactfusion/io/robot_config_yaml.hpp"
#include "contactfusion/scene/scene_mirror.hpp"

namespace contactfusion::predictor {
namespace {

std::string Vec(const Eigen::Vector3d& v) {
  std::ostringstream os;
  os << std::setprecision(4) << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return os.str();
}

}  // namespace

int RunCalibrateFt(const CalibrateFtOptions& options, std::istream& stdin_stream, std::ostream& out, std::ostream& err) {
  try {
    CF_THROW_UNLESS(!options.robot.empty(), "--robot: expected the robot config whose F/T sensor was read");
    CF_THROW_UNLESS(options.min_samples >= 1, "--min-samples: expected >= 1, got ", options.min_samples);
    scene::SceneMirror mirror(LoadRobot(options.robot), {});
    CF_THROW_UNLESS(mirror.robot().force_torque.has_value(), options.robot, ": the robot has no force_torque sensor");
    const generators::HandModel hand(mirror.robot(), 0.01);
    const bool flip = mirror.robot().wrench_convention == scene::WrenchConvention::kMeasuredBySensor;
    CommandInput input(options.input, stdin_stream);
    CF_THROW_UNLESS(input.ok(), options.input, ": cannot open the readings");
    const std::string& name = input.name();
    const std::filesystem::path& dir = input.dir();
    // A still pose: joint states within still_tolerance of its first one; its wrenches averaged.
    std::vector<generators::StillPose> poses;
    Eigen::VectorXd q_ref;
    Eigen::Matrix3d R_ref = Eigen::Matrix3d::Identity();
    Eigen::Vector3d f_sum = Eigen::Vector3d::Zero(), t_sum = Eigen::Vector3d::Zero();
    int count = 0;
    auto close = [&]() {
      if (count >= options.min_samples) poses.push_back({R_ref, f_sum / count, t_sum / count});
      f_sum.setZero();
      t_sum.setZero();
      count = 0;
    };
    std::string line;
    std::uint64_t n = 0;
    while (input.NextLine(&line)) {
      const std::string where = name + ":" + std::to_string(++n);
      const std::optional<Reading> r = ParseReading(line, where, dir);
      if (!r) continue;
      if (r->kind == Reading::Kind::kJointState) {
        if (auto e = mirror.SetJointPositions(r->names(), r->joint_positions, r->stamp))
          throw InputError(where + ": joint_state: " + e->detail);
        const Eigen::VectorXd& q = mirror.kinematics().q;
        if (q_ref.size() == 0 || (q - q_ref).cwiseAbs().maxCoeff() > options.still_tolerance) {
          close();
          q_ref = q;
          R_ref = hand.SensorPose(mirror.kinematics()).linear();
        }
      } else if (r->kind == Reading::Kind::kWrench && q_ref.size() > 0) {
        CF_THROW_UNLESS(r->wrench.finite(), where, ": wrench: not finite");
        f_sum += flip ? -r->wrench.force_S : r->wrench.force_S;
        t_sum += flip ? -r->wrench.torque_S : r->wrench.torque_S;
        ++count;
      }
    }
    close();
    std::string why;
    const auto e = generators::EstimateHandInertia(poses, &why);
    if (!e) {
      err << "contactfusion calibrate-ft: " << name << ": " << poses.size() << " still poses (held for at least "
          << options.min_samples << " wrenches): " << why << '\n';
      return 2;
    }
    out << std::setprecision(5) << "# contactfusion calibrate-ft: " << poses.size() << " still poses; residual "
        << e->force_rms << " N, " << e->torque_rms << " N·m (URDF inertials: " << hand.total_mass() << " kg)\n"
        << "# put under robot.force_torque in " << options.robot << ":\n"
        << "hand_mass: " << e->mass << "\nhand_com: " << Vec(e->com_S) << "\n"
        << "# sensor offsets now (the service tares them): force " << Vec(e->force_offset) << " N, torque "
        << Vec(e->torque_offset) << " N·m\n";
    return 0;
  } catch (const LoadError& e) {
    err << "contactfusion calibrate-ft: " << e.what() << '\n';
    return 2;
  } catch (const InputError& e) {
    err << "contactfusion calibrate-ft: " << e.what() << '\n';
    return 2;
  }
}

}  // namespace contactfusion::predictor
