#include "contactfusion/scene/object_sdf.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <memory>

#include "contactfusion/common/error.hpp"
#include "contactfusion/scene/collision_world.hpp"
#include "contactfusion/scene/ray_caster.hpp"

namespace contactfusion::scene {

namespace {

// How far off a face its two sides are tested (m): well above the ray casts' rounding, well
// below any wall an object has.
constexpr double kFaceSideOffset = 1e-4;

// Inside a closed mesh: odd crossings, every triangle counted, along three of five fixed
// generic directions (a ray through an edge or vertex may count it twice; three such rays of
// one point are rare); stops as soon as three agree.
bool InsideMesh(const RayCaster& mesh, const Eigen::Vector3d& p, double far) {
  static const Eigen::Vector3d kDirections[5] = {
      Eigen::Vector3d(1, 0.013, 0.007).normalized(),   Eigen::Vector3d(-0.31, 0.77, 0.55).normalized(),
      Eigen::Vector3d(0.13, -0.9, 0.41).normalized(),  Eigen::Vector3d(-0.45, -0.52, -0.72).normalized(),
      Eigen::Vector3d(0.62, 0.21, -0.76).normalized()};
  int odd = 0, even = 0;
  for (const Eigen::Vector3d& dir : kDirections) {
    (mesh.MeshCrossings(p, p + far * dir) % 2 == 1 ? odd : even) += 1;
    if (odd == 3 || even == 3) break;
  }
  return odd >= 3;
}

// A mesh's triangles that bound the shapes' union: a triangle is left out when the union is
// inside on both of its sides at its centroid and near each of its corners (two parts' shared
// face, a part's cap inside another): the distance to the union's surface must not be the
// distance to a face buried in it (the carton's roof on its box: 3 mm deep where it is 13).
// Testing near the corners too keeps a face that is only partly buried (a cap wider than the
// part on it). Cost: a clean mesh, three ray casts per triangle (its first point's outer side).
std::shared_ptr<const TriangleMesh> SurfaceTriangles(const TriangleMesh& mesh, const Eigen::Isometry3d& X_BS,
                                                     const std::function<bool(const Eigen::Vector3d&)>& inside,
                                                     double offset) {
  auto kept = std::make_shared<TriangleMesh>();
  kept->vertices = mesh.vertices;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d a = X_BS * mesh.vertices[t.x()], b = X_BS * mesh.vertices[t.y()], c = X_BS * mesh.vertices[t.z()];
    const Eigen::Vector3d normal = (b - a).cross(c - a);
    bool buried = normal.norm() > 0;  // a degenerate triangle has no sides to test: kept
    const Eigen::Vector3d n = buried ? normal.normalized() : Eigen::Vector3d::Zero();
    const Eigen::Vector3d centroid = (a + b + c) / 3;
    const Eigen::Vector3d points[4] = {centroid, 0.2 * centroid + 0.8 * a, 0.2 * centroid + 0.8 * b, 0.2 * centroid + 0.8 * c};
    for (int k = 0; k < 4 && buried; ++k) buried = inside(points[k] + offset * n) && inside(points[k] - offset * n);
    if (!buried) kept->triangles.push_back(t);
  }
  return kept;
}

}  // namespace

ObjectSdf::ObjectSdf(const std::vector<PlacedGeometry>& shapes, double resolution, double margin) : h_(resolution) {
  CF_THROW_UNLESS(!shapes.empty() && resolution > 0 && margin >= 0, "ObjectSdf: expected shapes and a resolution > 0");
  const Eigen::AlignedBox3d box = Bounds(shapes);
  // A fractional offset keeps grid points off axis-aligned faces, where the inside test of a
  // point lying exactly on the surface would be ambiguous.
  origin_ = box.min() - Eigen::Vector3d::Constant(margin + 0.371 * resolution);
  n_ = ((box.sizes() + Eigen::Vector3d::Constant(2 * margin)) / h_).array().ceil().cast<int>() + 1;
  std::vector<std::unique_ptr<RayCaster>> meshes;  // one per mesh shape: parity is per closed part
  struct Primitive {
    Geometry::Kind kind;
    Eigen::Vector3d half;
    Eigen::Isometry3d X_SB;
  };
  std::vector<Primitive> primitives;
  for (const PlacedGeometry& s : shapes)
    if (s.geometry.kind == Geometry::Kind::kMesh) {
      meshes.push_back(std::make_unique<RayCaster>());
      meshes.back()->AddObject("mesh", {s}, Eigen::Isometry3d::Identity());
    } else {
      primitives.push_back({s.geometry.kind, HalfExtents(s.geometry), s.X_BS.inverse()});
    }
  const double far = 10 * (box.sizes().norm() + margin);
  auto inside_union = [&](const Eigen::Vector3d& p) {
    for (const Primitive& s : primitives)
      if (PrimitiveSignedDistance(s.kind, s.half, s.X_SB * p) < 0) return true;
    for (const auto& mesh : meshes)
      if (InsideMesh(*mesh, p, far)) return true;
    return false;
  };
  // The distance is to the union's surface: each mesh without its buried triangles.
  std::vector<PlacedGeometry> surface;
  for (const PlacedGeometry& s : shapes) {
    if (s.geometry.kind != Geometry::Kind::kMesh) {
      surface.push_back(s);
      continue;
    }
    PlacedGeometry part = s;
    part.geometry.mesh = SurfaceTriangles(*s.geometry.mesh, s.X_BS, inside_union, kFaceSideOffset);
    if (!part.geometry.mesh->triangles.empty()) surface.push_back(std::move(part));
  }
  CF_THROW_UNLESS(!surface.empty(), "ObjectSdf: every triangle is inside the shapes' union (no closed surface)");
  CollisionWorld distance(RobotModel{});
  const int object = distance.AddObject("o", surface, Eigen::Isometry3d::Identity());
  values_.resize(static_cast<std::size_t>(n_.prod()));
  for (int x = 0; x < n_.x(); ++x)
    for (int y = 0; y < n_.y(); ++y)
      for (int z = 0; z < n_.z(); ++z) {
        const Eigen::Vector3d p = origin_ + h_ * Eigen::Vector3d(x, y, z);
        // FCL gives the distance to a mesh's surface (inside or not) and 0 inside a
        // primitive. Inside a primitive the depth is its own, exactly (the deepest of those
        // that hold the point: a lower bound where they overlap); else inside a mesh by ray
        // parity with every triangle counted. (One first-hit ray after another counted two
        // parts' shared face once: every grid point behind the sprayer's nozzle along that
        // ray was "inside", a beam 6 cm deep out of the back of the sprayer.)
        double d = distance.DistanceToObject(p, object);
        double depth = 0;
        for (const Primitive& s : primitives) depth = std::max(depth, -PrimitiveSignedDistance(s.kind, s.half, s.X_SB * p));
        if (depth > 0) {
          d = -depth;
        } else {
          for (std::size_t m = 0; m < meshes.size(); ++m)
            if (InsideMesh(*meshes[m], p, far)) {
              d = -d;
              break;
            }
        }
        values_[static_cast<std::size_t>((x * n_.y() + y) * n_.z() + z)] = static_cast<float>(d);
      }
  // The field's steepest step along each axis bounds that axis's derivative of the trilinear
  // interpolant, so their norm bounds its slope; beyond the grid the distance to it adds 1.
  Eigen::Vector3d steepest = Eigen::Vector3d::Zero();
  for (int x = 0; x < n_.x(); ++x)
    for (int y = 0; y < n_.y(); ++y)
      for (int z = 0; z < n_.z(); ++z) {
        const double v = At(x, y, z);
        if (x + 1 < n_.x()) steepest.x() = std::max(steepest.x(), std::abs(At(x + 1, y, z) - v));
        if (y + 1 < n_.y()) steepest.y() = std::max(steepest.y(), std::abs(At(x, y + 1, z) - v));
        if (z + 1 < n_.z()) steepest.z() = std::max(steepest.z(), std::abs(At(x, y, z + 1) - v));
      }
  lipschitz_ = steepest.norm() / h_ + 1.0;
}

double ObjectSdf::Distance(const Eigen::Vector3d& p_O, Eigen::Vector3d* gradient) const {
  if (!p_O.allFinite()) {  // no cell to look up (casting NaN to an index is undefined)
    if (gradient != nullptr) gradient->setZero();
    return std::numeric_limits<double>::quiet_NaN();
  }
  const Eigen::Vector3d g = (p_O - origin_) / h_;
  const Eigen::Vector3d hi = (n_.cast<double>().array() - 1.0 - 1e-9).matrix();
  const Eigen::Vector3d c = g.cwiseMax(Eigen::Vector3d::Zero()).cwiseMin(hi);
  const double outside = (g - c).norm() * h_;  // distance beyond the grid box
  const Eigen::Vector3i i = c.array().floor().cast<int>();
  const Eigen::Vector3d f = c - i.cast<double>();
  double v[2][2][2];
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (int d = 0; d < 2; ++d) v[a][b][d] = At(i.x() + a, i.y() + b, i.z() + d);
  auto lerp = [](double a, double b, double t) { return a + (b - a) * t; };
  const double c00 = lerp(v[0][0][0], v[1][0][0], f.x()), c10 = lerp(v[0][1][0], v[1][1][0], f.x());
  const double c01 = lerp(v[0][0][1], v[1][0][1], f.x()), c11 = lerp(v[0][1][1], v[1][1][1], f.x());
  const double c0 = lerp(c00, c10, f.y()), c1 = lerp(c01, c11, f.y());
  const double value = lerp(c0, c1, f.z());
  if (gradient != nullptr) {
    const double dx = lerp(lerp(v[1][0][0] - v[0][0][0], v[1][1][0] - v[0][1][0], f.y()),
                           lerp(v[1][0][1] - v[0][0][1], v[1][1][1] - v[0][1][1], f.y()), f.z());
    const double dy = lerp(lerp(v[0][1][0] - v[0][0][0], v[1][1][0] - v[1][0][0], f.x()),
                           lerp(v[0][1][1] - v[0][0][1], v[1][1][1] - v[1][0][1], f.x()), f.z());
    const double dz = lerp(c01 - c00, c11 - c10, f.y());
    *gradient = Eigen::Vector3d(dx, dy, dz) / h_;
    if (outside > 0) *gradient = (g - c).normalized();
  }
  return value + outside;
}

}  // namespace contactfusion::scene
