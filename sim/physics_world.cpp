#include "sim/physics_world.hpp"

#include <btBulletDynamicsCommon.h>
#include <BulletCollision/CollisionDispatch/btInternalEdgeUtility.h>
#include <BulletCollision/CollisionShapes/btTriangleIndexVertexArray.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace crossbench::sim {
namespace {

// What each collision object is, read by the contact callback through its user index.
enum ObjectTag : int { kTagStatic = 1, kTagWheel = 2, kTagChassis = 3, kTagMoving = 4 };

// Per-material surface properties for the contact callback, reached through the static
// world's user pointer (the callback is a global function without context of its own).
struct SurfaceTable {
  const std::vector<std::uint16_t>* triangle_material = nullptr;
  std::vector<double> friction;
  std::vector<double> rolling_resistance;
  double wheel_friction = 1.0;
  double chassis_friction = 0.5;
};

struct WheelInfo {
  double radius = 0.0;
};

btVector3 bt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
Eigen::Vector3d eig(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

btTransform bt(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  return btTransform(btQuaternion(q.x(), q.y(), q.z(), q.w()), bt(Eigen::Vector3d(T.translation())));
}

Eigen::Isometry3d eig(const btTransform& T) {
  const btQuaternion q = T.getRotation();
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized().toRotationMatrix();
  out.translation() = eig(T.getOrigin());
  return out;
}

// Sets tyre friction and rolling resistance from the material of the touched triangle, and
// removes the bumps that triangle edges would give (Bullet's internal-edge utility).
bool on_contact_added(btManifoldPoint& cp, const btCollisionObjectWrapper* w0, int part0, int index0,
                      const btCollisionObjectWrapper* w1, int part1, int index1) {
  const bool static0 = w0->getCollisionObject()->getUserIndex() == kTagStatic;
  const btCollisionObjectWrapper* mesh = static0 ? w0 : w1;
  const btCollisionObjectWrapper* other = static0 ? w1 : w0;
  const int part = static0 ? part0 : part1;
  const int triangle = static0 ? index0 : index1;
  if (mesh->getCollisionObject()->getUserIndex() != kTagStatic) return false;
  btAdjustInternalEdgeContacts(cp, mesh, other, part, triangle);
  const auto* table = static_cast<const SurfaceTable*>(mesh->getCollisionObject()->getUserPointer());
  if (table == nullptr || triangle < 0 || triangle >= static_cast<int>(table->triangle_material->size())) {
    return true;
  }
  const int material = (*table->triangle_material)[triangle];
  const int tag = other->getCollisionObject()->getUserIndex();
  if (tag == kTagWheel) {
    cp.m_combinedFriction = static_cast<btScalar>(table->friction[material] * table->wheel_friction);
    const auto* wheel = static_cast<const WheelInfo*>(other->getCollisionObject()->getUserPointer());
    // Bullet's rolling friction is a torque per unit normal force, i.e. Crr times the radius.
    cp.m_combinedRollingFriction = static_cast<btScalar>(table->rolling_resistance[material] * wheel->radius);
  } else if (tag == kTagChassis) {
    cp.m_combinedFriction = static_cast<btScalar>(table->friction[material] * table->chassis_friction);
  }
  return true;
}

std::unique_ptr<btCollisionShape> primitive_shape(const robot::Shape& shape) {
  using Kind = robot::Shape::Kind;
  switch (shape.kind) {
    case Kind::kBox: return std::make_unique<btBoxShape>(bt(Eigen::Vector3d(shape.box_size / 2.0)));
    case Kind::kCylinder:
      return std::make_unique<btCylinderShapeZ>(btVector3(shape.radius, shape.radius, shape.length / 2.0));
    case Kind::kSphere: return std::make_unique<btSphereShape>(shape.radius);
    case Kind::kMesh: {
      // Robot meshes collide as their convex hull: cheap and robust for chassis parts.
      auto hull = std::make_unique<btConvexHullShape>();
      for (const auto& v : shape.mesh.vertices) hull->addPoint(btVector3(v.x(), v.y(), v.z()), false);
      hull->recalcLocalAabb();
      hull->optimizeConvexHull();
      return hull;
    }
  }
  throw std::logic_error("unknown shape kind");
}

}  // namespace

struct PhysicsWorld::Impl {
  // Order of members is the order of destruction in reverse: the world goes before the
  // bodies and shapes it refers to.
  btDefaultCollisionConfiguration collision_config;
  btCollisionDispatcher dispatcher{&collision_config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  std::unique_ptr<btDiscreteDynamicsWorld> dynamics;

  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  std::vector<std::unique_ptr<btDefaultMotionState>> motion_states;
  std::vector<std::unique_ptr<btTypedConstraint>> constraints;

  std::unique_ptr<btTriangleIndexVertexArray> static_triangles;
  std::unique_ptr<btTriangleInfoMap> triangle_info;
  SurfaceTable surfaces;
  std::vector<WheelInfo> wheel_infos;

  const World* world = nullptr;
  const robot::RobotModel* robot = nullptr;
  PhysicsConfig config;
  double dt = 0.0;

  btRigidBody* chassis = nullptr;
  Eigen::Isometry3d T_com_base = Eigen::Isometry3d::Identity();  // base frame in the chassis com frame
  std::vector<btRigidBody*> wheels;
  std::vector<btHingeAccumulatedAngleConstraint*> hinges;
  std::vector<btRigidBody*> moving;  // per World::moving_objects()
  std::vector<double> rate_targets;

  // Principal axes at the com; returns T_body_com and the principal moments.
  static Eigen::Isometry3d principal_frame(const robot::Body& body, Eigen::Vector3d& moments) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(body.inertia_body);
    Eigen::Matrix3d R = eigen.eigenvectors();
    if (R.determinant() < 0) R.col(2) *= -1.0;
    moments = eigen.eigenvalues().cwiseMax(1e-6);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = R;
    T.translation() = body.com_body;
    return T;
  }

  btRigidBody* add_body(std::unique_ptr<btCollisionShape> shape, double mass, const btVector3& inertia,
                        const btTransform& T_world) {
    motion_states.push_back(std::make_unique<btDefaultMotionState>(T_world));
    btRigidBody::btRigidBodyConstructionInfo info(static_cast<btScalar>(mass), motion_states.back().get(),
                                                  shape.get(), inertia);
    bodies.push_back(std::make_unique<btRigidBody>(info));
    shapes.push_back(std::move(shape));
    return bodies.back().get();
  }

  // A compound of the body's collisions, expressed in its com frame.
  std::unique_ptr<btCollisionShape> body_shape(const robot::Body& body, const Eigen::Isometry3d& T_body_com) {
    auto compound = std::make_unique<btCompoundShape>(false, static_cast<int>(body.collisions.size()));
    for (const auto& c : body.collisions) {
      auto child = primitive_shape(c.shape);
      compound->addChildShape(bt(T_body_com.inverse() * c.T_body_shape), child.get());
      shapes.push_back(std::move(child));
    }
    return compound;
  }

  void build_static_world() {
    const robot::TriangleMesh& mesh = world->static_mesh();
    static_triangles = std::make_unique<btTriangleIndexVertexArray>(
        static_cast<int>(mesh.triangles.size()), const_cast<int*>(mesh.triangles.front().data()),
        static_cast<int>(sizeof(Eigen::Vector3i)), static_cast<int>(mesh.vertices.size()),
        const_cast<btScalar*>(reinterpret_cast<const btScalar*>(mesh.vertices.front().data())),
        static_cast<int>(sizeof(Eigen::Vector3f)));
    static_assert(sizeof(btScalar) == sizeof(float), "the shared triangle buffer is float");
    auto shape = std::make_unique<btBvhTriangleMeshShape>(static_triangles.get(), true);
    triangle_info = std::make_unique<btTriangleInfoMap>();
    btGenerateInternalEdgeInfo(shape.get(), triangle_info.get());
    surfaces.triangle_material = &world->triangle_material();
    for (const auto& m : world->materials()) {
      surfaces.friction.push_back(m.friction);
      surfaces.rolling_resistance.push_back(m.rolling_resistance);
    }
    surfaces.wheel_friction = config.wheel_friction;
    surfaces.chassis_friction = config.chassis_friction;
    btRigidBody* body = add_body(std::move(shape), 0.0, btVector3(0, 0, 0), btTransform::getIdentity());
    body->setCollisionFlags(body->getCollisionFlags() | btCollisionObject::CF_CUSTOM_MATERIAL_CALLBACK);
    body->setUserIndex(kTagStatic);
    body->setUserPointer(&surfaces);
    body->setFriction(static_cast<btScalar>(world->materials().front().friction));
    dynamics->addRigidBody(body);
  }

  void build_moving_objects() {
    for (const auto& m : world->moving_objects()) {
      auto hull = std::make_unique<btConvexHullShape>();
      for (const auto& v : m.mesh.vertices) hull->addPoint(btVector3(v.x(), v.y(), v.z()), false);
      hull->recalcLocalAabb();
      btRigidBody* body = add_body(std::move(hull), 0.0, btVector3(0, 0, 0),
                                   bt(m.T_world_object(0, world->terrain())));
      body->setCollisionFlags(body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
      body->setActivationState(DISABLE_DEACTIVATION);
      body->setUserIndex(kTagMoving);
      body->setUserIndex2(m.object);
      body->setFriction(static_cast<btScalar>(world->materials()[m.material].friction));
      dynamics->addRigidBody(body);
      moving.push_back(body);
    }
  }

  // Orientation that puts the base's z along the terrain normal with the given yaw, and the
  // height that leaves the lowest wheel just above the ground.
  Eigen::Isometry3d start_pose(const Eigen::Vector3d& start) const {
    const Heightfield& terrain = world->terrain();
    const Eigen::Vector3d n = terrain.normal(start.x(), start.y());
    const Eigen::Matrix3d R_tilt = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), n).toRotationMatrix();
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = R_tilt * Eigen::AngleAxisd(start.z(), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(start.x(), start.y(), 0.0);
    double lift = -1e300;
    for (const auto& w : robot->wheels) {
      const Eigen::Vector3d bottom = T * w.position_base - w.radius * n;
      lift = std::max(lift, terrain.height(bottom.x(), bottom.y()) - bottom.z());
    }
    constexpr double kDropClearance = 0.01;  // [m]: settles within a few steps, no impact
    T.translation().z() = lift + kDropClearance;
    return T;
  }

  void build_vehicle(const Eigen::Vector3d& start) {
    const Eigen::Isometry3d T_world_base = start_pose(start);
    const robot::Body& base = robot->base();
    Eigen::Vector3d moments;
    const Eigen::Isometry3d T_base_com = principal_frame(base, moments);
    T_com_base = T_base_com.inverse();
    chassis = add_body(body_shape(base, T_base_com), base.mass, bt(moments), bt(T_world_base * T_base_com));
    chassis->setUserIndex(kTagChassis);
    chassis->setActivationState(DISABLE_DEACTIVATION);
    chassis->setFriction(static_cast<btScalar>(config.chassis_friction));
    dynamics->addRigidBody(chassis);

    wheel_infos.resize(robot->wheels.size());
    for (std::size_t i = 0; i < robot->wheels.size(); ++i) {
      const robot::Wheel& w = robot->wheels[i];
      const robot::Body& body = robot->bodies[w.body];
      Eigen::Vector3d wm;
      const Eigen::Isometry3d T_body_com = principal_frame(body, wm);
      btRigidBody* wheel = add_body(body_shape(body, T_body_com), body.mass, bt(wm),
                                    bt(T_world_base * body.T_parent_body * T_body_com));
      wheel_infos[i].radius = w.radius;
      wheel->setUserIndex(kTagWheel);
      wheel->setUserPointer(&wheel_infos[i]);
      wheel->setActivationState(DISABLE_DEACTIVATION);
      wheel->setFriction(static_cast<btScalar>(config.wheel_friction));
      dynamics->addRigidBody(wheel);

      const Eigen::Isometry3d T_chassis_joint = T_com_base * body.T_parent_body;
      const Eigen::Isometry3d T_wheel_joint = T_body_com.inverse();
      auto hinge = std::make_unique<btHingeAccumulatedAngleConstraint>(
          *chassis, *wheel, bt(Eigen::Vector3d(T_chassis_joint.translation())),
          bt(Eigen::Vector3d(T_wheel_joint.translation())), bt(Eigen::Vector3d(T_chassis_joint.linear() * body.axis_body)),
          bt(Eigen::Vector3d(T_wheel_joint.linear() * body.axis_body)));
      dynamics->addConstraint(hinge.get(), true);
      hinges.push_back(hinge.get());
      wheels.push_back(wheel);
      constraints.push_back(std::move(hinge));
    }
    rate_targets.assign(wheels.size(), 0.0);
    apply_motors();
  }

  void apply_motors() {
    for (std::size_t i = 0; i < hinges.size(); ++i) {
      const robot::Wheel& w = robot->wheels[i];
      // Bullet's hinge motor drives the rate of A relative to B about the axis, the reverse
      // of the URDF's child-relative-to-parent joint rate: hence the minus sign.
      hinges[i]->enableAngularMotor(true, static_cast<btScalar>(-rate_targets[i]),
                                    static_cast<btScalar>(w.effort_limit * dt));
    }
  }
};

PhysicsWorld::PhysicsWorld(const World& world, const robot::RobotModel& robot, const Eigen::Vector3d& start_xy_yaw,
                           const PhysicsConfig& config)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.world = &world;
  s.robot = &robot;
  s.config = config;
  s.dt = 1.0 / config.rate_hz;
  s.dynamics = std::make_unique<btDiscreteDynamicsWorld>(&s.dispatcher, &s.broadphase, &s.solver, &s.collision_config);
  s.dynamics->setGravity(btVector3(0, 0, static_cast<btScalar>(-config.gravity_mps2)));
  s.dynamics->getSolverInfo().m_numIterations = config.solver_iterations;
  gContactAddedCallback = on_contact_added;
  s.build_static_world();
  s.build_moving_objects();
  s.build_vehicle(start_xy_yaw);
}

PhysicsWorld::~PhysicsWorld() {
  Impl& s = *impl_;
  for (auto& c : s.constraints) s.dynamics->removeConstraint(c.get());
  for (auto& b : s.bodies) s.dynamics->removeRigidBody(b.get());
}

robot::TimeNs PhysicsWorld::step_ns() const { return robot::from_seconds(impl_->dt); }

void PhysicsWorld::set_wheel_rates(const std::vector<double>& rates) {
  Impl& s = *impl_;
  for (std::size_t i = 0; i < s.rate_targets.size() && i < rates.size(); ++i) {
    const double limit = s.robot->wheels[i].velocity_limit;
    s.rate_targets[i] = std::clamp(rates[i], -limit, limit);
  }
  s.apply_motors();
}

void PhysicsWorld::step(robot::TimeNs t_after) {
  Impl& s = *impl_;
  for (std::size_t i = 0; i < s.moving.size(); ++i) {
    s.moving[i]->getMotionState()->setWorldTransform(
        bt(s.world->moving_objects()[i].T_world_object(t_after, s.world->terrain())));
  }
  // One internal step of exactly dt: maxSubSteps = 0 turns off Bullet's own accumulator.
  s.dynamics->stepSimulation(static_cast<btScalar>(s.dt), 0, static_cast<btScalar>(s.dt));
}

VehicleState PhysicsWorld::vehicle_state() const {
  const Impl& s = *impl_;
  VehicleState state;
  const Eigen::Isometry3d T_world_com = eig(s.chassis->getWorldTransform());
  state.T_world_base = T_world_com * s.T_com_base;
  const Eigen::Vector3d w = eig(s.chassis->getAngularVelocity());
  state.angular_velocity_world = w;
  state.linear_velocity_world =
      eig(s.chassis->getLinearVelocity()) + w.cross(state.T_world_base.translation() - T_world_com.translation());
  for (std::size_t i = 0; i < s.hinges.size(); ++i) {
    // Same sign flip as the motor: Bullet measures A relative to B.
    state.wheel_angles.push_back(-s.hinges[i]->getAccumulatedHingeAngle());
    const Eigen::Vector3d axis_world =
        state.T_world_base.linear() * s.robot->bodies[s.robot->wheels[i].body].T_parent_body.linear() *
        s.robot->bodies[s.robot->wheels[i].body].axis_body;
    state.wheel_rates.push_back((eig(s.wheels[i]->getAngularVelocity()) - w).dot(axis_world));
  }
  return state;
}

std::vector<int> PhysicsWorld::chassis_contacts() const {
  const Impl& s = *impl_;
  std::vector<int> objects;
  const int n = s.dispatcher.getNumManifolds();
  for (int m = 0; m < n; ++m) {
    const btPersistentManifold* manifold = s.dispatcher.getManifoldByIndexInternal(m);
    const bool chassis0 = manifold->getBody0() == s.chassis;
    if (!chassis0 && manifold->getBody1() != s.chassis) continue;
    const btCollisionObject* other = chassis0 ? manifold->getBody1() : manifold->getBody0();
    for (int p = 0; p < manifold->getNumContacts(); ++p) {
      const btManifoldPoint& cp = manifold->getContactPoint(p);
      if (cp.getDistance() > 0.005f) continue;  // a touch, not a near miss
      int object = -1;
      if (other->getUserIndex() == kTagMoving) {
        object = other->getUserIndex2();
      } else if (other->getUserIndex() == kTagStatic) {
        const int triangle = chassis0 ? cp.m_index1 : cp.m_index0;
        if (triangle >= 0 && triangle < static_cast<int>(s.world->triangle_object().size())) {
          object = s.world->triangle_object()[triangle];
        }
      }
      if (object >= 0 && std::find(objects.begin(), objects.end(), object) == objects.end()) {
        objects.push_back(object);
      }
    }
  }
  return objects;
}

}  // namespace crossbench::sim
