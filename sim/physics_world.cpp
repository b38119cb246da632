#include "sim/physics_world.hpp"

#include <BulletCollision/CollisionDispatch/btInternalEdgeUtility.h>
#include <BulletCollision/CollisionShapes/btHeightfieldTerrainShape.h>
#include <BulletCollision/CollisionShapes/btTriangleIndexVertexArray.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "sim/wheel_terrain_contact.hpp"

namespace crossbench::sim {
namespace {

// What each collision object is, read by the contact callback through its user index.
enum ObjectTag : int { kTagStatic = 1, kTagWheel = 2, kTagChassis = 3, kTagMoving = 4 };

// Per-material surface properties for the contact callback, reached through the static
// world's user pointer (the callback is a global function without context of its own).
struct SurfaceTable : TerrainContactSource {
  const Heightfield& heights() const override { return *heightfield_data; }
  const Heightfield* heightfield_data = nullptr;
  const std::vector<std::uint16_t>* triangle_material = nullptr;
  // How Bullet's (part, index) of a touched triangle maps to World::static_mesh(): for the
  // heightfield, part is the row and index 2 x + k; for the object mesh, an offset.
  bool heightfield = false;
  int columns = 0;  // cells per row of the heightfield
  std::size_t offset = 0;
  std::vector<double> friction;
  std::vector<double> rolling_resistance;
  double wheel_friction = 1.0;
  double chassis_friction = 0.5;
  // The shape's internal-edge table (btAdjustInternalEdgeContacts), made at the first contact
  // that needs it: only contacts other than the tyres' on the terrain do, no shipped world
  // has one, and building it over a whole heightfield took 17 % of a flagship run. A copied
  // table starts without one (it belongs to its own shape).
  struct LazyEdgeInfo {
    LazyEdgeInfo() = default;
    LazyEdgeInfo(const LazyEdgeInfo&) {}
    LazyEdgeInfo& operator=(const LazyEdgeInfo&) {
      map.reset();
      return *this;
    }
    std::unique_ptr<btTriangleInfoMap> map;
  };
  mutable LazyEdgeInfo edge_info;
};

// The static shape's internal-edge table, generated on first use.
void ensure_edge_info(const SurfaceTable& table, const btCollisionObject& object) {
  if (table.edge_info.map) return;
  table.edge_info.map = std::make_unique<btTriangleInfoMap>();
  auto* shape = const_cast<btCollisionShape*>(object.getCollisionShape());
  if (shape->getShapeType() == TERRAIN_SHAPE_PROXYTYPE) {
    btGenerateInternalEdgeInfo(static_cast<btHeightfieldTerrainShape*>(shape),
                               table.edge_info.map.get());
  } else if (shape->getShapeType() == TRIANGLE_MESH_SHAPE_PROXYTYPE) {
    btGenerateInternalEdgeInfo(static_cast<btBvhTriangleMeshShape*>(shape),
                               table.edge_info.map.get());
  }
}

struct WheelInfo {
  double radius = 0.0;
};

btVector3 bt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
Eigen::Vector3d eig(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

btTransform bt(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  return btTransform(btQuaternion(q.x(), q.y(), q.z(), q.w()),
                     bt(Eigen::Vector3d(T.translation())));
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
bool on_contact_added(btManifoldPoint& cp, const btCollisionObjectWrapper* w0, int part0,
                      int index0, const btCollisionObjectWrapper* w1, int part1, int index1) {
  const bool static0 = w0->getCollisionObject()->getUserIndex() == kTagStatic;
  const btCollisionObjectWrapper* mesh = static0 ? w0 : w1;
  const btCollisionObjectWrapper* other = static0 ? w1 : w0;
  const int part = static0 ? part0 : part1;
  const int triangle = static0 ? index0 : index1;
  if (mesh->getCollisionObject()->getUserIndex() != kTagStatic) return false;
  const int tag = other->getCollisionObject()->getUserIndex();
  // Tyre contacts on the terrain come from WheelTerrainContact, which has no edges to fix.
  const bool sampled = tag == kTagWheel &&
                       mesh->getCollisionShape()->getShapeType() == TERRAIN_SHAPE_PROXYTYPE &&
                       other->getCollisionShape()->getShapeType() == CYLINDER_SHAPE_PROXYTYPE;
  const auto* table =
      static_cast<const SurfaceTable*>(mesh->getCollisionObject()->getUserPointer());
  if (!sampled) {
    if (table != nullptr) ensure_edge_info(*table, *mesh->getCollisionObject());
    btAdjustInternalEdgeContacts(cp, mesh, other, part, triangle);
  }
  if (table == nullptr || triangle < 0) return true;
  // With flipped quad edges Bullet's first triangle of a cell is our second, (00, 11, 01).
  const std::size_t global =
      table->heightfield ? 2 * (static_cast<std::size_t>(part) * table->columns + triangle / 2) +
                               (triangle % 2 == 0 ? 1 : 0)
                         : table->offset + static_cast<std::size_t>(triangle);
  if (global >= table->triangle_material->size()) return true;
  const int material = (*table->triangle_material)[global];
  if (tag == kTagWheel) {
    cp.m_combinedFriction =
        static_cast<btScalar>(table->friction[material] * table->wheel_friction);
    const auto* wheel =
        static_cast<const WheelInfo*>(other->getCollisionObject()->getUserPointer());
    // Bullet's rolling friction is a torque per unit normal force, i.e. Crr times the radius.
    cp.m_combinedRollingFriction =
        static_cast<btScalar>(table->rolling_resistance[material] * wheel->radius);
  } else if (tag == kTagChassis) {
    cp.m_combinedFriction =
        static_cast<btScalar>(table->friction[material] * table->chassis_friction);
  }
  return true;
}

std::unique_ptr<btCollisionShape> primitive_shape(const robot::Shape& shape) {
  using Kind = robot::Shape::Kind;
  switch (shape.kind) {
    case Kind::kBox:
      return std::make_unique<btBoxShape>(bt(Eigen::Vector3d(shape.box_size / 2.0)));
    case Kind::kCylinder:
      return std::make_unique<btCylinderShapeZ>(
          btVector3(shape.radius, shape.radius, shape.length / 2.0));
    case Kind::kSphere:
      return std::make_unique<btSphereShape>(shape.radius);
    case Kind::kMesh: {
      // Robot meshes collide as their convex hull: cheap and robust for chassis parts.
      auto hull = std::make_unique<btConvexHullShape>();
      for (const auto& v : shape.mesh.vertices)
        hull->addPoint(btVector3(v.x(), v.y(), v.z()), false);
      hull->recalcLocalAabb();
      hull->optimizeConvexHull();
      return hull;
    }
  }
  throw std::logic_error("unknown shape kind");
}

}  // namespace

struct PhysicsWorld::Impl {
  // The destructor takes every constraint and body out of the world before any member dies;
  // the dispatcher, broadphase and solver are declared first so that they outlive the world.
  btDefaultCollisionConfiguration collision_config;
  btCollisionDispatcher dispatcher{&collision_config};
  WheelTerrainContact::CreateFunc wheel_contact{false};
  WheelTerrainContact::CreateFunc wheel_contact_swapped{true};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  std::unique_ptr<btDiscreteDynamicsWorld> dynamics;

  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  std::vector<std::unique_ptr<btDefaultMotionState>> motion_states;
  std::vector<std::unique_ptr<btTypedConstraint>> constraints;

  std::unique_ptr<btTriangleIndexVertexArray> object_triangles;
  SurfaceTable terrain_surface, object_surface;
  std::vector<btRigidBody*> static_bodies;  // terrain, then static objects if any
  std::vector<WheelInfo> wheel_infos;

  const World* world = nullptr;
  const robot::RobotModel* robot = nullptr;
  PhysicsConfig config;
  double dt = 0.0;

  btRigidBody* chassis = nullptr;
  Eigen::Isometry3d T_com_base =
      Eigen::Isometry3d::Identity();  // base frame in the chassis com frame
  std::vector<btRigidBody*> wheels;
  std::vector<btHingeAccumulatedAngleConstraint*> hinges;
  std::vector<btRigidBody*> moving;  // per World::moving_objects()
  std::vector<double> rate_targets;
  // Joint angle each braked wheel holds (NaN while it turns).
  std::vector<double> hold_angles;
  std::vector<double> initial_angles;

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

  btRigidBody* add_body(std::unique_ptr<btCollisionShape> shape, double mass,
                        const btVector3& inertia, const btTransform& T_world) {
    motion_states.push_back(std::make_unique<btDefaultMotionState>(T_world));
    btRigidBody::btRigidBodyConstructionInfo info(static_cast<btScalar>(mass),
                                                  motion_states.back().get(), shape.get(), inertia);
    bodies.push_back(std::make_unique<btRigidBody>(info));
    shapes.push_back(std::move(shape));
    return bodies.back().get();
  }

  // A compound of the body's collisions, expressed in its com frame.
  std::unique_ptr<btCollisionShape> body_shape(const robot::Body& body,
                                               const Eigen::Isometry3d& T_body_com) {
    auto compound =
        std::make_unique<btCompoundShape>(false, static_cast<int>(body.collisions.size()));
    for (const auto& c : body.collisions) {
      auto child = primitive_shape(c.shape);
      compound->addChildShape(bt(T_body_com.inverse() * c.T_body_shape), child.get());
      shapes.push_back(std::move(child));
    }
    return compound;
  }

  // The terrain as Bullet's heightfield over the very same grid and diagonals as
  // Heightfield::to_mesh() (flipped quad edges), so physics and laser see one surface; it
  // skips the BVH walk that a 10^6-triangle mesh costs on every contact query. Static
  // objects go into a triangle mesh of their own. Both get internal-edge info.
  void build_static_world() {
    for (const auto& m : world->materials()) {
      terrain_surface.friction.push_back(m.friction);
      terrain_surface.rolling_resistance.push_back(m.rolling_resistance);
    }
    terrain_surface.triangle_material = &world->triangle_material();
    terrain_surface.wheel_friction = config.wheel_friction;
    terrain_surface.chassis_friction = config.chassis_friction;
    object_surface = terrain_surface;
    terrain_surface.heightfield = true;
    terrain_surface.heightfield_data = &world->terrain();
    terrain_surface.columns = world->terrain().nx() - 1;
    object_surface.offset = world->terrain_triangle_count();

    const Heightfield& hf = world->terrain();
    const auto [lo, hi] = std::minmax_element(hf.data().begin(), hf.data().end());
    auto terrain = std::make_unique<btHeightfieldTerrainShape>(hf.nx(), hf.ny(), hf.data().data(),
                                                               *lo, *hi, 2, true);
    terrain->setLocalScaling(btVector3(static_cast<btScalar>(hf.resolution()),
                                       static_cast<btScalar>(hf.resolution()), 1));
    // Bullet centres a heightfield on its bounding box.
    const Eigen::Vector2d centre = 0.5 * (hf.origin() + hf.max_corner());
    btTransform T_world_terrain = btTransform::getIdentity();
    T_world_terrain.setOrigin(btVector3(centre.x(), centre.y(), 0.5 * (*lo + *hi)));
    add_static(std::move(terrain), T_world_terrain, terrain_surface);

    const robot::TriangleMesh& mesh = world->static_mesh();
    const std::size_t first = world->terrain_triangle_count();
    if (mesh.triangles.size() == first) return;
    object_triangles = std::make_unique<btTriangleIndexVertexArray>(
        static_cast<int>(mesh.triangles.size() - first),
        const_cast<int*>(mesh.triangles[first].data()), static_cast<int>(sizeof(Eigen::Vector3i)),
        static_cast<int>(mesh.vertices.size()),
        const_cast<btScalar*>(reinterpret_cast<const btScalar*>(mesh.vertices.front().data())),
        static_cast<int>(sizeof(Eigen::Vector3f)));
    static_assert(sizeof(btScalar) == sizeof(float), "the shared triangle buffer is float");
    auto objects = std::make_unique<btBvhTriangleMeshShape>(object_triangles.get(), true);
    add_static(std::move(objects), btTransform::getIdentity(), object_surface);
  }

  void add_static(std::unique_ptr<btCollisionShape> shape, const btTransform& T,
                  SurfaceTable& surface) {
    btRigidBody* body = add_body(std::move(shape), 0.0, btVector3(0, 0, 0), T);
    body->setCollisionFlags(body->getCollisionFlags() |
                            btCollisionObject::CF_CUSTOM_MATERIAL_CALLBACK);
    body->setUserIndex(kTagStatic);
    body->setUserPointer(&surface);
    dynamics->addRigidBody(body);
    static_bodies.push_back(body);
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
    const Eigen::Matrix3d R_tilt =
        Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), n).toRotationMatrix();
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
    chassis = add_body(body_shape(base, T_base_com), base.mass, bt(moments),
                       bt(T_world_base * T_base_com));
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
      // Friction anchors keep a resting contact where it is: without them an iterative
      // solver lets a parked rover creep down a slope it should hold on.
      wheel->setCollisionFlags(wheel->getCollisionFlags() |
                               btCollisionObject::CF_HAS_FRICTION_ANCHOR);
      wheel->setUserIndex(kTagWheel);
      wheel->setUserPointer(&wheel_infos[i]);
      wheel->setActivationState(DISABLE_DEACTIVATION);
      wheel->setFriction(static_cast<btScalar>(config.wheel_friction));
      dynamics->addRigidBody(wheel);

      const Eigen::Isometry3d T_chassis_joint = T_com_base * body.T_parent_body;
      const Eigen::Isometry3d T_wheel_joint = T_body_com.inverse();
      auto hinge = std::make_unique<btHingeAccumulatedAngleConstraint>(
          *chassis, *wheel, bt(Eigen::Vector3d(T_chassis_joint.translation())),
          bt(Eigen::Vector3d(T_wheel_joint.translation())),
          bt(Eigen::Vector3d(T_chassis_joint.linear() * body.axis_body)),
          bt(Eigen::Vector3d(T_wheel_joint.linear() * body.axis_body)));
      dynamics->addConstraint(hinge.get(), true);
      hinges.push_back(hinge.get());
      wheels.push_back(wheel);
      constraints.push_back(std::move(hinge));
    }
    rate_targets.assign(wheels.size(), 0.0);
    hold_angles.assign(wheels.size(), std::nan(""));
    // The hinge's zero is wherever Bullet put its reference axes; the encoders start at 0.
    for (std::size_t i = 0; i < hinges.size(); ++i) initial_angles.push_back(joint_angle(i));
    apply_motors();
  }

  // Bullet measures the hinge as A (chassis) relative to B (wheel), the reverse of the
  // URDF's child-relative-to-parent joint: hence the minus signs.
  double joint_angle(std::size_t i) const { return -hinges[i]->getAccumulatedHingeAngle(); }

  void apply_motors() {
    // A zero rate is a brake: a velocity loop alone would let a parked rover creep down a
    // slope, so a braked wheel servoes back to the angle where it stopped, as a drive's
    // position loop does.
    constexpr double kHoldGain = 20.0;  // [1/s]: settles in about 50 ms, well below the step rate
    for (std::size_t i = 0; i < hinges.size(); ++i) {
      const robot::Wheel& w = robot->wheels[i];
      double target = rate_targets[i];
      if (target == 0.0) {
        if (std::isnan(hold_angles[i])) hold_angles[i] = joint_angle(i);
        target = -kHoldGain * (joint_angle(i) - hold_angles[i]);
      } else {
        hold_angles[i] = std::nan("");
      }
      hinges[i]->enableAngularMotor(true, static_cast<btScalar>(-target),
                                    static_cast<btScalar>(w.effort_limit * dt));
    }
  }
};

PhysicsWorld::PhysicsWorld(const World& world, const robot::RobotModel& robot,
                           const Eigen::Vector3d& start_xy_yaw, const PhysicsConfig& config)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.world = &world;
  s.robot = &robot;
  s.config = config;
  s.dt = 1.0 / config.rate_hz;
  s.dynamics = std::make_unique<btDiscreteDynamicsWorld>(&s.dispatcher, &s.broadphase, &s.solver,
                                                         &s.collision_config);
  s.dynamics->setGravity(btVector3(0, 0, static_cast<btScalar>(-config.gravity_mps2)));
  s.dynamics->getSolverInfo().m_numIterations = config.solver_iterations;
  gContactAddedCallback = on_contact_added;
  s.dispatcher.registerCollisionCreateFunc(CYLINDER_SHAPE_PROXYTYPE, TERRAIN_SHAPE_PROXYTYPE,
                                           &s.wheel_contact);
  s.dispatcher.registerCollisionCreateFunc(TERRAIN_SHAPE_PROXYTYPE, CYLINDER_SHAPE_PROXYTYPE,
                                           &s.wheel_contact_swapped);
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
}

void PhysicsWorld::step(robot::TimeNs t_after) {
  Impl& s = *impl_;
  for (std::size_t i = 0; i < s.moving.size(); ++i) {
    s.moving[i]->getMotionState()->setWorldTransform(
        bt(s.world->moving_objects()[i].T_world_object(t_after, s.world->terrain())));
  }
  s.apply_motors();  // the brakes' hold loop runs at the physics rate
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
      eig(s.chassis->getLinearVelocity()) +
      w.cross(state.T_world_base.translation() - T_world_com.translation());
  for (std::size_t i = 0; i < s.hinges.size(); ++i) {
    state.wheel_angles.push_back(s.joint_angle(i) - s.initial_angles[i]);
    const Eigen::Vector3d axis_world =
        state.T_world_base.linear() *
        s.robot->bodies[s.robot->wheels[i].body].T_parent_body.linear() *
        s.robot->bodies[s.robot->wheels[i].body].axis_body;
    state.wheel_rates.push_back((eig(s.wheels[i]->getAngularVelocity()) - w).dot(axis_world));
  }
  return state;
}

std::vector<int> PhysicsWorld::object_contacts() const {
  const Impl& s = *impl_;
  std::vector<int> objects;
  const auto is_robot = [&](const btCollisionObject* o) {
    return o == s.chassis || std::find(s.wheels.begin(), s.wheels.end(), o) != s.wheels.end();
  };
  const int n = s.dispatcher.getNumManifolds();
  for (int m = 0; m < n; ++m) {
    const btPersistentManifold* manifold = s.dispatcher.getManifoldByIndexInternal(m);
    const bool robot0 = is_robot(manifold->getBody0());
    if (!robot0 && !is_robot(manifold->getBody1())) continue;
    const btCollisionObject* other = robot0 ? manifold->getBody1() : manifold->getBody0();
    for (int p = 0; p < manifold->getNumContacts(); ++p) {
      const btManifoldPoint& cp = manifold->getContactPoint(p);
      if (cp.getDistance() > 0.005f) continue;  // a touch, not a near miss
      int object = -1;
      if (other->getUserIndex() == kTagMoving) {
        object = other->getUserIndex2();
      } else if (other == s.static_bodies.back() && s.static_bodies.size() == 2) {
        const int triangle = robot0 ? cp.m_index1 : cp.m_index0;
        const std::size_t global =
            s.object_surface.offset + static_cast<std::size_t>(std::max(triangle, 0));
        if (global < s.world->triangle_object().size()) object = s.world->triangle_object()[global];
      }
      if (object >= 0 && std::find(objects.begin(), objects.end(), object) == objects.end()) {
        objects.push_back(object);
      }
    }
  }
  return objects;
}

}  // namespace crossbench::sim
