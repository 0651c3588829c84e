#pragma once
/// @file
/// The validation's sensors on a SimulatedWorld, each with the contract's noise
/// (predictor/validation/README.md "Sensors"): F/T with white noise and a bias
/// random walk, joint encoders, tactile pads spreading each contact's pressure with a
/// Gaussian kernel, and the head depth camera ray cast through the true world with Kinect v1
/// axial noise, disparity quantisation, lateral jitter and grazing-angle dropouts. Seeded:
/// the same seed gives the same readings.

#include <memory>
#include <random>
#include <string>
#include <vector>

#include "contactfusion/generators/force_torque_generator.hpp"
#include "contactfusion/generators/range_generator.hpp"
#include "contactfusion/generators/tactile_generator.hpp"
#include "contactfusion/scene/ray_caster.hpp"
#include "contactfusion/sim/simulated_world.hpp"

namespace contactfusion::predictor {

/// The contract's defaults; every one configurable in a scenario.
struct SensorNoiseConfig {
  double force_sigma{0.2};        ///< N
  double torque_sigma{0.01};      ///< N·m
  double force_bias_drift{0.05};  ///< N/√s, random walk per axis
  double encoder_sigma{0.001};    ///< rad
  double tactile_rate{100};       ///< Hz
  double tactile_kernel{0.002};   ///< m, σ of the pressure spread
  double tactile_noise{0.01};     ///< fraction of full scale
  double tactile_full_scale_force{2.0};  ///< N at one taxel's centre for a full-scale reading
  double depth_rate{30};          ///< Hz (0: no depth images)
  double depth_delay{0.04};       ///< s between capture and delivery
  double depth_lateral_px{0.8};   ///< px, σ of the ray jitter
  double depth_max_incidence_deg{75};
  double depth_max_range{5.0};    ///< m

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("force_sigma", &force_sigma);
    a->Visit("torque_sigma", &torque_sigma);
    a->Visit("force_bias_drift", &force_bias_drift);
    a->Visit("encoder_sigma", &encoder_sigma);
    a->Visit("tactile_rate", &tactile_rate);
    a->Visit("tactile_kernel", &tactile_kernel);
    a->Visit("tactile_noise", &tactile_noise);
    a->Visit("tactile_full_scale_force", &tactile_full_scale_force);
    a->Visit("depth_rate", &depth_rate);
    a->Visit("depth_delay", &depth_delay);
    a->Visit("depth_lateral_px", &depth_lateral_px);
    a->Visit("depth_max_incidence_deg", &depth_max_incidence_deg);
    a->Visit("depth_max_range", &depth_max_range);
  }
};

/// Kinect v1 axial noise σ(z) (Nguyen et al. 2012), m.
double KinectAxialSigma(double z);
/// Kinect v1 disparity quantisation step at depth z, m.
double KinectQuantisationStep(double z);
/// z on the disparity grid: C / round(C / z) with C = 1 / 2.85·10⁻³ m (steps of 2.85·10⁻³ z²).
double KinectQuantise(double z);

class SensorModels {
 public:
  /// @pre `world` outlives the sensors.
  SensorModels(const scene::SimulatedWorld& world, const SensorNoiseConfig& config, std::uint64_t seed);
  ~SensorModels();

  /// Restarts the bias walk at zero (a new touch after a tare).
  void ResetBias();
  /// Advances the bias walk by dt and reads the wrench (stamp: now).
  generators::WrenchReading Wrench(Timestamp stamp, double dt);
  /// Joint positions by name with encoder noise.
  void Encoders(std::vector<std::string>* names, std::vector<double>* positions);
  /// Every pad's taxels from the world's current contacts.
  generators::TactileReading Tactile(Timestamp stamp);
  /// The head camera's image of the true world now. @pre the robot has a depth camera.
  generators::DepthImage Depth(Timestamp stamp);

 private:
  const scene::SimulatedWorld& world_;
  SensorNoiseConfig config_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Eigen::Vector3d bias_{Eigen::Vector3d::Zero()};
  std::unique_ptr<scene::RayCaster> caster_;
  std::vector<int> caster_objects_;  // the caster's index of each world object
  std::vector<scene::Ray> rays_;
  std::vector<scene::RayHit> hits_;
};

}  // namespace contactfusion::predictor
