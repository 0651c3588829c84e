#include "contactfusion/scene/ray_caster.hpp"

#include <btBulletCollisionCommon.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btPointCollector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>

#include <algorithm>
#include <limits>

#include "contactfusion/common/error.hpp"

static_assert(sizeof(btScalar) == 8, "Bullet must be the double-precision build (bullet-float64)");

namespace contactfusion::scene {
namespace {

constexpr btScalar kMargin = 1e-4;  // Bullet's 4 cm default would shift every hit (PITFALLS.md)

btVector3 Bt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
Eigen::Vector3d Eig(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

btTransform Bt(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d& R = X.linear();
  btMatrix3x3 basis(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2));
  return btTransform(basis, Bt(Eigen::Vector3d(X.translation())));
}

struct Body {
  std::unique_ptr<btCollisionObject> object;
  Eigen::Isometry3d X_BS;
};

}  // namespace

struct RayCaster::Impl {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btCollisionWorld world{&dispatcher, &broadphase, &config};
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btTriangleMesh>> triangle_meshes;
  std::vector<std::vector<Body>> links;
  std::vector<std::vector<Body>> objects;

  btCollisionShape* MakeShape(const Geometry& g) {
    std::unique_ptr<btCollisionShape> shape;
    switch (g.kind) {
      case Geometry::Kind::kBox: shape = std::make_unique<btBoxShape>(Bt(Eigen::Vector3d(g.size / 2))); break;
      case Geometry::Kind::kCylinder:
        shape = std::make_unique<btCylinderShapeZ>(btVector3(g.radius, g.radius, g.length / 2));
        break;
      case Geometry::Kind::kSphere: shape = std::make_unique<btSphereShape>(g.radius); break;
      case Geometry::Kind::kMesh: {
        auto mesh = std::make_unique<btTriangleMesh>(/*use32bitIndices=*/true, /*use4componentVertices=*/false);
        for (const auto& t : g.mesh->triangles)
          mesh->addTriangle(Bt(g.mesh->vertices[t[0]]), Bt(g.mesh->vertices[t[1]]), Bt(g.mesh->vertices[t[2]]));
        shape = std::make_unique<btBvhTriangleMeshShape>(mesh.get(), /*useQuantizedAabbCompression=*/true);
        triangle_meshes.push_back(std::move(mesh));
        break;
      }
    }
    if (g.kind != Geometry::Kind::kMesh && g.kind != Geometry::Kind::kSphere) shape->setMargin(kMargin);
    shapes.push_back(std::move(shape));
    return shapes.back().get();
  }

  Body MakeBody(const PlacedGeometry& s, const Eigen::Isometry3d& X_WB, BodyRef::Kind kind, int index) {
    Body b;
    b.object = std::make_unique<btCollisionObject>();
    b.object->setCollisionShape(MakeShape(s.geometry));
    b.object->setWorldTransform(Bt(X_WB * s.X_BS));
    b.object->setUserIndex(static_cast<int>(kind));
    b.object->setUserIndex2(index);
    b.X_BS = s.X_BS;
    world.addCollisionObject(b.object.get());
    return b;
  }
};

RayCaster::RayCaster() : impl_(std::make_unique<Impl>()) {}

RayCaster::~RayCaster() {
  for (auto* group : {&impl_->links, &impl_->objects})
    for (auto& bodies : *group)
      for (auto& b : bodies) impl_->world.removeCollisionObject(b.object.get());
}

void RayCaster::AddRobot(const RobotModel& model, bool visual, const std::vector<int>* links) {
  CF_THROW_UNLESS(impl_->links.empty(), "RayCaster: a robot was added already");
  impl_->links.resize(model.links().size());
  for (std::size_t l = 0; l < model.links().size(); ++l) {
    if (links != nullptr && std::find(links->begin(), links->end(), static_cast<int>(l)) == links->end()) continue;
    for (const auto& s : visual ? model.links()[l].visuals : model.links()[l].collisions)
      impl_->links[l].push_back(impl_->MakeBody(s, Eigen::Isometry3d::Identity(), BodyRef::Kind::kLink, static_cast<int>(l)));
  }
}

int RayCaster::AddObject(const std::string& name, const std::vector<PlacedGeometry>& shapes, const Eigen::Isometry3d& X_WO) {
  CF_THROW_UNLESS(!shapes.empty(), "RayCaster: object '", name, "' has no shapes");
  const int index = static_cast<int>(impl_->objects.size());
  impl_->objects.emplace_back();
  for (const auto& s : shapes) impl_->objects.back().push_back(impl_->MakeBody(s, X_WO, BodyRef::Kind::kObject, index));
  return index;
}

void RayCaster::SetObjectPose(int object, const Eigen::Isometry3d& X_WO) {
  for (auto& b : impl_->objects.at(object)) {
    b.object->setWorldTransform(Bt(X_WO * b.X_BS));
    impl_->world.updateSingleAabb(b.object.get());
  }
}

void RayCaster::SetRobotPoses(const KinematicsData& data) {
  for (std::size_t l = 0; l < impl_->links.size(); ++l)
    for (auto& b : impl_->links[l]) {
      b.object->setWorldTransform(Bt(data.X_WL[l] * b.X_BS));
      impl_->world.updateSingleAabb(b.object.get());
    }
}

RayHit RayCaster::Cast(const Eigen::Vector3d& from_W, const Eigen::Vector3d& to_W) const {
  btCollisionWorld::ClosestRayResultCallback cb(Bt(from_W), Bt(to_W));
  impl_->world.rayTest(Bt(from_W), Bt(to_W), cb);
  RayHit hit;
  if (!cb.hasHit()) return hit;
  hit.hit = true;
  hit.fraction = cb.m_closestHitFraction;
  hit.p_W = Eig(cb.m_hitPointWorld);
  hit.n_W = Eig(cb.m_hitNormalWorld).normalized();
  hit.body.kind = static_cast<BodyRef::Kind>(cb.m_collisionObject->getUserIndex());
  hit.body.index = cb.m_collisionObject->getUserIndex2();
  return hit;
}

void RayCaster::CastBatch(const std::vector<Ray>& rays, std::vector<RayHit>* hits) const {
  hits->resize(rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i) (*hits)[i] = Cast(rays[i].from_W, rays[i].to_W);
}

double RayCaster::SphereConvexDistance(double radius, const Eigen::Vector3d& c_W, int object) const {
  btSphereShape sphere(radius);
  double best = std::numeric_limits<double>::infinity();
  for (const auto& b : impl_->objects.at(object)) {
    auto* convex = dynamic_cast<const btConvexShape*>(b.object->getCollisionShape());
    CF_THROW_UNLESS(convex != nullptr, "SphereConvexDistance: object ", object, " is not convex");
    btVoronoiSimplexSolver simplex;
    btGjkEpaPenetrationDepthSolver epa;
    btGjkPairDetector gjk(&sphere, convex, &simplex, &epa);
    btGjkPairDetector::ClosestPointInput input;
    input.m_transformA = btTransform(btMatrix3x3::getIdentity(), Bt(c_W));
    input.m_transformB = b.object->getWorldTransform();
    btPointCollector out;
    gjk.getClosestPoints(input, out, nullptr);
    if (out.m_hasResult) best = std::min(best, static_cast<double>(out.m_distance));
  }
  return best;
}

}  // namespace contactfusion::scene
