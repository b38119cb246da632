#include "sim/laser/embree_scene.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <numbers>
#include <stdexcept>

namespace crossbench::sim::laser {
namespace {

robot::TriangleMesh sphere_mesh(double radius, int rings = 8, int segments = 16) {
  robot::TriangleMesh m;
  for (int r = 0; r <= rings; ++r) {
    const double polar = std::numbers::pi * r / rings;
    for (int s = 0; s < segments; ++s) {
      const double a = 2.0 * std::numbers::pi * s / segments;
      m.vertices.emplace_back(radius * std::sin(polar) * std::cos(a),
                              radius * std::sin(polar) * std::sin(a), radius * std::cos(polar));
    }
  }
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      const int a = r * segments + s, b = r * segments + (s + 1) % segments;
      m.triangles.emplace_back(a, a + segments, b);
      m.triangles.emplace_back(b, a + segments, b + segments);
    }
  }
  return m;
}

robot::TriangleMesh shape_mesh(const robot::Shape& shape) {
  switch (shape.kind) {
    case robot::Shape::Kind::kBox:
      return box_mesh(shape.box_size);
    case robot::Shape::Kind::kCylinder:
      return cylinder_mesh(shape.radius, shape.length);
    case robot::Shape::Kind::kSphere:
      return sphere_mesh(shape.radius);
    case robot::Shape::Kind::kMesh:
      return shape.mesh;
  }
  return {};
}

// Whether a body is a wheel that turns on the base about an axis its every collision shape
// is round about (cylinders along it, spheres, centred on it): turning leaves its surface
// where it is, to the 1.5 mm of a 24-sided cylinder's facets, so it can ride in the base's
// scene, which is rigid about the sensor (as one instance, before the base had a scene of
// its own: laser 3.3 against 3.6 ms per simulated second on the flagship with one instance
// per wheel, alternating runs).
bool turns_in_place(const robot::Body& body) {
  if (body.parent != 0 || body.joint_type != robot::JointType::kContinuous) return false;
  const Eigen::Vector3d& axis = body.axis_body;
  for (const auto& c : body.collisions) {
    const Eigen::Vector3d centre = c.T_body_shape.translation();
    if ((centre - centre.dot(axis) * axis).norm() > 1e-6) return false;
    switch (c.shape.kind) {
      case robot::Shape::Kind::kSphere:
        break;
      case robot::Shape::Kind::kCylinder:
        if (std::abs(std::abs(c.T_body_shape.linear().col(2).dot(axis)) - 1.0) > 1e-6) return false;
        break;
      default:
        return false;
    }
  }
  return true;
}

void check(RTCDevice device, const char* what) {
  if (rtcGetDeviceError(device) != RTC_ERROR_NONE)
    throw std::runtime_error(std::string("Embree: ") + what);
}

}  // namespace

struct EmbreeScene::Impl {
  RTCDevice device = nullptr;
  // The static triangles, traced directly: no instance level and no commit after the build.
  RTCScene statics = nullptr;
  // The robot's base with its wheels that are round about their axles, in the base frame:
  // rays are brought into that frame instead of the scene being moved, so it is never
  // committed again either.
  RTCScene robot_scene = nullptr;
  Eigen::AlignedBox3f robot_box;  // its bounds, base frame
  // Moving objects and the robot's other bodies as instances, committed each step; traced
  // only when it holds any.
  RTCScene top = nullptr;
  std::vector<RTCScene> scenes;  // released at the end
  const World* world = nullptr;
  const robot::RobotModel* robot = nullptr;
  // The robot's base pose as of the last update(), and as floats for the rays.
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();
  Eigen::Matrix3f R_world_base = Eigen::Matrix3f::Identity();
  Eigen::Vector3f t_world_base = Eigen::Vector3f::Zero();

  // Per top-level instance: what it is.
  struct Instance {
    RTCGeometry geometry = nullptr;
    int object = -1;      // moving object index into World::moving_objects(), or -1
    int robot_body = -1;  // RobotModel::bodies index, or -1
    int material = -1;
  };
  std::vector<Instance> instances;
  // Per instance, beside `instances` as HitLookup reads them: object to world rotation (for
  // normals) and material; one entry more, robot_hit's, for hits on robot_scene.
  std::vector<Eigen::Matrix3f> rotations;
  std::vector<int> materials;
  unsigned robot_hit = 0;  // the inst_id given to hits on robot_scene
  std::uint64_t serial = 0;

  RTCScene make_scene(const robot::TriangleMesh& mesh, RTCBuildQuality quality) {
    RTCScene scene = rtcNewScene(device);
    rtcSetSceneBuildQuality(scene, quality);
    // Robust mode keeps the triangle test watertight: a scanner's rays run along grid lines
    // of the terrain (x = const from a sensor on a grid line) and would fall through the
    // shared edges otherwise.
    rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);
    RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    // Embree's own buffers: they come with the padding its SIMD loads need past the end.
    auto* vertices = static_cast<float*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                3 * sizeof(float), mesh.vertices.size()));
    auto* indices = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(unsigned), mesh.triangles.size()));
    check(device, "cannot allocate geometry buffers");
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
      std::memcpy(vertices + 3 * i, mesh.vertices[i].data(), 12);
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
      for (int k = 0; k < 3; ++k) indices[3 * i + k] = static_cast<unsigned>(mesh.triangles[i][k]);
    }
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(scene, geometry);
    rtcReleaseGeometry(geometry);
    rtcCommitScene(scene);
    check(device, "cannot build scene");
    scenes.push_back(scene);
    return scene;
  }

  unsigned add_instance(RTCScene scene, const Instance& info) {
    RTCGeometry instance = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(instance, scene);
    rtcSetGeometryTransform(instance, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR,
                            Eigen::Matrix<float, 3, 4>::Identity().eval().data());
    rtcCommitGeometry(instance);
    const unsigned id = rtcAttachGeometry(top, instance);
    if (id >= instances.size()) {
      instances.resize(id + 1);
      rotations.resize(id + 1, Eigen::Matrix3f::Identity());
      materials.resize(id + 1, -1);
    }
    instances[id] = info;
    instances[id].geometry = instance;
    materials[id] = info.material;
    return id;
  }

  void set_transform(unsigned id, const Eigen::Isometry3d& T) {
    const Eigen::Matrix<float, 3, 4> m = T.matrix().topRows<3>().cast<float>();
    rtcSetGeometryTransform(instances[id].geometry, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, m.data());
    rtcCommitGeometry(instances[id].geometry);
    rotations[id] = m.leftCols<3>();
  }

  // Rays [begin, end), already traced against the rest, against the robot's base: those
  // that can reach its bounds go, in the base frame, as one more stream; a nearer hit there
  // replaces theirs, with its normal turned into the world frame.
  void trace_robot(std::vector<TracedRay>& rays, std::size_t begin, std::size_t end) const;

  void set_base_hit(TracedRay& ray, float range, const Eigen::Vector3f& normal,
                    unsigned primitive) const {
    ray.t_far = range;
    ray.ng_x = normal.x(), ray.ng_y = normal.y(), ray.ng_z = normal.z();
    ray.prim_id = primitive;
    ray.geom_id = 0;
    ray.inst_id = robot_hit;
  }
};

EmbreeScene::EmbreeScene(const World& world, const robot::RobotModel& robot)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  static std::atomic<std::uint64_t> scenes_built{0};
  s.serial = ++scenes_built;
  s.world = &world;
  s.robot = &robot;
  s.device = rtcNewDevice(kEmbreeDeviceConfig);
  if (s.device == nullptr) throw std::runtime_error("Embree: cannot create a device");
  s.top = rtcNewScene(s.device);
  // Dynamic: the top level is committed every physics step (its instances move); the flag
  // makes that commit cheaper (laser 5.2-5.3 against 5.5-5.6 ms per simulated second on the
  // flagship, alternating runs, when the robot was one of them). LOW quality on it as well
  // was slower (6.1-6.3 ms).
  rtcSetSceneFlags(s.top, RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_DYNAMIC);
  // LOW builds 2.5x faster than MEDIUM and traces terrain as fast (measured, DESIGN.md).
  s.statics = s.make_scene(world.static_mesh(), RTC_BUILD_QUALITY_LOW);
  for (std::size_t i = 0; i < world.moving_objects().size(); ++i) {
    const MovingObject& m = world.moving_objects()[i];
    s.add_instance(s.make_scene(m.mesh, RTC_BUILD_QUALITY_MEDIUM),
                   {nullptr, static_cast<int>(i), -1, m.material});
  }
  for (std::size_t b = 0; b < robot.bodies.size(); ++b) {
    if (b > 0 && turns_in_place(robot.bodies[b])) continue;  // in the base's mesh
    robot::TriangleMesh mesh;
    for (const auto& c : robot.bodies[b].collisions)
      mesh.append(shape_mesh(c.shape), c.T_body_shape);
    for (std::size_t w = 1; b == 0 && w < robot.bodies.size(); ++w) {
      const robot::Body& wheel = robot.bodies[w];
      if (!turns_in_place(wheel)) continue;
      for (const auto& c : wheel.collisions)
        mesh.append(shape_mesh(c.shape), wheel.T_parent_body * c.T_body_shape);
    }
    if (mesh.empty()) continue;
    if (b == 0) {
      s.robot_scene = s.make_scene(mesh, RTC_BUILD_QUALITY_MEDIUM);
      for (const auto& v : mesh.vertices) s.robot_box.extend(v.cast<float>());
      continue;
    }
    s.add_instance(s.make_scene(mesh, RTC_BUILD_QUALITY_MEDIUM),
                   {nullptr, -1, static_cast<int>(b), robot_material()});
  }
  s.robot_hit = static_cast<unsigned>(s.instances.size());
  s.rotations.resize(s.robot_hit + 1, Eigen::Matrix3f::Identity());
  s.materials.resize(s.robot_hit + 1, -1);
  s.materials[s.robot_hit] = robot_material();
  s.instances.resize(s.robot_hit + 1);
  s.instances[s.robot_hit].robot_body = 0;
  rtcCommitScene(s.top);
  update(0, Eigen::Isometry3d::Identity(), std::vector<double>(robot.wheels.size(), 0.0));
}

EmbreeScene::~EmbreeScene() {
  Impl& s = *impl_;
  rtcReleaseScene(s.top);
  for (RTCScene scene : s.scenes) rtcReleaseScene(scene);
  rtcReleaseDevice(s.device);
}

int EmbreeScene::robot_material() const {
  return static_cast<int>(impl_->world->materials().size());
}

void EmbreeScene::update(robot::TimeNs t, const Eigen::Isometry3d& T_world_base,
                         const std::vector<double>& wheel_angles) {
  Impl& s = *impl_;
  s.T_world_base = T_world_base;
  s.R_world_base = T_world_base.linear().cast<float>();
  s.t_world_base = T_world_base.translation().cast<float>();
  if (s.robot_hit == 0) return;  // no instance: nothing to move or commit
  for (unsigned id = 0; id < s.robot_hit; ++id) {
    const Impl::Instance& instance = s.instances[id];
    if (instance.geometry == nullptr) continue;
    if (instance.object >= 0) {
      s.set_transform(
          id, s.world->moving_objects()[instance.object].T_world_object(t, s.world->terrain()));
    } else if (instance.robot_body >= 0) {
      const robot::Body& body = s.robot->bodies[instance.robot_body];
      Eigen::Isometry3d T = T_world_base;
      if (body.parent >= 0) {
        double angle = 0.0;
        for (std::size_t w = 0; w < s.robot->wheels.size(); ++w) {
          if (s.robot->wheels[w].body == instance.robot_body && w < wheel_angles.size())
            angle = wheel_angles[w];
        }
        T = T * body.T_parent_body * Eigen::AngleAxisd(angle, body.axis_body);
      }
      s.set_transform(id, T);
    }
  }
  rtcCommitScene(s.top);
}

// TracedRay is traced as an RTCRayHit: the same size, alignment and offsets.
static_assert(sizeof(TracedRay) == sizeof(RTCRayHit) && alignof(TracedRay) == alignof(RTCRayHit));
static_assert(RTC_MAX_INSTANCE_LEVEL_COUNT == 1);
static_assert(offsetof(TracedRay, org_x) == offsetof(RTCRayHit, ray.org_x));
static_assert(offsetof(TracedRay, t_near) == offsetof(RTCRayHit, ray.tnear));
static_assert(offsetof(TracedRay, dir_x) == offsetof(RTCRayHit, ray.dir_x));
static_assert(offsetof(TracedRay, time) == offsetof(RTCRayHit, ray.time));
static_assert(offsetof(TracedRay, t_far) == offsetof(RTCRayHit, ray.tfar));
static_assert(offsetof(TracedRay, mask) == offsetof(RTCRayHit, ray.mask));
static_assert(offsetof(TracedRay, id) == offsetof(RTCRayHit, ray.id));
static_assert(offsetof(TracedRay, flags) == offsetof(RTCRayHit, ray.flags));
static_assert(offsetof(TracedRay, ng_x) == offsetof(RTCRayHit, hit.Ng_x));
static_assert(offsetof(TracedRay, u) == offsetof(RTCRayHit, hit.u));
static_assert(offsetof(TracedRay, prim_id) == offsetof(RTCRayHit, hit.primID));
static_assert(offsetof(TracedRay, geom_id) == offsetof(RTCRayHit, hit.geomID));
static_assert(offsetof(TracedRay, inst_id) == offsetof(RTCRayHit, hit.instID));
static_assert(RTC_INVALID_GEOMETRY_ID == 0xFFFFFFFFu);

namespace {

// Rays go to Embree as one stream in emission order with the COHERENT flag: neighbouring
// pulses of a scanner cross the same BVH nodes, and rtcIntersect1M on such streams traced
// 3.6x faster than single rays here, while 8/16-wide packets gained only 1.2-1.4x.
void intersect(RTCScene scene, TracedRay* rays, std::size_t count) {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcIntersect1M(scene, &context, reinterpret_cast<RTCRayHit*>(rays), static_cast<unsigned>(count),
                 sizeof(RTCRayHit));
}

// Whether the segment from `o` along `d` up to `t` meets the box (slabs).
bool reaches(const Eigen::AlignedBox3f& box, const Eigen::Vector3f& o, const Eigen::Vector3f& d,
             float t_near, float t) {
  float lo = t_near, hi = t;
  for (int k = 0; k < 3; ++k) {
    const float inverse = 1.f / d[k];  // +-inf for d[k] = 0: the slab is all or nothing
    float a = (box.min()[k] - o[k]) * inverse, b = (box.max()[k] - o[k]) * inverse;
    if (a > b) std::swap(a, b);
    lo = std::max(lo, a);
    hi = std::min(hi, b);
  }
  return lo <= hi;
}

}  // namespace

void EmbreeScene::Impl::trace_robot(std::vector<TracedRay>& rays, std::size_t begin,
                                    std::size_t end) const {
  // Per thread: trace() runs on several threads at once over parts of one ray vector.
  thread_local std::vector<TracedRay> local;
  thread_local std::vector<std::size_t> which;
  local.clear();
  which.clear();
  const Eigen::Matrix3f R_base_world = R_world_base.transpose();
  for (std::size_t i = begin; i < end; ++i) {
    const TracedRay& r = rays[i];
    const Eigen::Vector3f o =
        R_base_world * (Eigen::Vector3f(r.org_x, r.org_y, r.org_z) - t_world_base);
    const Eigen::Vector3f d = R_base_world * Eigen::Vector3f(r.dir_x, r.dir_y, r.dir_z);
    if (!reaches(robot_box, o, d, r.t_near, r.t_far)) continue;
    local.emplace_back().set(o, d, r.t_near, r.t_far);
    which.push_back(i);
  }
  if (local.empty()) return;
  intersect(robot_scene, local.data(), local.size());
  for (std::size_t k = 0; k < local.size(); ++k) {
    const TracedRay& q = local[k];
    if (!q.hit()) continue;  // nothing nearer than the hit it had
    set_base_hit(rays[which[k]], q.t_far, R_world_base * Eigen::Vector3f(q.ng_x, q.ng_y, q.ng_z),
                 q.prim_id);
  }
}

void EmbreeScene::trace(std::vector<TracedRay>& rays, std::size_t begin, std::size_t end) const {
  if (begin >= end) return;
  // Everything but the base, then the base where it is nearer.
  trace_except_base(rays, begin, end);
  if (impl_->robot_scene != nullptr) impl_->trace_robot(rays, begin, end);
}

void EmbreeScene::trace_except_base(std::vector<TracedRay>& rays, std::size_t begin,
                                    std::size_t end) const {
  if (begin >= end) return;
  const Impl& s = *impl_;
  // The statics first, then the instances where nearer. A hit on the statics keeps inst_id
  // invalid.
  intersect(s.statics, rays.data() + begin, end - begin);
  if (s.robot_hit > 0) intersect(s.top, rays.data() + begin, end - begin);
}

void EmbreeScene::trace_base(std::vector<TracedRay>& rays) const {
  if (impl_->robot_scene != nullptr && !rays.empty())
    intersect(impl_->robot_scene, rays.data(), rays.size());
}

void EmbreeScene::set_base_hit(TracedRay& ray, float range, const Eigen::Vector3f& normal,
                               unsigned primitive) const {
  impl_->set_base_hit(ray, range, normal, primitive);
}

Eigen::Isometry3d EmbreeScene::T_world_base() const { return impl_->T_world_base; }

std::uint64_t EmbreeScene::serial() const { return impl_->serial; }

HitLookup EmbreeScene::lookup() const {
  const Impl& s = *impl_;
  HitLookup l;
  l.terrain_triangles = s.world->terrain_triangle_count();
  l.triangle_material = s.world->triangle_material().data();
  // Terrain triangles come first and share one material: no lookup in tables of millions
  // of entries (a cache miss a pulse) for the ground.
  l.terrain_material = l.terrain_triangles > 0 ? l.triangle_material[0] : 0;
  l.instance_rotation = s.rotations.data();
  l.instance_material = s.materials.data();
  return l;
}

Hit EmbreeScene::hit(const TracedRay& ray) const {
  Hit h;
  if (!ray.hit()) return h;
  const Impl& s = *impl_;
  // The static scene's normals are in the world frame, as are those of the robot's base (see
  // trace_robot); a moving instance's normal (given by Embree in the instanced scene's frame)
  // turns with it.
  const bool on_statics = ray.inst_id == TracedRay::kInvalid;
  Eigen::Vector3f n(ray.ng_x, ray.ng_y, ray.ng_z);
  if (!on_statics) n = s.rotations[ray.inst_id] * n;
  n.normalize();
  if (n.x() * ray.dir_x + n.y() * ray.dir_y + n.z() * ray.dir_z > 0.f) n = -n;
  h.range = ray.t_far;
  h.normal = n;
  h.material = lookup().incidence(ray).material;
  if (on_statics) {
    if (ray.prim_id >= s.world->terrain_triangle_count())
      h.object = s.world->triangle_object()[ray.prim_id];
  } else {
    const Impl::Instance& info = s.instances[ray.inst_id];
    h.object = info.object >= 0 ? s.world->moving_objects()[info.object].object : -1;
    h.robot = info.robot_body >= 0;
  }
  return h;
}

}  // namespace crossbench::sim::laser
