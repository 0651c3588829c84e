#pragma once
/// @file
/// Pictures of a scene by ray casting with Bullet (the same caster the depth camera uses):
/// a shaded colour image and a body-id image.

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

#include "contactfusion/scene/ray_caster.hpp"
#include "contactfusion/scene/robot_config.hpp"

namespace contactfusion::scene {

/// A pinhole view: eye, target, up (world frame) and the vertical field of view.
struct RenderView {
  Eigen::Vector3d eye{1.85, -1.0, 1.6};
  Eigen::Vector3d target{0.45, 0.0, 1.15};
  Eigen::Vector3d up{0, 0, 1};
  double vertical_fov_deg{46.0};
  int width{1280};
  int height{960};
  double max_range{10.0};  ///< m
};

/// The view of a pinhole depth camera at X_WC (optical frame: z forward, y down), so Render
/// gives its image (depth along the optical axis per pixel).
RenderView CameraView(const DepthCamera& camera, const Eigen::Isometry3d& X_WC);

/// Body ids in the id image: 0 background, 1 + link index, 1000 + object index.
std::uint16_t BodyIdValue(const BodyRef& body);

struct RenderResult {
  int width{0}, height{0};
  std::vector<std::uint8_t> rgb;   ///< row-major from the top, 3 bytes per pixel
  std::vector<std::uint16_t> ids;  ///< BodyIdValue per pixel
  std::vector<float> depth;        ///< distance along the optical axis (m); 0 where nothing was hit
};

/// Renders what `caster` holds. Colours: a tint per body (robot links grey-blue, objects
/// distinct), shaded by the surface normal against a light from the eye's side.
RenderResult Render(const RayCaster& caster, const RenderView& view);

}  // namespace contactfusion::scene
