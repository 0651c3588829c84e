#include "contactfusion/scene/ray_caster.hpp"

#include <btBulletCollisionCommon.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btPointCollector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "contactfusion/common/error.hpp"

static_assert(sizeof(btScalar) == 8, "Bullet must be the double-precision build (bullet-float64)");

namespace contactfusion::scene {
namespace {

constexpr btScalar kMargin = 1e-4;  // Bullet's 4 cm default would shift every hit (scene/README.md "Pitfalls")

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
  int primitive{-1};  // index into Impl::primitives; −1 for a mesh
};

// Bullet casts rays at convex shapes by a GJK-based sweep of a point (~2 µs per shape hit);
// boxes, cylinders and spheres have closed-form intersections, exact and ~50× cheaper. So
// primitives are cast here, meshes (BVH) by Bullet; the primitives stay in Bullet's world
// in their own filter group for the GJK distance queries.
constexpr int kMeshGroup = 1, kPrimitiveGroup = 2;

struct Primitive {
  Geometry::Kind kind;
  Eigen::Vector3d half;  // box: half sizes; cylinder: (r, r, half length); sphere: (r, r, r)
  Eigen::Isometry3d X_SW{Eigen::Isometry3d::Identity()};
  Eigen::Matrix3d R_WS{Eigen::Matrix3d::Identity()};
  Eigen::Vector3d c_W{Eigen::Vector3d::Zero()};  // bounding sphere
  double radius{0};
  BodyRef body;
};

// Smallest t in [0, 1] where from + t·(to − from) enters the primitive (shape frame), and the
// outward normal there; false when the segment misses it or starts inside it.
bool Intersect(const Primitive& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double* t_out, Eigen::Vector3d* n_out) {
  double best = 2.0;
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  auto consider = [&](double t, const Eigen::Vector3d& normal) {
    if (t >= 0 && t <= 1 && t < best) {
      best = t;
      n = normal;
    }
  };
  switch (p.kind) {
    case Geometry::Kind::kBox: {
      double t0 = -std::numeric_limits<double>::infinity(), t1 = std::numeric_limits<double>::infinity();
      int axis = -1;
      for (int i = 0; i < 3; ++i) {
        if (std::abs(d[i]) < 1e-15) {
          if (std::abs(o[i]) > p.half[i]) return false;
          continue;
        }
        double a = (-p.half[i] - o[i]) / d[i], b = (p.half[i] - o[i]) / d[i];
        if (a > b) std::swap(a, b);
        if (a > t0) {
          t0 = a;
          axis = i;
        }
        t1 = std::min(t1, b);
      }
      if (axis < 0 || t0 > t1 || t0 < 0) return false;
      Eigen::Vector3d normal = Eigen::Vector3d::Zero();
      normal[axis] = d[axis] > 0 ? -1.0 : 1.0;
      consider(t0, normal);
      break;
    }
    case Geometry::Kind::kSphere: {
      const double r = p.half.x(), a = d.squaredNorm(), b = o.dot(d), c = o.squaredNorm() - r * r;
      const double disc = b * b - a * c;
      if (c < 0 || disc < 0) return false;
      const double t = (-b - std::sqrt(disc)) / a;
      consider(t, (o + t * d) / r);
      break;
    }
    case Geometry::Kind::kCylinder: {
      const double r = p.half.x(), h = p.half.z();
      if (o.head<2>().squaredNorm() <= r * r && std::abs(o.z()) <= h) return false;  // inside
      const double a = d.head<2>().squaredNorm(), b = o.head<2>().dot(d.head<2>()), c = o.head<2>().squaredNorm() - r * r;
      if (a > 1e-15) {
        const double disc = b * b - a * c;
        if (disc >= 0) {
          const double t = (-b - std::sqrt(disc)) / a;
          const Eigen::Vector3d q = o + t * d;
          if (std::abs(q.z()) <= h) consider(t, Eigen::Vector3d(q.x(), q.y(), 0) / r);
        }
      }
      if (std::abs(d.z()) > 1e-15)
        for (double cap : {-h, h}) {
          const double t = (cap - o.z()) / d.z();
          const Eigen::Vector3d q = o + t * d;
          if (q.head<2>().squaredNorm() <= r * r && (cap > 0 ? d.z() < 0 : d.z() > 0)) consider(t, Eigen::Vector3d(0, 0, cap > 0 ? 1 : -1));
        }
      break;
    }
    case Geometry::Kind::kMesh: return false;
  }
  if (best > 1) return false;
  *t_out = best;
  *n_out = n;
  return true;
}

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
  std::vector<Primitive> primitives;
  bool has_meshes{false};

  void Place(Body* b, const Eigen::Isometry3d& X_WS) {
    b->object->setWorldTransform(Bt(X_WS));
    world.updateSingleAabb(b->object.get());
    if (b->primitive < 0) return;
    Primitive& p = primitives[static_cast<std::size_t>(b->primitive)];
    p.X_SW = X_WS.inverse();
    p.R_WS = X_WS.linear();
    p.c_W = X_WS.translation();
  }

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
    const Geometry& g = s.geometry;
    if (g.kind == Geometry::Kind::kMesh) {
      world.addCollisionObject(b.object.get(), kMeshGroup, kMeshGroup);
      has_meshes = true;
    } else {
      world.addCollisionObject(b.object.get(), kPrimitiveGroup, kPrimitiveGroup);
      Primitive p;
      p.kind = g.kind;
      p.half = HalfExtents(g);
      p.radius = p.half.norm();
      p.body = {kind, index};
      b.primitive = static_cast<int>(primitives.size());
      primitives.push_back(p);
    }
    Place(&b, X_WB * s.X_BS);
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
  for (auto& b : impl_->objects.at(object)) impl_->Place(&b, X_WO * b.X_BS);
}

void RayCaster::SetRobotPoses(const KinematicsData& data) {
  for (std::size_t l = 0; l < impl_->links.size(); ++l)
    for (auto& b : impl_->links[l]) impl_->Place(&b, data.X_WL[l] * b.X_BS);
}

namespace {

// The nearest hit of the segment among `primitives[i]` for i in `candidates` (all when null),
// in their order, closer than `hit` already is.
void CastPrimitives(const std::vector<Primitive>& primitives, const std::vector<int>* candidates, const Eigen::Vector3d& from_W,
                    const Eigen::Vector3d& to_W, RayHit* hit) {
  const Eigen::Vector3d d_W = to_W - from_W;
  const double len2 = d_W.squaredNorm();
  if (len2 <= 0) return;
  const std::size_t n = candidates ? candidates->size() : primitives.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Primitive& p = primitives[candidates ? static_cast<std::size_t>((*candidates)[k]) : k];
    // Bounding sphere first: the segment's closest approach to its centre.
    const double s = std::clamp((p.c_W - from_W).dot(d_W) / len2, 0.0, hit->fraction);
    if ((from_W + s * d_W - p.c_W).squaredNorm() > p.radius * p.radius) continue;
    double t;
    Eigen::Vector3d n_S;
    if (!Intersect(p, p.X_SW * from_W, p.X_SW.linear() * d_W, &t, &n_S) || t >= hit->fraction) continue;
    hit->hit = true;
    hit->fraction = t;
    hit->p_W = from_W + t * d_W;
    hit->n_W = (p.R_WS * n_S).normalized();
    hit->body = p.body;
  }
}

}  // namespace

RayHit RayCaster::Cast(const Eigen::Vector3d& from_W, const Eigen::Vector3d& to_W) const {
  RayHit hit;
  if (impl_->has_meshes) {
    btCollisionWorld::ClosestRayResultCallback cb(Bt(from_W), Bt(to_W));
    cb.m_collisionFilterGroup = kMeshGroup;
    cb.m_collisionFilterMask = kMeshGroup;
    impl_->world.rayTest(Bt(from_W), Bt(to_W), cb);
    if (cb.hasHit()) {
      hit.hit = true;
      hit.fraction = cb.m_closestHitFraction;
      hit.p_W = Eig(cb.m_hitPointWorld);
      hit.n_W = Eig(cb.m_hitNormalWorld).normalized();
      hit.body.kind = static_cast<BodyRef::Kind>(cb.m_collisionObject->getUserIndex());
      hit.body.index = cb.m_collisionObject->getUserIndex2();
    }
  }
  CastPrimitives(impl_->primitives, nullptr, from_W, to_W, &hit);
  return hit;
}

int RayCaster::MeshCrossings(const Eigen::Vector3d& from_W, const Eigen::Vector3d& to_W) const {
  if (!impl_->has_meshes) return 0;
  // Every triangle the segment crosses, each once (Bullet reports each; the closest-hit
  // callback would keep one of two coincident faces).
  btCollisionWorld::AllHitsRayResultCallback cb(Bt(from_W), Bt(to_W));
  cb.m_collisionFilterGroup = kMeshGroup;
  cb.m_collisionFilterMask = kMeshGroup;
  impl_->world.rayTest(Bt(from_W), Bt(to_W), cb);
  return cb.m_hitFractions.size();
}

void RayCaster::CastBatch(const std::vector<Ray>& rays, std::vector<RayHit>* hits) const {
  hits->resize(rays.size());
  const std::vector<Primitive>& primitives = impl_->primitives;
  const bool one_origin = !rays.empty() && std::all_of(rays.begin(), rays.end(), [&](const Ray& r) { return r.from_W == rays.front().from_W; });
  if (!one_origin) {
    for (std::size_t i = 0; i < rays.size(); ++i) (*hits)[i] = Cast(rays[i].from_W, rays[i].to_W);
    return;
  }
  // A camera's rays: neighbours in the list point nearly the same way, so each block of them
  // tests only the primitives whose bounding sphere its cone of directions can reach (the
  // same hits, in the same order, as Cast: the culling is conservative).
  constexpr std::size_t kBlock = 32;
  const Eigen::Vector3d o = rays.front().from_W;
  std::vector<double> angle(primitives.size()), half(primitives.size());
  std::vector<bool> around(primitives.size());
  for (std::size_t p = 0; p < primitives.size(); ++p) {
    const Eigen::Vector3d v = primitives[p].c_W - o;
    const double d = v.norm();
    around[p] = d <= primitives[p].radius * (1 + 1e-9) + 1e-12;  // the origin inside its sphere
    half[p] = around[p] ? M_PI : std::asin(std::min(1.0, primitives[p].radius / d));
  }
  std::vector<int> candidates;
  candidates.reserve(primitives.size());
  for (std::size_t b = 0; b < rays.size(); b += kBlock) {
    const std::size_t e = std::min(rays.size(), b + kBlock);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::size_t i = b; i < e; ++i) mean += (rays[i].to_W - o).normalized();
    double spread = M_PI;  // a degenerate block tests everything
    if (mean.norm() > 1e-9) {
      mean.normalize();
      double cos_min = 1.0;
      for (std::size_t i = b; i < e; ++i) cos_min = std::min(cos_min, mean.dot((rays[i].to_W - o).normalized()));
      spread = std::acos(std::clamp(cos_min, -1.0, 1.0));
    }
    candidates.clear();
    for (std::size_t p = 0; p < primitives.size(); ++p) {
      if (!around[p]) {
        const Eigen::Vector3d v = (primitives[p].c_W - o).normalized();
        angle[p] = std::acos(std::clamp(mean.dot(v), -1.0, 1.0));
        if (angle[p] > half[p] + spread + 1e-6) continue;  // no ray of the block comes near it
      }
      candidates.push_back(static_cast<int>(p));
    }
    for (std::size_t i = b; i < e; ++i) {
      if (impl_->has_meshes) {
        (*hits)[i] = Cast(rays[i].from_W, rays[i].to_W);
        continue;
      }
      RayHit hit;
      CastPrimitives(primitives, &candidates, rays[i].from_W, rays[i].to_W, &hit);
      (*hits)[i] = hit;
    }
  }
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
