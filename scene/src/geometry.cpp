#include "contactfusion/scene/geometry.hpp"

namespace contactfusion::scene {

Eigen::AlignedBox3d TriangleMesh::Bounds() const {
  Eigen::AlignedBox3d box;
  for (const auto& v : vertices) box.extend(v);
  if (box.isEmpty()) box = Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  return box;
}

Geometry Geometry::Box(const Eigen::Vector3d& size) {
  Geometry g;
  g.kind = Kind::kBox;
  g.size = size;
  return g;
}

Geometry Geometry::Cylinder(double radius, double length) {
  Geometry g;
  g.kind = Kind::kCylinder;
  g.radius = radius;
  g.length = length;
  return g;
}

Geometry Geometry::Sphere(double radius) {
  Geometry g;
  g.kind = Kind::kSphere;
  g.radius = radius;
  return g;
}

Geometry Geometry::Mesh(std::shared_ptr<const TriangleMesh> mesh, std::string path) {
  Geometry g;
  g.kind = Kind::kMesh;
  g.mesh = std::move(mesh);
  g.mesh_path = std::move(path);
  return g;
}

Eigen::AlignedBox3d Geometry::Bounds() const {
  switch (kind) {
    case Kind::kBox: return Eigen::AlignedBox3d(-size / 2, size / 2);
    case Kind::kCylinder: {
      const Eigen::Vector3d h(radius, radius, length / 2);
      return Eigen::AlignedBox3d(-h, h);
    }
    case Kind::kSphere: return Eigen::AlignedBox3d(Eigen::Vector3d::Constant(-radius), Eigen::Vector3d::Constant(radius));
    case Kind::kMesh: return mesh ? mesh->Bounds() : Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  }
  return {};
}

const char* Geometry::KindName() const {
  switch (kind) {
    case Kind::kBox: return "box";
    case Kind::kCylinder: return "cylinder";
    case Kind::kSphere: return "sphere";
    case Kind::kMesh: return "mesh";
  }
  return "?";
}

Eigen::AlignedBox3d Bounds(const std::vector<PlacedGeometry>& shapes) {
  Eigen::AlignedBox3d box;
  for (const PlacedGeometry& s : shapes) {
    const Eigen::AlignedBox3d b = s.geometry.Bounds();
    for (int c = 0; c < 8; ++c) box.extend(s.X_BS * b.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
  }
  return box;
}

}  // namespace contactfusion::scene
