#pragma once
/// @file
/// Geometry of robot links and objects: primitives and triangle meshes, in their own frame
/// (metres).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace contactfusion::scene {

/// A triangle mesh in its own frame (m). Triangles index `vertices`, counter-clockwise seen
/// from outside where the source file is consistent.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;

  /// Axis-aligned bounds; both zero for an empty mesh.
  Eigen::AlignedBox3d Bounds() const;
};

/// One shape: a box (full extents `size`), a cylinder along z (`radius`, `length`), a sphere
/// (`radius`) or a mesh (scaled by `scale` when loaded).
struct Geometry {
  enum class Kind { kBox, kCylinder, kSphere, kMesh };
  Kind kind{Kind::kBox};
  Eigen::Vector3d size{Eigen::Vector3d::Zero()};  ///< box: full extents (m)
  double radius{0.0};                             ///< cylinder, sphere (m)
  double length{0.0};                             ///< cylinder (m)
  std::shared_ptr<const TriangleMesh> mesh;       ///< mesh, already scaled
  std::string mesh_uri;                           ///< mesh: as written in the model
  std::string mesh_path;                          ///< mesh: the file it was loaded from
  Eigen::Vector3d scale{Eigen::Vector3d::Ones()};  ///< mesh: applied at load

  static Geometry Box(const Eigen::Vector3d& size);
  static Geometry Cylinder(double radius, double length);
  static Geometry Sphere(double radius);
  static Geometry Mesh(std::shared_ptr<const TriangleMesh> mesh, std::string path = {});

  /// Bounds in the shape's own frame.
  Eigen::AlignedBox3d Bounds() const;
  const char* KindName() const;
};

/// A shape placed in a body frame: X_BS is the pose of the shape S in the body B.
struct PlacedGeometry {
  Geometry geometry;
  Eigen::Isometry3d X_BS{Eigen::Isometry3d::Identity()};
};

/// The body-frame box holding every shape (empty for no shapes).
Eigen::AlignedBox3d Bounds(const std::vector<PlacedGeometry>& shapes);

/// A primitive's half extents in its own frame: box, half its size; cylinder (r, r, length/2);
/// sphere, its radius on each axis. @pre not a mesh.
inline Eigen::Vector3d HalfExtents(const Geometry& g) {
  switch (g.kind) {
    case Geometry::Kind::kBox: return g.size / 2;
    case Geometry::Kind::kCylinder: return Eigen::Vector3d(g.radius, g.radius, g.length / 2);
    case Geometry::Kind::kSphere:
    case Geometry::Kind::kMesh: break;
  }
  return Eigen::Vector3d::Constant(g.radius);
}

/// Exact signed distance of p_S (the shape's own frame) to a primitive of these half extents
/// (HalfExtents): negative inside, minus the depth. Inline: the sphere model's hot path.
inline double PrimitiveSignedDistance(Geometry::Kind kind, const Eigen::Vector3d& half, const Eigen::Vector3d& p_S) {
  switch (kind) {
    case Geometry::Kind::kBox: {
      const Eigen::Vector3d q = p_S.cwiseAbs() - half;
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case Geometry::Kind::kCylinder: {
      const Eigen::Vector2d q(p_S.head<2>().norm() - half.x(), std::abs(p_S.z()) - half.z());
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case Geometry::Kind::kSphere: return p_S.norm() - half.x();
    case Geometry::Kind::kMesh: break;
  }
  return 0.0;
}

/// The cross-product matrix: Skew(a) b = a × b.
inline Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

}  // namespace contactfusion::scene
