#include "contactfusion/validation/sensor_models.hpp"

#include <cmath>

#include "contactfusion/common/error.hpp"

namespace contactfusion::predictor {

double KinectAxialSigma(double z) { return 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4); }
double KinectQuantisationStep(double z) { return 2.85e-3 * z * z; }
// Depth from an integer disparity level k: z = C / k, so neighbouring depths are z²/C apart.
double KinectQuantise(double z) {
  constexpr double C = 1.0 / 2.85e-3;
  return z > 0 ? C / std::max(1.0, std::round(C / z)) : z;
}

SensorModels::SensorModels(const scene::SimulatedWorld& world, const SensorNoiseConfig& config, std::uint64_t seed)
    : world_(world), config_(config), rng_(seed) {
  caster_ = std::make_unique<scene::RayCaster>();
  caster_->AddRobot(world.robot().model);
  for (const scene::SceneObject& o : world.objects()) caster_objects_.push_back(caster_->AddObject(o.name, o.shapes, o.X_WO));
}

SensorModels::~SensorModels() = default;

void SensorModels::ResetBias() { bias_.setZero(); }

generators::WrenchReading SensorModels::Wrench(Timestamp stamp, double dt) {
  const double step = config_.force_bias_drift * std::sqrt(dt);
  for (int i = 0; i < 3; ++i) bias_[i] += step * normal_(rng_);
  const scene::SimWrench w = world_.SensorWrench();
  generators::WrenchReading r;
  r.stamp = stamp;
  for (int i = 0; i < 3; ++i) {
    r.force_S[i] = w.force[i] + bias_[i] + config_.force_sigma * normal_(rng_);
    r.torque_S[i] = w.torque[i] + config_.torque_sigma * normal_(rng_);
  }
  return r;
}

void SensorModels::Encoders(std::vector<std::string>* names, std::vector<double>* positions) {
  const scene::RobotModel& m = world_.robot().model;
  if (names->size() != static_cast<std::size_t>(m.num_positions())) *names = m.PositionNames();
  positions->resize(static_cast<std::size_t>(m.num_positions()));
  for (int i = 0; i < m.num_positions(); ++i) (*positions)[i] = world_.q()[i] + config_.encoder_sigma * normal_(rng_);
}

generators::TactileReading SensorModels::Tactile(Timestamp stamp) {
  const scene::Robot& robot = world_.robot();
  generators::TactileReading r;
  r.stamp = stamp;
  const std::vector<scene::SimContact> contacts = world_.Contacts();
  const double k = 1.0 / (2 * config_.tactile_kernel * config_.tactile_kernel);
  for (const scene::TactilePad& pad : robot.tactile_pads) {
    std::vector<double> taxels(static_cast<std::size_t>(pad.rows * pad.cols), 0.0);
    const Eigen::Isometry3d X_PW = (world_.kinematics().X_WL[pad.link] * pad.X_LP).inverse();
    for (const scene::SimContact& c : contacts) {
      if (c.link != pad.link || c.normal_force <= 0) continue;
      const Eigen::Vector3d p_P = X_PW * c.p_W;
      if (std::abs(p_P.z()) > 0.004) continue;  // not on the pad's face
      for (int row = 0; row < pad.rows; ++row)
        for (int col = 0; col < pad.cols; ++col) {
          const Eigen::Vector3d d = pad.TaxelInPad(row, col) - p_P;
          const double r2 = d.x() * d.x() + d.y() * d.y();
          taxels[static_cast<std::size_t>(row * pad.cols + col)] +=
              pad.full_scale * c.normal_force / config_.tactile_full_scale_force * std::exp(-k * r2);
        }
    }
    for (double& t : taxels) t = std::clamp(t + config_.tactile_noise * pad.full_scale * normal_(rng_), 0.0, pad.full_scale);
    r.pads.push_back(std::move(taxels));
  }
  return r;
}

generators::DepthImage SensorModels::Depth(Timestamp stamp) {
  const scene::Robot& robot = world_.robot();
  CF_THROW_UNLESS(robot.depth_camera.has_value(), "SensorModels: the robot has no depth camera");
  const scene::DepthCamera& cam = *robot.depth_camera;
  const scene::KinematicsData& data = world_.kinematics();
  caster_->SetRobotPoses(data);
  for (std::size_t o = 0; o < caster_objects_.size(); ++o)  // a moving object where it is now
    if (world_.IsDynamic(static_cast<int>(o))) caster_->SetObjectPose(caster_objects_[o], world_.ObjectPose(static_cast<int>(o)));
  const Eigen::Isometry3d X_WC = cam.link < 0 ? cam.X_LC : Eigen::Isometry3d(data.X_WL[cam.link] * cam.X_LC);
  const int n = cam.width * cam.height;
  rays_.resize(static_cast<std::size_t>(n));
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      const double du = config_.depth_lateral_px * normal_(rng_), dv = config_.depth_lateral_px * normal_(rng_);
      const Eigen::Vector3d dir_C((u + du - cam.cx) / cam.fx, (v + dv - cam.cy) / cam.fy, 1.0);
      scene::Ray& ray = rays_[static_cast<std::size_t>(v * cam.width + u)];
      ray.from_W = X_WC.translation();
      ray.to_W = X_WC * (dir_C * config_.depth_max_range);
    }
  caster_->CastBatch(rays_, &hits_);
  generators::DepthImage image;
  image.stamp = stamp;
  image.width = cam.width;
  image.height = cam.height;
  image.depth.assign(static_cast<std::size_t>(n), 0.0f);
  const double cos_max = std::cos(config_.depth_max_incidence_deg * M_PI / 180);
  const Eigen::Vector3d axis = X_WC.linear().col(2);
  for (int i = 0; i < n; ++i) {
    const scene::RayHit& h = hits_[static_cast<std::size_t>(i)];
    if (!h.hit) continue;
    const Eigen::Vector3d ray = (rays_[static_cast<std::size_t>(i)].to_W - rays_[static_cast<std::size_t>(i)].from_W).normalized();
    if (-ray.dot(h.n_W) < cos_max) continue;  // grazing: the projector's pattern is lost
    const double z = (h.p_W - X_WC.translation()).dot(axis);
    const double noisy = z + KinectAxialSigma(z) * normal_(rng_);
    image.depth[static_cast<std::size_t>(i)] = static_cast<float>(KinectQuantise(noisy));
  }
  return image;
}

}  // namespace contactfusion::predictor
