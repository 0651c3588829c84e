#pragma once
/// @file
/// `contactfusion render`: a picture of the robot and objects by Bullet ray casting, with a
/// body-id image and its legend beside it.

#include <iosfwd>
#include <string>
#include <vector>

namespace contactfusion::predictor {

struct RenderOptions {
  std::string robot;     ///< robot config or URDF; default: the built-in robot
  std::string objects;   ///< object list YAML; default: the built-in objects ("none": no objects)
  std::string joints;    ///< name=value,…; default: the built-in robot's "ready" pose
  std::string output{"scene.png"};
  int width{1280};
  int height{960};
  std::vector<double> eye, target;  ///< 3 numbers each (m); default view when empty
  double fov_deg{46.0};
};

/// The built-in robot's default pose for pictures: the hand above the table, fingers curled.
extern const char* const kReadyPose;

/// Writes OUTPUT (colour), OUTPUT with "_ids" (16-bit body ids) and "_ids.json" (legend).
/// @return 0, or 2 with a message on `err`.
int RunRender(const RenderOptions& options, std::ostream& out, std::ostream& err);

}  // namespace contactfusion::predictor
