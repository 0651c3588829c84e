#include "contactfusion/scene/scene_renderer.hpp"

#include <algorithm>
#include <cmath>

namespace contactfusion::scene {

RenderView CameraView(const DepthCamera& camera, const Eigen::Isometry3d& X_WC) {
  RenderView view;
  view.eye = X_WC.translation();
  view.target = X_WC * Eigen::Vector3d(0, 0, 1);
  view.up = -X_WC.linear().col(1);
  view.width = camera.width;
  view.height = camera.height;
  view.vertical_fov_deg = 2 * std::atan(0.5 * camera.height / camera.fy) * 180 / M_PI;
  return view;
}

std::uint16_t BodyIdValue(const BodyRef& body) {
  switch (body.kind) {
    case BodyRef::Kind::kLink: return static_cast<std::uint16_t>(1 + body.index);
    case BodyRef::Kind::kObject: return static_cast<std::uint16_t>(1000 + body.index);
    case BodyRef::Kind::kNone: break;
  }
  return 0;
}

namespace {

Eigen::Vector3d Tint(const BodyRef& body) {
  if (body.kind == BodyRef::Kind::kLink) {
    // Alternate two greys so neighbouring links are told apart.
    return body.index % 2 ? Eigen::Vector3d(0.72, 0.76, 0.85) : Eigen::Vector3d(0.55, 0.60, 0.72);
  }
  static const Eigen::Vector3d palette[] = {{0.62, 0.45, 0.30}, {0.90, 0.55, 0.15}, {0.20, 0.65, 0.35},
                                            {0.25, 0.45, 0.90}, {0.85, 0.25, 0.30}, {0.60, 0.35, 0.75}};
  return palette[static_cast<std::size_t>(body.index) % 6];
}

}  // namespace

RenderResult Render(const RayCaster& caster, const RenderView& view) {
  RenderResult r;
  r.width = view.width;
  r.height = view.height;
  r.rgb.assign(static_cast<std::size_t>(view.width) * view.height * 3, 0);
  r.ids.assign(static_cast<std::size_t>(view.width) * view.height, 0);
  r.depth.assign(static_cast<std::size_t>(view.width) * view.height, 0.0f);
  const Eigen::Vector3d forward = (view.target - view.eye).normalized();
  const Eigen::Vector3d right = forward.cross(view.up).normalized();
  const Eigen::Vector3d down = forward.cross(right);
  const double f = 0.5 * view.height / std::tan(0.5 * view.vertical_fov_deg * M_PI / 180.0);
  const Eigen::Vector3d light = (-forward + 0.6 * view.up - 0.3 * right).normalized();
  for (int y = 0; y < view.height; ++y)
    for (int x = 0; x < view.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * view.width + x;
      const Eigen::Vector3d dir =
          (forward * f + right * (x + 0.5 - 0.5 * view.width) + down * (y + 0.5 - 0.5 * view.height)).normalized();
      const RayHit hit = caster.Cast(view.eye, view.eye + view.max_range * dir);
      Eigen::Vector3d colour(0.97, 0.97, 0.98);  // background
      if (hit.hit) {
        const double lambert = std::max(0.0, hit.n_W.dot(light));
        colour = Tint(hit.body) * (0.35 + 0.65 * lambert);
        r.ids[i] = BodyIdValue(hit.body);
        r.depth[i] = static_cast<float>((hit.p_W - view.eye).dot(forward));
      }
      for (int c = 0; c < 3; ++c)
        r.rgb[3 * i + static_cast<std::size_t>(c)] = static_cast<std::uint8_t>(std::clamp(colour[c], 0.0, 1.0) * 255.0 + 0.5);
    }
  return r;
}

}  // namespace contactfusion::scene
