#include "contactfusion/sim/simulated_world.hpp"

#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <algorithm>
#include <cmath>
#include <mutex>

#include "contactfusion/common/error.hpp"
#include "contactfusion/scene/surface_samples.hpp"

static_assert(sizeof(btScalar) == 8, "Bullet must be the double-precision build (bullet-float64)");

namespace contactfusion::scene {
namespace {

constexpr btScalar kMargin = 1e-4;  // convex margins float this far above a surface (scene/README.md "Pitfalls")
// Robot links collide with objects only; moving objects also with the fixed ones and each other.
constexpr int kRobotGroup = 2, kObjectGroup = 1, kDynamicGroup = 4;

btVector3 Bt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
Eigen::Vector3d Eig(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }
btTransform Bt(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d& R = X.linear();
  const btMatrix3x3 basis(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2));
  return btTransform(basis, Bt(Eigen::Vector3d(X.translation())));
}
btQuaternion BtQuat(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return btQuaternion(q.x(), q.y(), q.z(), q.w());
}

Eigen::Isometry3d Translation(const Eigen::Vector3d& t) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = t;
  return X;
}

// Principal inertia of a link: the box of its collision shapes' bounds with its mass (the
// URDFs' inertia tensors are not part of the model; the contact experiment is quasi-static).
btVector3 BoxInertia(const Link& link, double mass) {
  const Eigen::AlignedBox3d box = Bounds(link.collisions);
  const Eigen::Vector3d s = box.isEmpty() ? Eigen::Vector3d::Constant(0.02) : Eigen::Vector3d(box.sizes().cwiseMax(0.01));
  return btVector3(mass / 12 * (s.y() * s.y() + s.z() * s.z()), mass / 12 * (s.x() * s.x() + s.z() * s.z()),
                   mass / 12 * (s.x() * s.x() + s.y() * s.y()));
}

// A moving object's two coefficients; Bullet's own rule (the product of the two bodies') has
// one per body, so the pair's coefficient is set when the contact point is made.
struct PairFriction {
  double against_objects, against_robot;
};
bool CombineFriction(btManifoldPoint& point, const btCollisionObjectWrapper* a, int, int, const btCollisionObjectWrapper* b,
                     int, int) {
  const btCollisionObject* A = a->getCollisionObject();
  const btCollisionObject* B = b->getCollisionObject();
  auto friction_of = [](const btCollisionObject* o) {
    return (o->getCollisionFlags() & btCollisionObject::CF_CUSTOM_MATERIAL_CALLBACK) ? static_cast<const PairFriction*>(o->getUserPointer())
                                                                                       : nullptr;
  };
  const PairFriction* fa = friction_of(A);
  const PairFriction* fb = friction_of(B);
  if (fa && fb) {
    point.m_combinedFriction = std::min(fa->against_objects, fb->against_objects);
  } else if (fa || fb) {
    const btCollisionObject* other = fa ? B : A;
    const PairFriction* f = fa ? fa : fb;
    point.m_combinedFriction = btMultiBodyLinkCollider::upcast(other) ? f->against_robot : f->against_objects;
  }
  return false;
}

}  // namespace

struct SimulatedWorld::Impl {
  btDefaultCollisionConfiguration collision_config;
  btCollisionDispatcher dispatcher{&collision_config};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &collision_config};
  std::unique_ptr<btMultiBody> body;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btTriangleMesh>> meshes;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::vector<std::unique_ptr<btCollisionObject>> objects;  // fixed ones as such, moving ones btRigidBody
  std::vector<Eigen::Vector3d> com_O;     // per object: the rigid body's origin in the object frame
  std::vector<std::unique_ptr<PairFriction>> frictions;  // the moving objects'
  std::vector<std::unique_ptr<btMultiBodyJointLimitConstraint>> limits;
  std::vector<int> hand_links;            // beyond the F/T sensor
  std::vector<Eigen::Vector3d> com, com1, com2;  // their centres of mass now, one and two steps ago
  std::vector<int> bullet_link_of_joint;  // our joint → Bullet link index (= joint index)
  std::vector<int> link_of_collider;      // Bullet link index + 1 → our link
  std::vector<bool> hand_joint;           // joints beyond the F/T sensor
  std::vector<std::vector<int>> subtree;  // per joint: links moved by it
  std::vector<double> joint_stiffness, joint_damping;  // per joint, diagonal (hand joints)

  btCollisionShape* Shape(const Geometry& g, bool dynamic) {
    std::unique_ptr<btCollisionShape> s;
    switch (g.kind) {
      case Geometry::Kind::kBox: s = std::make_unique<btBoxShape>(Bt(Eigen::Vector3d(g.size / 2))); break;
      case Geometry::Kind::kCylinder: s = std::make_unique<btCylinderShapeZ>(btVector3(g.radius, g.radius, g.length / 2)); break;
      case Geometry::Kind::kSphere: s = std::make_unique<btSphereShape>(g.radius); break;
      case Geometry::Kind::kMesh:
        if (dynamic) {  // moving bodies need convex shapes: the hull of the mesh
          auto hull = std::make_unique<btConvexHullShape>();
          for (const auto& v : g.mesh->vertices) hull->addPoint(Bt(v), false);
          hull->recalcLocalAabb();
          s = std::move(hull);
        } else {
          auto mesh = std::make_unique<btTriangleMesh>(true, false);
          for (const auto& t : g.mesh->triangles)
            mesh->addTriangle(Bt(g.mesh->vertices[t[0]]), Bt(g.mesh->vertices[t[1]]), Bt(g.mesh->vertices[t[2]]));
          s = std::make_unique<btBvhTriangleMeshShape>(mesh.get(), true);
          meshes.push_back(std::move(mesh));
        }
        break;
    }
    if (!(g.kind == Geometry::Kind::kMesh && !dynamic) && g.kind != Geometry::Kind::kSphere) s->setMargin(kMargin);
    shapes.push_back(std::move(s));
    return shapes.back().get();
  }

  // The shapes of a body as one compound, each placed at X_FS in the body frame F.
  btCollisionShape* Compound(const std::vector<PlacedGeometry>& geometry, const Eigen::Isometry3d& X_FB, bool dynamic) {
    auto compound = std::make_unique<btCompoundShape>();
    for (const PlacedGeometry& g : geometry) compound->addChildShape(Bt(X_FB * g.X_BS), Shape(g.geometry, dynamic));
    compound->setMargin(kMargin);
    shapes.push_back(std::move(compound));
    return shapes.back().get();
  }
};

SimulatedWorld::SimulatedWorld(const Robot& robot, const std::vector<SceneObject>& objects, const SimulatedWorldConfig& config)
    : robot_(robot), objects_(objects), config_(config), impl_(std::make_unique<Impl>()), data_(robot.model) {
  CF_THROW_UNLESS(robot.force_torque.has_value(), "SimulatedWorld: the robot config has no force_torque sensor");
  CF_THROW_UNLESS(config.dt > 0 && config.dt <= 0.01, "SimulatedWorld: dt must be in (0, 0.01] s, got ", config.dt);
  const RobotModel& m = robot.model;
  const auto& links = m.links();
  const auto& joints = m.joints();
  Impl& w = *impl_;
  w.world.setGravity(btVector3(0, 0, -config.gravity));
  
  auto mass_of = [&](int l) { return std::max(links[l].mass, 1e-3); };  // Featherstone needs mass > 0
  const int root = m.root_link();
  const int n = static_cast<int>(joints.size());
  w.body = std::make_unique<btMultiBody>(n, mass_of(root), BoxInertia(links[root], mass_of(root)), /*fixedBase=*/true,
                                         /*canSleep=*/false);
  w.body->setBaseWorldTransform(Bt(robot.X_WB * Translation(links[root].com_L)));
  const std::vector<int> hand = Subtree(m, robot.force_torque->first);
  w.hand_joint.assign(joints.size(), false);
  w.subtree.resize(joints.size());
  for (int j = 0; j < n; ++j) {
    const Joint& J = joints[j];
    const Link& parent = links[J.parent_link];
    const Link& child = links[J.child_link];
    const int parent_index = parent.parent_joint;  // Bullet link index of the parent (−1: base)
    // Bullet's frames are the links' centres of mass (orientation of the link frame).
    const Eigen::Isometry3d J_in_Pc = Translation(-parent.com_L) * J.X_PJ;
    const btQuaternion parent_rot_to_this = BtQuat(J.X_PJ.linear()).inverse();
    const btVector3 pivot = Bt(Eigen::Vector3d(J_in_Pc.translation()));
    const btVector3 com = Bt(child.com_L);
    const double mass = mass_of(J.child_link);
    const btVector3 inertia = BoxInertia(child, mass);
    switch (J.type) {
      case JointType::kFixed:
        w.body->setupFixed(j, mass, inertia, parent_index, parent_rot_to_this, pivot, com, true);
        break;
      case JointType::kRevolute:
      case JointType::kContinuous:
        w.body->setupRevolute(j, mass, inertia, parent_index, parent_rot_to_this, Bt(J.axis), pivot, com, true);
        break;
      case JointType::kPrismatic:
        w.body->setupPrismatic(j, mass, inertia, parent_index, parent_rot_to_this, Bt(J.axis), pivot, com, true);
        break;
    }
    w.hand_joint[j] = std::find(hand.begin(), hand.end(), J.child_link) != hand.end() && J.child_link != hand.front();
    w.subtree[j] = Subtree(m, J.child_link);
  }
  w.body->finalizeMultiDof();
  w.body->setLinearDamping(0);
  w.body->setAngularDamping(0);
  w.body->setHasSelfCollision(false);
  w.world.addMultiBody(w.body.get());

  // Colliders: one compound per link, in Bullet's centre-of-mass frame.
  for (int l = 0; l < static_cast<int>(links.size()); ++l) {
    if (links[l].collisions.empty()) continue;
    const int index = l == root ? -1 : links[l].parent_joint;
    auto collider = std::make_unique<btMultiBodyLinkCollider>(w.body.get(), index);
    collider->setCollisionShape(w.Compound(links[l].collisions, Translation(-links[l].com_L), true));
    collider->setFriction(config.friction);
    collider->setUserIndex(l);
    w.world.addCollisionObject(collider.get(), kRobotGroup, kObjectGroup | kDynamicGroup);
    if (index < 0)
      w.body->setBaseCollider(collider.get());
    else
      w.body->getLink(index).m_collider = collider.get();
    w.colliders.push_back(std::move(collider));
  }
  for (const DynamicObjectConfig& d : config.dynamic_objects) {
    const auto it = std::find_if(objects.begin(), objects.end(), [&](const SceneObject& o) { return o.name == d.name; });
    CF_THROW_UNLESS(it != objects.end(), "SimulatedWorld: dynamic object '", d.name, "' is not one of the objects");
    CF_THROW_UNLESS(!it->environment, "SimulatedWorld: dynamic object '", d.name, "' is an environment object");
    CF_THROW_UNLESS(std::isfinite(d.mass) && d.mass > 0, "SimulatedWorld: dynamic object '", d.name,
                    "': mass must be > 0 kg, got ", d.mass);
    CF_THROW_UNLESS(std::isfinite(d.friction) && d.friction > 0, "SimulatedWorld: dynamic object '", d.name,
                    "': friction must be > 0, got ", d.friction);
    CF_THROW_UNLESS(std::isfinite(d.grip_friction) && d.grip_friction > 0, "SimulatedWorld: dynamic object '", d.name,
                    "': grip_friction must be > 0, got ", d.grip_friction);
  }
  if (!config.dynamic_objects.empty()) {
    static std::once_flag installed;  // Bullet's hook is one global; every world installs the same
    std::call_once(installed, [] { gContactAddedCallback = CombineFriction; });
  }
  for (int o = 0; o < static_cast<int>(objects.size()); ++o) {
    const auto dynamic = std::find_if(config.dynamic_objects.begin(), config.dynamic_objects.end(),
                                      [&](const DynamicObjectConfig& d) { return d.name == objects[o].name; });
    std::unique_ptr<btCollisionObject> object;
    if (dynamic == config.dynamic_objects.end()) {
      object = std::make_unique<btCollisionObject>();
      object->setCollisionShape(w.Compound(objects[o].shapes, Eigen::Isometry3d::Identity(), false));
      object->setWorldTransform(Bt(objects[o].X_WO));
      object->setFriction(config.friction);
      w.com_O.push_back(Eigen::Vector3d::Zero());
    } else {
      // The body's frame at the centre of its bounds (Bullet's bodies turn about their origin).
      const Eigen::AlignedBox3d bounds = Bounds(objects[o].shapes);
      const Eigen::Vector3d c = bounds.center();
      btCollisionShape* shape = w.Compound(objects[o].shapes, Translation(-c), true);
      btVector3 inertia(0, 0, 0);
      const auto* compound = static_cast<const btCompoundShape*>(shape);
      if (compound->getNumChildShapes() == 1 && compound->getChildTransform(0).getBasis() == btMatrix3x3::getIdentity())
        compound->getChildShape(0)->calculateLocalInertia(dynamic->mass, inertia);  // the shape's own (a cylinder's)
      else
        shape->calculateLocalInertia(dynamic->mass, inertia);  // Bullet's: its bounding box's
      btRigidBody::btRigidBodyConstructionInfo info(dynamic->mass, nullptr, shape, inertia);
      info.m_startWorldTransform = Bt(objects[o].X_WO * Translation(c));
      info.m_friction = dynamic->friction;  // replaced per contact pair (CombineFriction)
      auto body = std::make_unique<btRigidBody>(info);
      w.frictions.push_back(std::make_unique<PairFriction>(PairFriction{dynamic->friction, dynamic->grip_friction}));
      body->setUserPointer(w.frictions.back().get());
      body->setCollisionFlags(body->getCollisionFlags() | btCollisionObject::CF_CUSTOM_MATERIAL_CALLBACK);
      body->setActivationState(DISABLE_DEACTIVATION);  // a resting bottle must still feel the hand
      w.world.addRigidBody(body.get(), kDynamicGroup, kRobotGroup | kObjectGroup | kDynamicGroup);
      body->setUserIndex(-1 - o);
      w.com_O.push_back(c);
      w.objects.push_back(std::move(body));
      continue;
    }
    object->setUserIndex(-1 - o);
    w.world.addCollisionObject(object.get(), kObjectGroup, kRobotGroup | kDynamicGroup);
    w.objects.push_back(std::move(object));
  }
  // Joint limits of the hand (a pressed compliant finger stops at its limit, as a real one).
  for (int j = 0; j < n; ++j) {
    const Joint& J = joints[j];
    if (!J.limited || J.type == JointType::kFixed || !w.hand_joint[j]) continue;
    w.limits.push_back(std::make_unique<btMultiBodyJointLimitConstraint>(w.body.get(), j, J.lower, J.upper));
    w.world.addMultiBodyConstraint(w.limits.back().get());
  }
  for (int l : hand)
    if (l != hand.front()) {
      w.hand_links.push_back(l);
      hand_mass_ += links[l].mass;
    }

  // Diagonal gains of the hand joints: compliant ones at their stiffness.
  w.joint_stiffness.assign(joints.size(), config.finger_stiffness);
  w.joint_damping.assign(joints.size(), config.finger_damping);
  for (const auto& [joint, stiffness] : robot.compliant_joints) {
    w.joint_stiffness[joint] = stiffness;
    w.joint_damping[joint] = std::min(config.finger_damping, 0.2 * stiffness * 0.02);
  }
  const int nq = m.num_positions();
  K_ = Eigen::MatrixXd::Identity(nq, nq) * config.null_stiffness;
  D_ = Eigen::MatrixXd::Identity(nq, nq) * config.null_damping;
  Reset(Eigen::VectorXd::Zero(nq));
}

SimulatedWorld::~SimulatedWorld() {
  Impl& w = *impl_;
  for (auto& l : w.limits) w.world.removeMultiBodyConstraint(l.get());
  for (auto& o : w.objects) {
    if (auto* body = btRigidBody::upcast(o.get()))
      w.world.removeRigidBody(body);
    else
      w.world.removeCollisionObject(o.get());
  }
  for (auto& c : w.colliders) w.world.removeCollisionObject(c.get());
  w.world.removeMultiBody(w.body.get());
}

void SimulatedWorld::Reset(const Eigen::VectorXd& q) {
  const RobotModel& m = robot_.model;
  CF_THROW_UNLESS(q.size() == m.num_positions(), "SimulatedWorld::Reset: q has ", q.size(), " entries, expected ",
                  m.num_positions());
  ForwardKinematics(m, robot_.X_WB, q, &data_);
  for (std::size_t j = 0; j < m.joints().size(); ++j) {
    if (m.joints()[j].type == JointType::kFixed) continue;
    impl_->body->setJointPos(static_cast<int>(j), data_.joint_value[j]);
    impl_->body->setJointVel(static_cast<int>(j), 0);
  }
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_m;
  impl_->body->forwardKinematics(scratch_q, scratch_m);
  impl_->body->updateCollisionObjectWorldTransforms(scratch_q, scratch_m);
  q_ = q;
  q_target_ = q;
  impl_->com.clear();
  for (int l : impl_->hand_links) impl_->com.push_back(data_.X_WL[l] * m.links()[l].com_L);
  impl_->com1 = impl_->com2 = impl_->com;  // at rest
}

void SimulatedWorld::SetStiffnessPoint(int link, const Eigen::Vector3d& p_L) {
  const RobotModel& m = robot_.model;
  Eigen::Matrix<double, 6, Eigen::Dynamic> J = PointJacobian(m, data_, link, p_L);
  for (int i = 0; i < m.num_positions(); ++i)
    if (impl_->hand_joint[m.position_joints()[i]]) J.col(i).setZero();  // the arm carries the stiffness
  Eigen::Matrix<double, 6, 6> Kx = Eigen::Matrix<double, 6, 6>::Zero(), Dx = Kx;
  Kx.diagonal() << Eigen::Vector3d::Constant(config_.cartesian_stiffness), Eigen::Vector3d::Constant(config_.rotational_stiffness);
  Dx.diagonal() << Eigen::Vector3d::Constant(config_.cartesian_damping), Eigen::Vector3d::Constant(config_.rotational_damping);
  const int nq = m.num_positions();
  K_ = J.transpose() * Kx * J;
  D_ = J.transpose() * Dx * J;
  for (int i = 0; i < nq; ++i) {
    const int joint = m.position_joints()[i];
    if (impl_->hand_joint[joint]) {
      K_(i, i) = impl_->joint_stiffness[joint];
      D_(i, i) = impl_->joint_damping[joint];
    } else {
      K_(i, i) += config_.null_stiffness;
      D_(i, i) += config_.null_damping;
    }
  }
}

void SimulatedWorld::SetTarget(const Eigen::VectorXd& q_target) {
  CF_THROW_UNLESS(q_target.size() == q_.size(), "SimulatedWorld::SetTarget: wrong size");
  q_target_ = q_target;
}

void SimulatedWorld::Step() {
  const RobotModel& m = robot_.model;
  const auto& joints = m.joints();
  const auto& links = m.links();
  btMultiBody& body = *impl_->body;
  body.clearForcesAndTorques();
  // PD on the independent joints (full gain matrices), toward the set point.
  const int nq = m.num_positions();
  Eigen::VectorXd qd(nq);
  for (int i = 0; i < nq; ++i) qd[i] = body.getJointVel(m.position_joints()[i]);
  const Eigen::VectorXd tau = K_ * (q_target_ - q_) - D_ * qd;
  for (int i = 0; i < nq; ++i) body.addJointTorque(m.position_joints()[i], tau[i]);
  // Mimic joints follow their master's set point with the hand gains.
  for (std::size_t j = 0; j < joints.size(); ++j) {
    if (!joints[j].mimic) continue;
    const Mimic& mm = *joints[j].mimic;
    const double target = mm.multiplier * q_target_[joints[mm.master].q_index] + mm.offset;
    const int b = static_cast<int>(j);
    body.addJointTorque(b, impl_->joint_stiffness[j] * (target - body.getJointPos(b)) - impl_->joint_damping[j] * body.getJointVel(b));
  }
  // Gravity compensation from the project's kinematics: each joint carries the weight of
  // the links it moves.
  const Eigen::Vector3d g(0, 0, -config_.gravity);
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const Joint& J = joints[j];
    if (J.type == JointType::kFixed) continue;
    const Eigen::Isometry3d X_WJ = data_.X_WL[J.parent_link] * J.X_PJ;
    const Eigen::Vector3d axis = X_WJ.linear() * J.axis;
    double t = 0;
    for (int l : impl_->subtree[j]) {
      const Eigen::Vector3d f = links[l].mass * g;
      t += J.type == JointType::kPrismatic ? axis.dot(f) : axis.dot((data_.X_WL[l] * links[l].com_L - X_WJ.translation()).cross(f));
    }
    body.addJointTorque(static_cast<int>(j), -t);
  }
  impl_->world.stepSimulation(config_.dt, 1, config_.dt);
  time_ += config_.dt;
  ReadState();
}

void SimulatedWorld::ReadState() {
  const RobotModel& m = robot_.model;
  for (int i = 0; i < m.num_positions(); ++i) q_[i] = impl_->body->getJointPos(m.position_joints()[i]);
  ForwardKinematics(m, robot_.X_WB, q_, &data_);
  Impl& w = *impl_;
  std::swap(w.com2, w.com1);
  std::swap(w.com1, w.com);
  for (std::size_t k = 0; k < w.hand_links.size(); ++k) w.com[k] = data_.X_WL[w.hand_links[k]] * m.links()[w.hand_links[k]].com_L;
}

SimWrench SimulatedWorld::SensorWrench() const {
  // Newton on the hand (PITFALLS: Bullet's joint feedback on a fixed joint read twice the
  // hand's weight here): what the environment exerts on it is the contact forces plus
  // gravity, minus what accelerating its links takes (centre-of-mass accelerations by
  // second differences of the true kinematics; rotational inertia is negligible at the
  // experiment's speeds).
  const Impl& w = *impl_;
  const Eigen::Isometry3d X_WS = data_.X_WL[robot_.force_torque->first] * robot_.force_torque->second;
  SimWrench out = ContactWrenchOnHand();
  const Eigen::Vector3d g(0, 0, -config_.gravity);
  for (std::size_t k = 0; k < w.hand_links.size(); ++k) {
    const double mass = robot_.model.links()[w.hand_links[k]].mass;
    const Eigen::Vector3d a = (w.com[k] - 2 * w.com1[k] + w.com2[k]) / (config_.dt * config_.dt);
    const Eigen::Vector3d f_W = mass * (g - a);
    out.force += X_WS.linear().transpose() * f_W;
    out.torque += X_WS.linear().transpose() * (w.com[k] - X_WS.translation()).cross(f_W);
  }
  return out;
}

std::vector<SimContact> SimulatedWorld::Contacts() const {
  std::vector<SimContact> out;
  btCollisionDispatcher& d = impl_->dispatcher;
  for (int i = 0; i < d.getNumManifolds(); ++i) {
    const btPersistentManifold* manifold = d.getManifoldByIndexInternal(i);
    const btCollisionObject* a = manifold->getBody0();
    const btCollisionObject* b = manifold->getBody1();
    const bool robot_is_a = btMultiBodyLinkCollider::upcast(a) != nullptr;
    const btCollisionObject* robot = robot_is_a ? a : b;
    const btCollisionObject* object = robot_is_a ? b : a;
    if (btMultiBodyLinkCollider::upcast(robot) == nullptr || object->getUserIndex() >= 0) continue;
    for (int p = 0; p < manifold->getNumContacts(); ++p) {
      const btManifoldPoint& pt = manifold->getContactPoint(p);
      if (pt.getDistance() > 1e-3) continue;
      SimContact c;
      c.link = robot->getUserIndex();
      c.object = -1 - object->getUserIndex();
      c.p_W = Eig(robot_is_a ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB());
      const double sign = robot_is_a ? 1.0 : -1.0;  // normalWorldOnB points from B to A
      c.n_W = sign * Eig(pt.m_normalWorldOnB);
      c.normal_force = pt.m_appliedImpulse / config_.dt;
      c.force_W = (sign * (pt.m_appliedImpulse * Eig(pt.m_normalWorldOnB) + pt.m_appliedImpulseLateral1 * Eig(pt.m_lateralFrictionDir1) +
                           pt.m_appliedImpulseLateral2 * Eig(pt.m_lateralFrictionDir2))) /
                  config_.dt;
      out.push_back(c);
    }
  }
  return out;
}

bool SimulatedWorld::IsDynamic(int o) const {
  CF_THROW_UNLESS(o >= 0 && o < static_cast<int>(objects_.size()), "SimulatedWorld: no object ", o);
  return btRigidBody::upcast(impl_->objects[static_cast<std::size_t>(o)].get()) != nullptr;
}

Eigen::Isometry3d SimulatedWorld::ObjectPose(int o) const {
  if (!IsDynamic(o)) return objects_[static_cast<std::size_t>(o)].X_WO;
  const btTransform& X = impl_->objects[static_cast<std::size_t>(o)]->getWorldTransform();
  Eigen::Isometry3d X_WF = Eigen::Isometry3d::Identity();
  const btMatrix3x3& R = X.getBasis();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) X_WF.linear()(r, c) = R[r][c];
  X_WF.translation() = Eig(X.getOrigin());
  return X_WF * Translation(-impl_->com_O[static_cast<std::size_t>(o)]);
}

Eigen::Vector3d SimulatedWorld::ObjectVelocity(int o) const {
  if (!IsDynamic(o)) return Eigen::Vector3d::Zero();
  return Eig(btRigidBody::upcast(impl_->objects[static_cast<std::size_t>(o)].get())->getLinearVelocity());
}

void SimulatedWorld::PushObject(int o, const Eigen::Vector3d& f_W) {
  CF_THROW_UNLESS(IsDynamic(o), "SimulatedWorld::PushObject: object ", o, " is fixed");
  btRigidBody::upcast(impl_->objects[static_cast<std::size_t>(o)].get())->applyCentralForce(Bt(f_W));
}

SimWrench SimulatedWorld::ContactWrenchOnHand() const {
  const Eigen::Isometry3d X_WS = data_.X_WL[robot_.force_torque->first] * robot_.force_torque->second;
  const std::vector<int>& hand = impl_->hand_links;  // beyond the sensor, found once
  SimWrench w;
  for (const SimContact& c : Contacts()) {
    if (std::find(hand.begin(), hand.end(), c.link) == hand.end()) continue;
    w.force += X_WS.linear().transpose() * c.force_W;
    w.torque += X_WS.linear().transpose() * (c.p_W - X_WS.translation()).cross(c.force_W);
  }
  return w;
}

}  // namespace contactfusion::scene
