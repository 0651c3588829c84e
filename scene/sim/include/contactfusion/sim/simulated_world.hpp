#pragma once
/// @file
/// The physics stand-in for a real robot (predictor/validation/README.md "The world"): the robot as a
/// Bullet btMultiBody (double precision) driven by a compliant joint-torque controller — PD
/// torques with gains that give the hand a chosen Cartesian stiffness, plus gravity
/// compensation from the project's own kinematics — and the objects, fixed in the world or
/// free to move (rigid bodies with a mass and a friction: a bottle the hand pushes and lifts).
/// It reports what a simulator knows exactly: joint positions, the reaction wrench at the F/T
/// sensor, the robot–object contact points and every object's pose (ground truth). Sensor
/// noise is not its job.
/// Not thread-safe; one world per thread (scene/README.md "Pitfalls").

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <memory>
#include <string>
#include <vector>

#include "contactfusion/scene/kinematics.hpp"
#include "contactfusion/scene/object_config.hpp"
#include "contactfusion/scene/robot_config.hpp"

namespace contactfusion::scene {

/// An object that moves: a rigid body resting on what is under it.
struct DynamicObjectConfig {
  std::string name;     ///< of an object given to the world (not an environment one)
  double mass{0.5};     ///< kg; inertia from its shape (uniform density)
  double friction{0.3};       ///< Coulomb coefficient against what it stands on (fixed or moving objects)
  double grip_friction{0.8};  ///< Coulomb coefficient against the robot (a rubber-padded hand)
};

struct SimulatedWorldConfig {
  double dt{0.001};                ///< physics step (s); the F/T rate
  double gravity{9.81};            ///< m/s², along −z
  double friction{0.5};            ///< robot–object Coulomb friction
  double cartesian_stiffness{500};     ///< N/m at the stiffness point (the contract's 500 N/m)
  double cartesian_damping{40};        ///< N·s/m
  double rotational_stiffness{30};     ///< N·m/rad of the hand orientation
  double rotational_damping{1.0};      ///< N·m·s/rad
  double null_stiffness{5};            ///< N·m/rad on every arm joint (keeps the redundancy still)
  double null_damping{1.0};            ///< N·m·s/rad
  double finger_stiffness{5};          ///< N·m/rad of actuated hand joints
  double finger_damping{0.02};         ///< N·m·s/rad of every hand joint
  std::vector<DynamicObjectConfig> dynamic_objects;  ///< the rest are fixed
};

/// One Bullet contact point between a robot link and an object.
struct SimContact {
  int link{-1};
  int object{-1};
  Eigen::Vector3d p_W{Eigen::Vector3d::Zero()};  ///< on the robot's surface (m)
  Eigen::Vector3d n_W{Eigen::Vector3d::Zero()};  ///< from the object towards the robot
  double normal_force{0};                        ///< N (normal impulse / dt)
  Eigen::Vector3d force_W{Eigen::Vector3d::Zero()};  ///< on the robot: normal and friction (N)
};

/// A wrench (force N, torque N·m).
struct SimWrench {
  Eigen::Vector3d force{Eigen::Vector3d::Zero()};
  Eigen::Vector3d torque{Eigen::Vector3d::Zero()};
};

class SimulatedWorld {
 public:
  /// @pre `robot` has a force_torque sensor; `robot` outlives the world. Objects are fixed but
  /// those in config.dynamic_objects. @throws Error naming a dynamic object that is unknown,
  /// an environment object, or has a mass or friction that is not positive and finite.
  SimulatedWorld(const Robot& robot, const std::vector<SceneObject>& objects, const SimulatedWorldConfig& config = {});
  ~SimulatedWorld();
  SimulatedWorld(const SimulatedWorld&) = delete;
  SimulatedWorld& operator=(const SimulatedWorld&) = delete;

  /// Puts the robot at `q` at rest (mimic joints follow their masters) and holds it there.
  void Reset(const Eigen::VectorXd& q);
  /// Makes the controller's Cartesian stiffness act at point p_L of `link`, with the Jacobian
  /// at the current configuration (call after Reset, before a move).
  void SetStiffnessPoint(int link, const Eigen::Vector3d& p_L);
  /// The controller's set point (dim model.num_positions()).
  void SetTarget(const Eigen::VectorXd& q_target);
  /// One physics step of config.dt.
  void Step();

  double time() const { return time_; }
  /// True joint positions (dim model.num_positions()).
  const Eigen::VectorXd& q() const { return q_; }
  /// Forward kinematics of the true model at q().
  const KinematicsData& kinematics() const { return data_; }
  /// The F/T reading without noise: what the environment exerts on the hand (contacts,
  /// gravity and inertia of the links beyond the sensor), in S about S's origin.
  SimWrench SensorWrench() const;
  /// Robot–object contact points of the latest step with their forces.
  std::vector<SimContact> Contacts() const;
  /// Σ over Contacts() on links beyond the sensor, as a wrench in S about S's origin (the
  /// cross-check of SensorWrench()).
  SimWrench ContactWrenchOnHand() const;
  const Robot& robot() const { return robot_; }
  /// The objects as given (their poses the initial ones: ObjectPose() for where they are).
  const std::vector<SceneObject>& objects() const { return objects_; }
  /// Where object `o` is now (its initial pose for a fixed one).
  Eigen::Isometry3d ObjectPose(int o) const;
  bool IsDynamic(int o) const;
  /// Linear velocity of object `o`'s centre of mass (m/s; zero for a fixed one).
  Eigen::Vector3d ObjectVelocity(int o) const;
  /// Applies `f_W` (N) at object `o`'s centre of mass during the next Step() (a scripted
  /// push; @pre IsDynamic(o)).
  void PushObject(int o, const Eigen::Vector3d& f_W);
  /// Mass of the links beyond the F/T sensor (kg) and their centre of mass (world).
  double hand_mass() const { return hand_mass_; }

 private:
  struct Impl;
  void ReadState();
  const Robot& robot_;
  std::vector<SceneObject> objects_;
  SimulatedWorldConfig config_;
  std::unique_ptr<Impl> impl_;
  KinematicsData data_;
  Eigen::VectorXd q_, q_target_;
  Eigen::MatrixXd K_, D_;  // joint-space gains (dim q)
  double time_{0};
  double hand_mass_{0};
};

}  // namespace contactfusion::scene
