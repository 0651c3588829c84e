#include "contactfusion/scene/object_config.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "contactfusion/common/error.hpp"
#include "contactfusion/scene/mesh_loader.hpp"

namespace contactfusion::scene {

std::vector<SceneObject> BuildObjects(const SceneObjectsConfig& config, const std::string& config_dir,
                                      const std::string& source) {
  std::vector<SceneObject> out;
  for (std::size_t i = 0; i < config.objects.size(); ++i) {
    const ObjectConfig& c = config.objects[i];
    const std::string where = source + ": objects[" + std::to_string(i) + "]" + (c.name.empty() ? "" : " ('" + c.name + "')");
    CF_THROW_UNLESS(!c.name.empty(), where, ".name: expected a name");
    for (const auto& o : out) CF_THROW_UNLESS(o.name != c.name, where, ".name: '", c.name, "' is used twice");
    const int kinds = !c.mesh.empty() + !c.box.empty() + !c.cylinder.empty() + (c.sphere != 0);
    CF_THROW_UNLESS(kinds == 1, where, ": expected exactly one of mesh, box, cylinder, sphere (got ", kinds, ")");
    CF_THROW_UNLESS(c.pose.xyz.allFinite() && c.pose.rpy.allFinite(), where, ".pose: expected finite xyz and rpy");
    CF_THROW_UNLESS(c.pose.xyz.cwiseAbs().maxCoeff() <= kMaxObjectDistance, where, ".pose.xyz: expected within ",
                    kMaxObjectDistance, " m of the world origin");
    auto finite = [](const std::vector<double>& v) {
      return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
    };
    CF_THROW_UNLESS(finite(c.box) && finite(c.cylinder) && (c.sphere == 0 || std::isfinite(c.sphere)), where,
                    ": expected finite sizes");
    SceneObject obj;
    obj.name = c.name;
    obj.X_WO = c.pose.ToIsometry();
    obj.environment = c.environment;
    const double max_sigma = std::sqrt(kMaxVariance);
    CF_THROW_UNLESS(c.position_sigma >= 0 && c.position_sigma <= max_sigma, where,
                    ".position_sigma: expected a standard deviation from 0 to ", max_sigma, " (m), got ", c.position_sigma);
    CF_THROW_UNLESS(c.rotation_sigma >= 0 && c.rotation_sigma <= max_sigma, where,
                    ".rotation_sigma: expected a standard deviation from 0 to ", max_sigma, " (rad), got ", c.rotation_sigma);
    obj.covariance.diagonal() << Eigen::Vector3d::Constant(c.position_sigma * c.position_sigma),
        Eigen::Vector3d::Constant(c.rotation_sigma * c.rotation_sigma);
    PlacedGeometry shape;
    if (!c.mesh.empty()) {
      try {
        MeshSearch search{config_dir, {}, true, {}};
        for (const auto& a : config.allowed_paths)
          search.allowed_paths.push_back((std::filesystem::path(config_dir) / a).lexically_normal().string());
        const std::string path = std::filesystem::path(ResolveMeshUri(c.mesh, search)).lexically_normal().string();
        shape.geometry = Geometry::Mesh(LoadMesh(path, c.mesh_scale, config.max_mesh_triangles), path);
      } catch (const LoadError& e) {
        throw LoadError(where + ".mesh: " + e.what());
      }
      shape.geometry.mesh_uri = c.mesh;
      shape.geometry.scale = c.mesh_scale;
    } else if (!c.box.empty()) {
      CF_THROW_UNLESS(c.box.size() == 3 && c.box[0] > 0 && c.box[1] > 0 && c.box[2] > 0, where,
                      ".box: expected three extents > 0 (m)");
      shape.geometry = Geometry::Box({c.box[0], c.box[1], c.box[2]});
    } else if (!c.cylinder.empty()) {
      CF_THROW_UNLESS(c.cylinder.size() == 2 && c.cylinder[0] > 0 && c.cylinder[1] > 0, where,
                      ".cylinder: expected [radius, length] > 0 (m)");
      shape.geometry = Geometry::Cylinder(c.cylinder[0], c.cylinder[1]);
    } else {
      CF_THROW_UNLESS(c.sphere > 0, where, ".sphere: expected a radius > 0 (m), got ", c.sphere);
      shape.geometry = Geometry::Sphere(c.sphere);
    }
    obj.shapes.push_back(shape);
    out.push_back(std::move(obj));
  }
  return out;
}

}  // namespace contactfusion::scene
