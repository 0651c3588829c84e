#include "contactfusion/scene/sphere_model.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "contactfusion/common/error.hpp"

namespace contactfusion::scene {
namespace {

// Signed distance to a primitive in its own frame (negative inside).
double BoxDistance(const Eigen::Vector3d& half, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = p.cwiseAbs() - half;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}
double CylinderDistance(double r, double half_length, const Eigen::Vector3d& p) {
  const Eigen::Vector2d d(std::hypot(p.x(), p.y()) - r, std::abs(p.z()) - half_length);
  return d.cwiseMax(0.0).norm() + std::min(std::max(d.x(), d.y()), 0.0);
}

// Evenly spaced samples covering [lo, hi] with spacing at most `step` (ends included).
std::vector<double> Samples(double lo, double hi, double step) {
  if (hi - lo <= 0) return {0.5 * (lo + hi)};
  const int n = std::max(1, static_cast<int>(std::ceil((hi - lo) / step)));
  std::vector<double> out;
  for (int i = 0; i <= n; ++i) out.push_back(lo + (hi - lo) * i / n);
  return out;
}

struct Decomposer {
  double deviation;
  double shell_radius;  // r of the shell spheres
  double spacing;       // shell spacing keeping the dip between neighbours ≤ deviation
  std::vector<LinkSphere>* out;

  void Add(const Eigen::Isometry3d& X, const Eigen::Vector3d& c, double r) { out->push_back({X * c, r}); }

  // Interior: octree over the shape's box; a cube whose centre lies deeper than its
  // circumradius gets the inscribed sphere there (it covers the cube, touches the surface).
  void Octree(const std::function<double(const Eigen::Vector3d&)>& sdf, const Eigen::Isometry3d& X,
              const Eigen::Vector3d& centre, double half) {
    const double depth = -sdf(centre);
    const double circum = half * std::sqrt(3.0);
    if (depth >= circum) {
      Add(X, centre, depth);
      return;
    }
    if (depth < -circum) return;        // entirely outside
    if (circum < shell_radius) return;  // near the surface: the shell covers it
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d o((i & 1) ? 0.5 : -0.5, (i & 2) ? 0.5 : -0.5, (i & 4) ? 0.5 : -0.5);
      Octree(sdf, X, centre + half * o, half / 2);
    }
  }

  void Box(const Eigen::Vector3d& size, const Eigen::Isometry3d& X) {
    const Eigen::Vector3d half = size / 2;
    const double r = std::min(shell_radius, half.minCoeff());
    const double s = std::sqrt(2.0 * (r * r - std::pow(std::max(0.0, r - deviation), 2)));
    const Eigen::Vector3d inner = half - Eigen::Vector3d::Constant(r);  // centres stay r inside
    for (int axis = 0; axis < 3; ++axis)
      for (double sign : {-1.0, 1.0}) {
        const int u = (axis + 1) % 3, v = (axis + 2) % 3;
        for (double a : Samples(-inner[u], inner[u], s))
          for (double b : Samples(-inner[v], inner[v], s)) {
            Eigen::Vector3d c;
            c[axis] = sign * inner[axis];
            c[u] = a;
            c[v] = b;
            Add(X, c, r);
          }
      }
    const double cube = size.maxCoeff() / 2;
    Octree([&](const Eigen::Vector3d& p) { return BoxDistance(half, p); }, X, Eigen::Vector3d::Zero(), cube);
    // Medial spheres (radius: half the thinnest extent) so deep points are inside with slack.
    const double R = half.minCoeff();
    const Eigen::Vector3d medial = half - Eigen::Vector3d::Constant(R);
    for (double x : Samples(-medial.x(), medial.x(), R / 2))
      for (double y : Samples(-medial.y(), medial.y(), R / 2))
        for (double z : Samples(-medial.z(), medial.z(), R / 2)) Add(X, Eigen::Vector3d(x, y, z), R);
  }

  void Cylinder(double radius, double length, const Eigen::Isometry3d& X) {
    const double half_length = length / 2;
    const double r = std::min({shell_radius, radius, half_length});
    const double s = std::sqrt(2.0 * (r * r - std::pow(std::max(0.0, r - deviation), 2)));
    const double ring = radius - r;  // centre radius of the lateral shell
    // Lateral surface and rims: rings of spheres at radius `ring` along z.
    const int around = std::max(3, static_cast<int>(std::ceil(2 * M_PI * ring / s)));
    for (double z : Samples(-(half_length - r), half_length - r, s))
      for (int k = 0; k < around; ++k) {
        const double a = 2 * M_PI * k / around;
        Add(X, Eigen::Vector3d(ring * std::cos(a), ring * std::sin(a), z), r);
      }
    // Caps: concentric rings inside the rim.
    for (double sign : {-1.0, 1.0})
      for (double rho = 0.0; rho < ring - 1e-12; rho += s) {
        const int n = rho == 0.0 ? 1 : std::max(3, static_cast<int>(std::ceil(2 * M_PI * rho / s)));
        for (int k = 0; k < n; ++k) {
          const double a = 2 * M_PI * k / n;
          Add(X, Eigen::Vector3d(rho * std::cos(a), rho * std::sin(a), sign * (half_length - r)), r);
        }
      }
    Octree([&](const Eigen::Vector3d& p) { return CylinderDistance(radius, half_length, p); }, X, Eigen::Vector3d::Zero(),
           std::max(radius, half_length));
    // Medial spheres: along the axis (long cylinders) or over the mid disc (flat ones).
    const double R = std::min(radius, half_length);
    for (double z : Samples(-(half_length - R), half_length - R, R / 2))
      for (double rho = 0.0; rho <= radius - R + 1e-12; rho += R / 2) {
        const int n = rho == 0.0 ? 1 : std::max(3, static_cast<int>(std::ceil(2 * M_PI * rho / (R / 2))));
        for (int k = 0; k < n; ++k) Add(X, Eigen::Vector3d(rho * std::cos(2 * M_PI * k / n), rho * std::sin(2 * M_PI * k / n), z), R);
      }
  }

  void Mesh(const TriangleMesh& mesh, const Eigen::Vector3d& /*scale applied*/, const Eigen::Isometry3d& X) {
    // Real meshes have features sharper than a box corner: half the deviation as radius keeps
    // vertices of up to ~60° cone angle within the bound.
    const double r = deviation / 2;
    const double s = std::sqrt(2.0 * (r * r - std::pow(std::max(0.0, r - deviation), 2)));
    for (const auto& t : mesh.triangles) {
      const Eigen::Vector3d a = mesh.vertices[t[0]], b = mesh.vertices[t[1]], c = mesh.vertices[t[2]];
      Eigen::Vector3d n = (b - a).cross(c - a);
      if (n.norm() < 1e-15) continue;
      n.normalize();
      // Barycentric grid: spacing ≤ s/√2 along both edges keeps every cell's diagonal ≤ s.
      const int m = std::max(1, static_cast<int>(std::ceil(std::max((b - a).norm(), (c - a).norm()) * std::sqrt(2.0) / s)));
      for (int i = 0; i <= m; ++i)
        for (int j = 0; i + j <= m; ++j) {
          const Eigen::Vector3d p = a + (b - a) * (double(i) / m) + (c - a) * (double(j) / m);
          Add(X, p - r * n, r);
        }
    }
  }
};

}  // namespace

SphereModel::SphereModel(const RobotModel& model, const SphereModelSpec& spec)
    : SphereModel(model, [&] {
        std::vector<int> all(model.links().size());
        for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
        return all;
      }(), spec) {}

SphereModel::SphereModel(const RobotModel& model, const std::vector<int>& selected, const SphereModelSpec& spec)
    : spec_(spec) {
  CF_THROW_UNLESS(spec.max_deviation > 0 && spec.max_deviation < 0.1, "SphereModel: max_deviation: got ",
                  spec.max_deviation, ", expected (0, 0.1) m");
  CF_THROW_UNLESS(spec.grid_cell > 0, "SphereModel: grid_cell: got ", spec.grid_cell, ", expected > 0 m");
  links_.resize(model.links().size());
  for (int l : selected) {
    LinkModel& link = links_.at(static_cast<std::size_t>(l));
    // Corners of a box are the worst case: r(√3 − 1) ≤ deviation.
    Decomposer d{spec.max_deviation, spec.max_deviation / (std::sqrt(3.0) - 1.0), 0.0, &link.spheres};
    for (const PlacedGeometry& s : model.links()[l].collisions) {
      switch (s.geometry.kind) {
        case Geometry::Kind::kSphere: d.Add(s.X_BS, Eigen::Vector3d::Zero(), s.geometry.radius); break;
        case Geometry::Kind::kBox: d.Box(s.geometry.size, s.X_BS); break;
        case Geometry::Kind::kCylinder: d.Cylinder(s.geometry.radius, s.geometry.length, s.X_BS); break;
        case Geometry::Kind::kMesh: d.Mesh(*s.geometry.mesh, s.geometry.scale, s.X_BS); break;
      }
    }
    for (const PlacedGeometry& g : model.links()[l].collisions) {
      if (g.geometry.kind == Geometry::Kind::kMesh) {
        link.primitives.clear();
        break;
      }
      link.primitives.push_back({g.geometry.kind, HalfExtents(g.geometry), g.X_BS.inverse()});
    }
    for (const auto& sp : link.spheres) {
      link.bounds_L.extend(sp.c_L + Eigen::Vector3d::Constant(sp.radius));
      link.bounds_L.extend(sp.c_L - Eigen::Vector3d::Constant(sp.radius));
      link.max_radius = std::max(link.max_radius, sp.radius);
    }
    BuildGrid(&link);
  }
}

std::size_t SphereModel::num_spheres() const {
  std::size_t n = 0;
  for (const auto& l : links_) n += l.spheres.size();
  return n;
}

std::uint64_t SphereModel::CellKey(int x, int y, int z) const {
  return (std::uint64_t(std::uint32_t(x + (1 << 20))) << 42) | (std::uint64_t(std::uint32_t(y + (1 << 20))) << 21) |
         std::uint64_t(std::uint32_t(z + (1 << 20)));
}

void SphereModel::BuildGrid(LinkModel* link) const {
  const double h = spec_.grid_cell;
  for (std::uint32_t i = 0; i < link->spheres.size(); ++i) {
    const auto& s = link->spheres[i];
    const Eigen::Vector3i lo = ((s.c_L.array() - s.radius) / h).floor().cast<int>();
    const Eigen::Vector3i hi = ((s.c_L.array() + s.radius) / h).floor().cast<int>();
    for (int x = lo.x(); x <= hi.x(); ++x)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int z = lo.z(); z <= hi.z(); ++z) link->grid[CellKey(x, y, z)].push_back(i);
  }
}

template <class Visit>
void SphereModel::VisitNear(const LinkModel& link, const Eigen::Vector3d& p_L, double reach, Visit&& visit) const {
  const double h = spec_.grid_cell;
  const Eigen::Vector3i lo = ((p_L.array() - reach) / h).floor().cast<int>();
  const Eigen::Vector3i hi = ((p_L.array() + reach) / h).floor().cast<int>();
  for (int x = lo.x(); x <= hi.x(); ++x)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int z = lo.z(); z <= hi.z(); ++z) {
        auto it = link.grid.find(CellKey(x, y, z));
        if (it == link.grid.end()) continue;
        for (std::uint32_t i : it->second) visit(link.spheres[i]);
      }
}

void SphereModel::Update(const KinematicsData& data) {
  for (std::size_t l = 0; l < links_.size(); ++l) {
    LinkModel& m = links_[l];
    m.X_WL = data.X_WL[l];
    m.X_LW = data.X_WL[l].inverse();
    m.bounds_W.setEmpty();
    if (m.spheres.empty()) continue;
    for (int c = 0; c < 8; ++c) m.bounds_W.extend(m.X_WL * m.bounds_L.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
  }
}

// Exact signed distances of primitives in their own frame (negative inside).
double SphereModel::PrimitiveDistance(const LinkModel& link, const Eigen::Vector3d& p_L) {
  double best = std::numeric_limits<double>::infinity();
  for (const Primitive& prim : link.primitives) {
    best = std::min(best, PrimitiveSignedDistance(prim.kind, prim.half_extents, prim.X_SL * p_L));  // never a mesh
  }
  return best;
}

double SphereModel::SignedDistance(const Eigen::Vector3d& p_W, double max_distance, int* link) const {
  double best = max_distance;
  if (link) *link = -1;
  for (std::size_t l = 0; l < links_.size(); ++l) {
    const LinkModel& m = links_[l];
    if (m.spheres.empty()) continue;
    const Eigen::Vector3d p_L = m.X_LW * p_W;
    if (m.bounds_L.exteriorDistance(p_L) >= best) continue;
    if (!m.primitives.empty()) {
      const double d = PrimitiveDistance(m, p_L);
      if (d < best) {
        best = d;
        if (link) *link = static_cast<int>(l);
      }
      continue;
    }
    // A sphere whose surface lies within r of p overlaps the cube p ± r, so it is registered
    // in one of the cells that cube covers. Near first: most queries are answered within one
    // cell's reach, and a wide cube visits thousands of spheres; only if nothing is that near
    // does the search widen to `best` (the same minimum either way).
    const auto visit = [&](const LinkSphere& s) {
      const double d = (p_L - s.c_L).norm() - s.radius;
      if (d < best) {
        best = d;
        if (link) *link = static_cast<int>(l);
      }
    };
    const double near = std::min(best, spec_.grid_cell);
    VisitNear(m, p_L, std::max(near, 1e-9), visit);
    if (best > near) VisitNear(m, p_L, std::max(best, 1e-9), visit);
  }
  return best;
}

void SphereModel::SignedDistances(const std::vector<Eigen::Vector3d>& points_W, double max_distance,
                                  std::vector<double>* out) const {
  out->resize(points_W.size());
  for (std::size_t i = 0; i < points_W.size(); ++i) (*out)[i] = SignedDistance(points_W[i], max_distance);
}

bool SphereModel::Contains(const Eigen::Vector3d& p_W, double margin) const {
  for (const LinkModel& m : links_) {
    if (m.spheres.empty() || !m.bounds_W.contains(p_W)) continue;
    const Eigen::Vector3d p_L = m.X_LW * p_W;
    if (!m.bounds_L.contains(p_L)) continue;
    if (!m.primitives.empty()) {  // exact, as SignedDistance
      if (PrimitiveDistance(m, p_L) < -margin) return true;
      continue;
    }
    bool inside = false;
    const double h = spec_.grid_cell;
    auto it = m.grid.find(CellKey(int(std::floor(p_L.x() / h)), int(std::floor(p_L.y() / h)), int(std::floor(p_L.z() / h))));
    if (it == m.grid.end()) continue;
    for (std::uint32_t i : it->second) {
      const LinkSphere& s = m.spheres[i];
      const double r = s.radius - margin;
      if (r > 0 && (p_L - s.c_L).squaredNorm() < r * r) {
        inside = true;
        break;
      }
    }
    if (inside) return true;
  }
  return false;
}

}  // namespace contactfusion::scene
