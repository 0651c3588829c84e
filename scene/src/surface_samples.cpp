#include "contactfusion/scene/surface_samples.hpp"

#include <cmath>

namespace contactfusion::scene {
namespace {

std::vector<double> Steps(double lo, double hi, double spacing) {
  const int n = std::max(1, static_cast<int>(std::ceil((hi - lo) / spacing)));
  std::vector<double> out;
  for (int i = 0; i <= n; ++i) out.push_back(lo + (hi - lo) * i / n);
  return out;
}

double Sdf(const Geometry& g, const Eigen::Vector3d& p) {
  switch (g.kind) {
    case Geometry::Kind::kBox: {
      const Eigen::Vector3d q = p.cwiseAbs() - g.size / 2;
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case Geometry::Kind::kCylinder: {
      const Eigen::Vector2d d(std::hypot(p.x(), p.y()) - g.radius, std::abs(p.z()) - g.length / 2);
      return d.cwiseMax(0.0).norm() + std::min(std::max(d.x(), d.y()), 0.0);
    }
    case Geometry::Kind::kSphere: return p.norm() - g.radius;
    case Geometry::Kind::kMesh: return 1.0;  // no inside test for meshes: never drops a point
  }
  return 1.0;
}

void SampleShape(const Geometry& g, double s, std::vector<SurfacePoint>* out) {
  switch (g.kind) {
    case Geometry::Kind::kBox: {
      const Eigen::Vector3d h = g.size / 2;
      for (int axis = 0; axis < 3; ++axis)
        for (double sign : {-1.0, 1.0}) {
          const int u = (axis + 1) % 3, v = (axis + 2) % 3;
          for (double a : Steps(-h[u], h[u], s))
            for (double b : Steps(-h[v], h[v], s)) {
              SurfacePoint sp;
              sp.p_L[axis] = sign * h[axis];
              sp.p_L[u] = a;
              sp.p_L[v] = b;
              sp.n_L = Eigen::Vector3d::Zero();
              sp.n_L[axis] = sign;
              out->push_back(sp);
            }
        }
      break;
    }
    case Geometry::Kind::kCylinder: {
      const int around = std::max(6, static_cast<int>(std::ceil(2 * M_PI * g.radius / s)));
      for (double z : Steps(-g.length / 2, g.length / 2, s))
        for (int k = 0; k < around; ++k) {
          const double a = 2 * M_PI * k / around;
          out->push_back({{g.radius * std::cos(a), g.radius * std::sin(a), z}, {std::cos(a), std::sin(a), 0}});
        }
      for (double sign : {-1.0, 1.0})
        for (double rho = 0; rho < g.radius; rho += s) {
          const int n = rho == 0 ? 1 : std::max(6, static_cast<int>(std::ceil(2 * M_PI * rho / s)));
          for (int k = 0; k < n; ++k) {
            const double a = 2 * M_PI * k / n;
            out->push_back({{rho * std::cos(a), rho * std::sin(a), sign * g.length / 2}, {0, 0, sign}});
          }
        }
      break;
    }
    case Geometry::Kind::kSphere: {
      const int rings = std::max(4, static_cast<int>(std::ceil(M_PI * g.radius / s)));
      for (int i = 0; i <= rings; ++i) {
        const double theta = M_PI * i / rings;
        const int n = std::max(1, static_cast<int>(std::ceil(2 * M_PI * g.radius * std::sin(theta) / s)));
        for (int k = 0; k < n; ++k) {
          const double phi = 2 * M_PI * k / n;
          const Eigen::Vector3d d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
          out->push_back({g.radius * d, d});
        }
      }
      break;
    }
    case Geometry::Kind::kMesh: {
      for (const auto& t : g.mesh->triangles) {
        const Eigen::Vector3d a = g.mesh->vertices[t[0]], b = g.mesh->vertices[t[1]], c = g.mesh->vertices[t[2]];
        Eigen::Vector3d n = (b - a).cross(c - a);
        if (n.norm() < 1e-15) continue;
        n.normalize();
        const int m = std::max(1, static_cast<int>(std::ceil(std::max((b - a).norm(), (c - a).norm()) / s)));
        for (int i = 0; i <= m; ++i)
          for (int j = 0; i + j <= m; ++j) out->push_back({a + (b - a) * (double(i) / m) + (c - a) * (double(j) / m), n});
      }
      break;
    }
  }
}

}  // namespace

std::vector<SurfacePoint> SampleLinkSurface(const RobotModel& model, int link, double spacing) {
  const auto& shapes = model.links().at(link).collisions;
  std::vector<SurfacePoint> out;
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    std::vector<SurfacePoint> local;
    SampleShape(shapes[i].geometry, spacing, &local);
    for (const SurfacePoint& sp : local) {
      const Eigen::Vector3d p = shapes[i].X_BS * sp.p_L;
      bool covered = false;  // inside another shape of the link
      for (std::size_t j = 0; j < shapes.size() && !covered; ++j)
        covered = j != i && Sdf(shapes[j].geometry, shapes[j].X_BS.inverse() * p) < -1e-9;
      if (!covered) out.push_back({p, shapes[i].X_BS.linear() * sp.n_L});
    }
  }
  return out;
}

std::vector<int> Subtree(const RobotModel& model, int link) {
  std::vector<int> out{link};
  for (std::size_t i = 0; i < out.size(); ++i)
    for (int j : model.links()[out[i]].child_joints) out.push_back(model.joints()[j].child_link);
  return out;
}

}  // namespace contactfusion::scene
