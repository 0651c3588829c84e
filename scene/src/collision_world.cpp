#include "contactfusion/scene/collision_world.hpp"

#include <fcl/fcl.h>

#include <algorithm>
#include <limits>
#include <map>
#include <tuple>

#include "contactfusion/common/error.hpp"

namespace contactfusion::scene {
namespace {

using fcl::CollisionObjectd;

// Who an FCL object belongs to; stored as the object's user data.
struct Owner {
  bool is_link;
  int index;  // link or object index
};

fcl::Transform3d ToFcl(const Eigen::Isometry3d& X) {
  fcl::Transform3d T = fcl::Transform3d::Identity();
  T.linear() = X.linear();
  T.translation() = X.translation();
  return T;
}

std::shared_ptr<fcl::CollisionGeometryd> MakeShape(
    const Geometry& g, std::map<const TriangleMesh*, std::shared_ptr<fcl::CollisionGeometryd>>* meshes) {
  switch (g.kind) {
    case Geometry::Kind::kBox: return std::make_shared<fcl::Boxd>(g.size.x(), g.size.y(), g.size.z());
    case Geometry::Kind::kCylinder: return std::make_shared<fcl::Cylinderd>(g.radius, g.length);
    case Geometry::Kind::kSphere: return std::make_shared<fcl::Sphered>(g.radius);
    case Geometry::Kind::kMesh: {
      auto it = meshes->find(g.mesh.get());
      if (it != meshes->end()) return it->second;
      auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
      std::vector<fcl::Vector3d> points(g.mesh->vertices.begin(), g.mesh->vertices.end());
      std::vector<fcl::Triangle> triangles;
      triangles.reserve(g.mesh->triangles.size());
      for (const auto& t : g.mesh->triangles) triangles.emplace_back(t[0], t[1], t[2]);
      bvh->beginModel(static_cast<int>(triangles.size()), static_cast<int>(points.size()));
      bvh->addSubModel(points, triangles);
      bvh->endModel();
      bvh->computeLocalAABB();
      (*meshes)[g.mesh.get()] = bvh;
      return bvh;
    }
  }
  return nullptr;
}

struct ShapeInstance {
  std::unique_ptr<CollisionObjectd> object;
  Eigen::Isometry3d X_BS;  // shape in its body (link or object)
};

}  // namespace

struct CollisionWorld::Impl {
  const RobotModel* model = nullptr;
  std::map<const TriangleMesh*, std::shared_ptr<fcl::CollisionGeometryd>> meshes;
  std::vector<std::vector<ShapeInstance>> link_shapes;
  struct Object {
    std::string name;
    bool environment;
    Eigen::Isometry3d X_WO;
    std::vector<ShapeInstance> shapes;
  };
  std::vector<Object> objects;
  std::vector<std::unique_ptr<Owner>> owner_storage;
  fcl::DynamicAABBTreeCollisionManagerd robot_manager;
  fcl::DynamicAABBTreeCollisionManagerd object_manager;
  std::set<std::pair<int, int>> allowed;
  std::shared_ptr<fcl::Sphered> probe = std::make_shared<fcl::Sphered>(1e-9);

  Owner* NewOwner(bool is_link, int index) {
    owner_storage.push_back(std::make_unique<Owner>(Owner{is_link, index}));
    return owner_storage.back().get();
  }

  static double ShapeDistance(const ShapeInstance& a, const ShapeInstance& b, fcl::DistanceResultd* out) {
    fcl::DistanceRequestd request(/*enable_nearest_points=*/true);
    fcl::DistanceResultd result;  // a result keeps its minimum across calls: a fresh one per query
    fcl::distance(a.object.get(), b.object.get(), request, result);
    if (out) *out = result;
    return std::max(0.0, result.min_distance);
  }
};

CollisionWorld::CollisionWorld(const RobotModel& model) : impl_(std::make_unique<Impl>()) {
  impl_->model = &model;
  impl_->link_shapes.resize(model.links().size());
  for (std::size_t l = 0; l < model.links().size(); ++l) {
    Owner* owner = impl_->NewOwner(true, static_cast<int>(l));
    for (const PlacedGeometry& s : model.links()[l].collisions) {
      ShapeInstance inst;
      inst.object = std::make_unique<CollisionObjectd>(MakeShape(s.geometry, &impl_->meshes), ToFcl(s.X_BS));
      inst.object->setUserData(owner);
      inst.X_BS = s.X_BS;
      impl_->robot_manager.registerObject(inst.object.get());
      impl_->link_shapes[l].push_back(std::move(inst));
    }
  }
  impl_->robot_manager.setup();
  impl_->object_manager.setup();
}

CollisionWorld::~CollisionWorld() = default;

int CollisionWorld::AddObject(const std::string& name, const std::vector<PlacedGeometry>& shapes,
                              const Eigen::Isometry3d& X_WO, bool environment) {
  CF_THROW_UNLESS(!shapes.empty(), "CollisionWorld: object '", name, "' has no shapes");
  const int index = static_cast<int>(impl_->objects.size());
  Owner* owner = impl_->NewOwner(false, index);
  Impl::Object obj{name, environment, X_WO, {}};
  for (const PlacedGeometry& s : shapes) {
    ShapeInstance inst;
    inst.object = std::make_unique<CollisionObjectd>(MakeShape(s.geometry, &impl_->meshes), ToFcl(X_WO * s.X_BS));
    inst.object->setUserData(owner);
    inst.X_BS = s.X_BS;
    impl_->object_manager.registerObject(inst.object.get());
    obj.shapes.push_back(std::move(inst));
  }
  impl_->objects.push_back(std::move(obj));
  impl_->object_manager.setup();
  return index;
}

void CollisionWorld::SetObjectPose(int object, const Eigen::Isometry3d& X_WO) {
  auto& obj = impl_->objects.at(object);
  obj.X_WO = X_WO;
  for (auto& s : obj.shapes) {
    s.object->setTransform(ToFcl(X_WO * s.X_BS));
    s.object->computeAABB();
  }
  impl_->object_manager.update();
}

void CollisionWorld::SetRobotPoses(const KinematicsData& data) {
  for (std::size_t l = 0; l < impl_->link_shapes.size(); ++l)
    for (auto& s : impl_->link_shapes[l]) {
      s.object->setTransform(ToFcl(data.X_WL[l] * s.X_BS));
      s.object->computeAABB();
    }
  impl_->robot_manager.update();
}

int CollisionWorld::num_objects() const { return static_cast<int>(impl_->objects.size()); }
const std::string& CollisionWorld::object_name(int object) const { return impl_->objects.at(object).name; }
bool CollisionWorld::is_environment(int object) const { return impl_->objects.at(object).environment; }
const Eigen::Isometry3d& CollisionWorld::object_pose(int object) const { return impl_->objects.at(object).X_WO; }

void CollisionWorld::RobotContacts(const ContactRequest& request, ContactResult* result) const {
  result->contacts.clear();
  struct Data {
    const ContactRequest* request;
    ContactResult* result;
  } data{&request, result};
  auto callback = [](CollisionObjectd* o1, CollisionObjectd* o2, void* cdata) -> bool {
    auto* d = static_cast<Data*>(cdata);
    const auto* a = static_cast<const Owner*>(o1->getUserData());
    const auto* b = static_cast<const Owner*>(o2->getUserData());
    if (a->is_link == b->is_link) return false;
    const bool link_first = a->is_link;
    fcl::CollisionRequestd req(static_cast<std::size_t>(d->request->max_contacts_per_pair), /*enable_contact=*/true);
    fcl::CollisionResultd res;
    fcl::collide(o1, o2, req, res);
    std::vector<fcl::Contactd> contacts;
    res.getContacts(contacts);
    for (const auto& c : contacts) {
      ContactPoint p;
      p.p_W = c.pos;
      // FCL's normal points from o1 to o2; report it from the object towards the link.
      p.n_W = (link_first ? -c.normal : c.normal).normalized();
      p.depth = std::max(0.0, c.penetration_depth);
      p.link = link_first ? a->index : b->index;
      p.object = link_first ? b->index : a->index;
      d->result->contacts.push_back(p);
    }
    return false;
  };
  impl_->robot_manager.collide(&impl_->object_manager, &data, callback);
  std::stable_sort(result->contacts.begin(), result->contacts.end(), [](const ContactPoint& x, const ContactPoint& y) {
    return std::tie(x.link, x.object) < std::tie(y.link, y.object);
  });
}

PairDistance CollisionWorld::LinkObjectDistance(int link, int object) const {
  PairDistance best;
  best.link = link;
  best.object = object;
  best.distance = std::numeric_limits<double>::infinity();
  for (const auto& ls : impl_->link_shapes.at(link))
    for (const auto& os : impl_->objects.at(object).shapes) {
      fcl::DistanceResultd r;
      const double d = Impl::ShapeDistance(ls, os, &r);
      if (d < best.distance) {
        best.distance = d;
        best.p_link_W = r.nearest_points[0];
        best.p_object_W = r.nearest_points[1];
      }
    }
  return best;
}

std::vector<PairDistance> CollisionWorld::Distances() const {
  std::vector<PairDistance> out;
  for (std::size_t l = 0; l < impl_->link_shapes.size(); ++l) {
    if (impl_->link_shapes[l].empty()) continue;
    for (int o = 0; o < num_objects(); ++o) out.push_back(LinkObjectDistance(static_cast<int>(l), o));
  }
  return out;
}

double CollisionWorld::DistanceToRobot(const Eigen::Vector3d& p_W, int* link) const {
  CollisionObjectd probe(impl_->probe, ToFcl(Eigen::Isometry3d(Eigen::Translation3d(p_W))));
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t l = 0; l < impl_->link_shapes.size(); ++l)
    for (const auto& s : impl_->link_shapes[l]) {
      fcl::DistanceRequestd req;
      fcl::DistanceResultd res;
      fcl::distance(&probe, s.object.get(), req, res);
      const double d = std::max(0.0, res.min_distance);
      if (d < best) {
        best = d;
        if (link) *link = static_cast<int>(l);
      }
    }
  return best;
}

double CollisionWorld::DistanceToObject(const Eigen::Vector3d& p_W, int object, double max_distance) const {
  double best = std::numeric_limits<double>::infinity();
  // The distance to a shape's world box bounds the exact distance from below: a shape whose
  // box is farther than max_distance needs no FCL query (which allocates, and costs µs).
  const auto& shapes = impl_->objects.at(object).shapes;
  bool all_far = true;
  for (const auto& s : shapes) {
    const fcl::AABBd& box = s.object->getAABB();
    const Eigen::Vector3d outside = (box.min_ - p_W).cwiseMax(p_W - box.max_).cwiseMax(0.0);
    const double lower_bound = outside.norm();
    if (lower_bound <= max_distance) all_far = false;
    best = std::min(best, lower_bound);
  }
  if (all_far) return best;
  best = std::numeric_limits<double>::infinity();
  CollisionObjectd probe(impl_->probe, ToFcl(Eigen::Isometry3d(Eigen::Translation3d(p_W))));
  for (const auto& s : shapes) {
    fcl::DistanceRequestd req;
    fcl::DistanceResultd res;
    fcl::distance(&probe, s.object.get(), req, res);
    best = std::min(best, std::max(0.0, res.min_distance));
  }
  return best;
}

void CollisionWorld::AllowSelfCollision(int a, int b) { impl_->allowed.insert({std::min(a, b), std::max(a, b)}); }

std::vector<std::pair<int, int>> CollisionWorld::SelfCollisions() const {
  const RobotModel& m = *impl_->model;
  std::set<std::pair<int, int>> hits;
  for (std::size_t a = 0; a < impl_->link_shapes.size(); ++a)
    for (std::size_t b = a + 1; b < impl_->link_shapes.size(); ++b) {
      const auto key = std::make_pair(static_cast<int>(a), static_cast<int>(b));
      if (impl_->allowed.count(key)) continue;
      const auto parent = [&](std::size_t l) {
        const int j = m.links()[l].parent_joint;
        return j < 0 ? -1 : m.joints()[j].parent_link;
      };
      if (parent(a) == static_cast<int>(b) || parent(b) == static_cast<int>(a)) continue;  // adjacent
      for (const auto& sa : impl_->link_shapes[a])
        for (const auto& sb : impl_->link_shapes[b]) {
          fcl::CollisionRequestd req;
          fcl::CollisionResultd res;
          if (fcl::collide(sa.object.get(), sb.object.get(), req, res) > 0) hits.insert(key);
        }
    }
  return {hits.begin(), hits.end()};
}

}  // namespace contactfusion::scene
