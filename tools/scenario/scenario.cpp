#include "tools/scenario/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>
#include <tuple>

#include "robot/input_error.hpp"
#include "tools/scenario/overrides.hpp"
#include "tools/scenario/yaml_reader.hpp"

namespace crossbench::tools {
namespace {

namespace fs = std::filesystem;
using robot::InputError;
using robot::InputProblem;

constexpr double kDeg = std::numbers::pi / 180.0;

class ScenarioParser {
 public:
  ScenarioParser(const fs::path& file, Diagnostics& diagnostics)
      : dir_(file.parent_path()), d_(diagnostics) {}

  void read(MapReader root, Scenario& s) {
    s.name = root.text("name", s.file.stem().string());
    s.seed = root.unsigned_integer("seed", 1);
    s.simulation.seed = s.seed;
    read_world(root.map("world"), s.world);
    read_robot(root.map("robot"), s);
    read_mission(root.map("mission"), s.world.terrain, s.simulation.mission, s.navigator,
                 s.prior_map_cell_m);
    read_verdicts(root.map("verdicts"), s.simulation.verdicts);
    read_simulation(root.map("simulation"), s.simulation);
    s.autonomy = root.choice("autonomy", "go_to_goal", {"go_to_goal", "navigator"});
    autonomy_node_ = root.at("autonomy");
    read_controller(root.map("controller"), s.controller);
    read_mapping(root.map("mapping"), s.mapping);
    if (root.has("localization")) localization_node_ = root.at("localization");
    read_localization(root.map("localization"), s);
    read_planner(root.map("planner"), s.navigator);
    if (s.navigator.ompl) s.navigator.ompl->seed = static_cast<std::uint32_t>(s.seed);
    if (root.has("expect")) read_expect(root.map("expect"), s.expect);
    const auto sensors = root.maps("sensors");
    for (std::size_t i = 0; i < sensors.size(); ++i) {
      s.simulation.lasers.push_back(read_laser(sensors[i], i, s.laser_mount));
    }
    const auto faults = root.maps("faults");
    for (std::size_t i = 0; i < faults.size(); ++i)
      s.simulation.faults.push_back(read_fault(faults[i], s.simulation.lasers));
    apply_motor_stalls(s.simulation.faults, s.simulation.lasers);
    for (std::size_t i = 0; i < s.simulation.lasers.size(); ++i) {
      SensorGeometry g;
      g.name = s.simulation.lasers[i].name;
      if (const auto& fan = fan_configs_[i]) {
        g.rotating_mount = true;
        g.mount.axis = Eigen::Vector3d(fan->mount_axis_x, fan->mount_axis_y, fan->mount_axis_z);
        g.mount.rev_per_s = fan->mount_rev_per_s;
      }
      g.calibration = calibrations_[i];
      s.sensor_geometry.push_back(g);
    }
    if (s.localization == "slam" && s.simulation.lasers.empty()) {
      d_.error(localization_node_, "localization.method",
               "SLAM needs a scanner: add one under sensors");
    }
    if (s.autonomy == "navigator" && s.simulation.lasers.empty()) {
      d_.error(autonomy_node_, "autonomy", "the navigator needs a scanner: add one under sensors");
    }
    root.finish();
  }

 private:
  YAML::Node autonomy_node_;
  YAML::Node localization_node_;

  void read_world(MapReader w, sim::WorldConfig& world) {
    world.materials.clear();
    for (MapReader m : w.maps("materials")) {
      sim::Material mat;
      mat.name = m.text("name", "");
      if (mat.name.empty()) m.error("name", "every material needs a name");
      mat.friction = m.number("friction", mat.friction, Range::non_negative());
      mat.rolling_resistance =
          m.number("rolling_resistance", mat.rolling_resistance, Range::between(0.0, 1.0));
      mat.reflectivity = m.number("reflectivity", mat.reflectivity, Range::between(0.0, 1.0));
      mat.critical_incidence =
          m.angle_deg("critical_incidence_deg", 80.0, Range::between(0.0, 90.0));
      mat.specular = m.boolean("specular", mat.specular);
      mat.specular_cone = m.angle_deg("specular_cone_deg", 5.7, Range::between(0.0, 90.0));
      m.finish();
      world.materials.push_back(mat);
    }
    if (world.materials.empty()) world.materials.push_back(sim::Material{});
    read_terrain(w.map("terrain"), world.terrain);
    const auto objects = w.maps("objects");
    for (std::size_t i = 0; i < objects.size(); ++i)
      world.objects.push_back(read_object(objects[i], i));
    w.finish();
    const auto known = [&](const std::string& name) {
      for (const auto& m : world.materials) {
        if (m.name == name) return true;
      }
      return false;
    };
    if (!known(world.terrain.material))
      material_errors_.push_back({"world.terrain.material", world.terrain.material});
    for (std::size_t i = 0; i < world.objects.size(); ++i) {
      if (!known(world.objects[i].material)) {
        material_errors_.push_back(
            {"world.objects[" + std::to_string(i) + "].material", world.objects[i].material});
      }
    }
  }

  void read_terrain(MapReader t, sim::TerrainConfig& terrain) {
    terrain.size_x_m = t.number("size_x_m", terrain.size_x_m, Range::positive());
    terrain.size_y_m = t.number("size_y_m", terrain.size_y_m, Range::positive());
    terrain.resolution_m =
        t.number("resolution_m", terrain.resolution_m, Range::between(0.01, 10.0));
    terrain.material = t.text("material", world_default_material());
    constexpr double kMaxNodes = 25e6;  // 100 MB of heights: beyond that, a typo rather than a plan
    if ((terrain.size_x_m / terrain.resolution_m) * (terrain.size_y_m / terrain.resolution_m) >
        kMaxNodes) {
      t.error("resolution_m",
              "terrain grid would exceed 25 million nodes; use a coarser resolution");
    }
    for (MapReader z : t.maps("clear_zones")) {
      sim::ClearZone zone;
      const double x = z.number("x", 0.0);
      zone.centre = Eigen::Vector2d(x, z.number("y", 0.0));
      zone.radius_m = z.number("radius_m", 2.0, Range::positive());
      z.finish();
      terrain.clear_zones.push_back(zone);
    }
    for (MapReader g : t.maps("generators")) {
      const std::string type = g.choice(
          "type", "",
          {"flat", "plane", "fractal", "craters", "rocks", "step", "ramp", "heightmap", "geotiff"});
      if (!g.has("type")) g.error("type", "every generator needs a type");
      if (type == "flat") {
        terrain.generators.push_back(sim::FlatTerrain{g.number("height_m", 0.0)});
      } else if (type == "plane") {
        sim::PlaneTerrain p;
        p.slope = g.angle_deg("slope_deg", 0.0, Range::between(-80.0, 80.0));
        p.uphill_direction = g.angle_deg("uphill_deg", 0.0);
        p.offset_m = g.number("offset_m", 0.0);
        terrain.generators.push_back(p);
      } else if (type == "fractal") {
        sim::FractalTerrain f;
        f.rms_height_m = g.number("rms_height_m", f.rms_height_m, Range::non_negative());
        f.hurst = g.number("hurst", f.hurst, Range::between(0.0, 1.0));
        f.min_wavelength_m = g.number("min_wavelength_m", f.min_wavelength_m, Range::positive());
        f.max_wavelength_m = g.number("max_wavelength_m", f.max_wavelength_m, Range::positive());
        if (f.max_wavelength_m < f.min_wavelength_m)
          g.error("max_wavelength_m", "must be at least min_wavelength_m");
        terrain.generators.push_back(f);
      } else if (type == "craters") {
        sim::CraterTerrain c;
        c.count = g.integer("count", 5, Range::between(0, 10000));
        c.min_radius_m = g.number("min_radius_m", c.min_radius_m, Range::positive());
        c.max_radius_m = g.number("max_radius_m", c.max_radius_m, Range::positive());
        c.depth_ratio = g.number("depth_ratio", c.depth_ratio, Range::between(0.0, 2.0));
        c.rim_ratio = g.number("rim_ratio", c.rim_ratio, Range::between(0.0, 1.0));
        if (c.max_radius_m < c.min_radius_m)
          g.error("max_radius_m", "must be at least min_radius_m");
        terrain.generators.push_back(c);
      } else if (type == "rocks") {
        sim::RockTerrain r;
        r.count = g.integer("count", 20, Range::between(0, 100000));
        r.min_radius_m = g.number("min_radius_m", r.min_radius_m, Range::positive());
        r.max_radius_m = g.number("max_radius_m", r.max_radius_m, Range::positive());
        r.height_ratio = g.number("height_ratio", r.height_ratio, Range::between(0.0, 5.0));
        if (r.max_radius_m < r.min_radius_m)
          g.error("max_radius_m", "must be at least min_radius_m");
        terrain.generators.push_back(r);
      } else if (type == "step") {
        sim::StepTerrain st;
        st.direction = g.angle_deg("direction_deg", 0.0);
        st.at_m = g.number("at_m", 0.0);
        st.height_m = g.number("height_m", st.height_m);
        st.region = read_region(g);
        terrain.generators.push_back(st);
      } else if (type == "ramp") {
        sim::RampTerrain r;
        r.direction = g.angle_deg("direction_deg", 0.0);
        r.from_m = g.number("from_m", r.from_m);
        r.to_m = g.number("to_m", r.to_m);
        r.height_m = g.number("height_m", r.height_m);
        if (!(r.to_m > r.from_m)) g.error("to_m", "must be greater than from_m");
        r.region = read_region(g);
        terrain.generators.push_back(r);
      } else if (type == "heightmap") {
        sim::HeightmapTerrain h;
        h.file = g.file("file", dir_);
        if (h.file.empty()) g.error("file", "a heightmap needs a PNG file");
        if (!h.file.empty() && !fs::is_regular_file(h.file))
          g.error("file", "file not found: " + h.file.string());
        h.metres_per_pixel = g.number("metres_per_pixel", h.metres_per_pixel, Range::positive());
        h.height_scale_m = g.number("height_scale_m", h.height_scale_m);
        h.offset_m = g.number("offset_m", h.offset_m);
        if (g.has("origin")) h.origin = read_xy(g.map("origin"));
        terrain.generators.push_back(h);
      } else if (type == "geotiff") {
        sim::GeoTiffTerrain h;
        h.file = g.file("file", dir_);
        if (h.file.empty()) g.error("file", "a geotiff terrain needs a GeoTIFF file");
        if (!h.file.empty() && !fs::is_regular_file(h.file))
          g.error("file", "file not found: " + h.file.string());
        if (g.has("origin")) h.origin = read_xy(g.map("origin"));
        h.offset_m = g.number("offset_m", h.offset_m);
        h.height_scale = g.number("height_scale", h.height_scale, Range::positive());
        h.no_data_m = g.optional_number("no_data_m");
        terrain.generators.push_back(h);
      } else if (type == "mesh") {
        sim::MeshTerrain m;
        m.file = g.file("file", dir_);
        if (m.file.empty()) g.error("file", "a mesh terrain needs a mesh file (STL, OBJ, ...)");
        if (!m.file.empty() && !fs::is_regular_file(m.file))
          g.error("file", "file not found: " + m.file.string());
        if (auto scale = g.vector("scale", 3, Range::positive()))
          for (int k = 0; k < 3; ++k) m.scale[k] = (*scale)[k];
        if (auto offset = g.vector("offset_m", 3))
          for (int k = 0; k < 3; ++k) m.offset[k] = (*offset)[k];
        terrain.generators.push_back(m);
      }
      g.finish();
    }
    t.finish();
  }

  // `{x: .., y: ..}`, both required.
  static Eigen::Vector2d read_xy(MapReader m) {
    if (!m.has("x")) m.error("x", "missing");
    if (!m.has("y")) m.error("y", "missing");
    const Eigen::Vector2d p(m.number("x", 0.0), m.number("y", 0.0));
    m.finish();
    return p;
  }

  // `{x_m: [min, max], y_m: [min, max]}` into min[axis], max[axis]; an interval not given (or
  // given wrong, which is reported) leaves its axis as it was, and with `record_defaults` the
  // resolved copy shows it.
  template <class Corner>
  static void read_box(MapReader r, Corner& min, Corner& max, bool record_defaults = false) {
    for (int axis = 0; axis < 2; ++axis) {
      const std::string key = axis == 0 ? "x_m" : "y_m";
      const auto v = record_defaults
                         ? std::optional(r.vector(key, Eigen::Vector2d(min[axis], max[axis])))
                         : r.vector(key, 2);
      if (v) {
        if (!((*v)[1] > (*v)[0])) {
          r.error(key, "must be [min, max] with max > min");
          continue;
        }
        min[axis] = (*v)[0];
        max[axis] = (*v)[1];
      }
    }
    r.finish();
  }

  // `region: {x_m: [min, max], y_m: [min, max]}`, either interval optional.
  static sim::Region read_region(MapReader& g) {
    sim::Region region;
    if (g.has("region")) read_box(g.map("region"), region.min, region.max);
    return region;
  }

  static std::string world_default_material() { return "default"; }

  sim::ObjectConfig read_object(MapReader o, std::size_t index) {
    sim::ObjectConfig obj;
    obj.name = o.text("name", "object" + std::to_string(index));
    const std::string shape = o.choice("shape", "box", {"box", "cylinder", "mesh"});
    if (shape == "box") {
      obj.kind = sim::ObjectConfig::Kind::kBox;
      if (auto size = o.vector("size_m", 3, Range::positive())) obj.box_size = *size;
    } else if (shape == "cylinder") {
      obj.kind = sim::ObjectConfig::Kind::kCylinder;
      obj.radius_m = o.number("radius_m", obj.radius_m, Range::positive());
      obj.length_m = o.number("length_m", obj.length_m, Range::positive());
    } else {
      obj.kind = sim::ObjectConfig::Kind::kMesh;
      obj.mesh_file = o.file("file", dir_);
      if (obj.mesh_file.empty() || !fs::is_regular_file(obj.mesh_file))
        o.error("file", "mesh file not found: '" + obj.mesh_file.string() + "'");
      if (auto scale = o.vector("scale", 3, Range::positive())) obj.mesh_scale = *scale;
    }
    MapReader pose = o.map("pose");
    obj.position = Eigen::Vector3d(pose.number("x", 0.0), pose.number("y", 0.0), 0.0);
    obj.z = pose.optional_number("z");
    obj.rpy = Eigen::Vector3d(pose.angle_deg("roll_deg", 0.0), pose.angle_deg("pitch_deg", 0.0),
                              pose.angle_deg("yaw_deg", 0.0));
    pose.finish();
    obj.material = o.text("material", world_default_material());
    MapReader path = o.map("path");
    for (MapReader p : path.maps("waypoints")) {
      obj.path.emplace_back(p.number("x", 0.0), p.number("y", 0.0));
      p.finish();
    }
    obj.speed_mps = path.number("speed_mps", obj.speed_mps, Range::positive());
    obj.loop = path.boolean("loop", obj.loop);
    path.finish();
    o.finish();
    return obj;
  }

  void read_robot(MapReader r, Scenario& s) {
    s.urdf = r.file("urdf", dir_);
    if (s.urdf.empty()) r.error("urdf", "the robot needs a URDF file");
    if (!s.urdf.empty() && !fs::is_regular_file(s.urdf))
      r.error("urdf", "file not found: " + s.urdf.string());
    MapReader start = r.map("start");
    s.simulation.start_xy_yaw = Eigen::Vector3d(start.number("x", 0.0), start.number("y", 0.0),
                                                start.angle_deg("yaw_deg", 0.0));
    start.finish();
    s.laser_mount = r.text("laser_mount", "laser_mount");
    laser_node_ = r.at("laser_mount");
    MapReader limits = r.map("joint_defaults");
    s.robot_options.default_wheel_effort =
        limits.number("wheel_effort_nm", s.robot_options.default_wheel_effort, Range::positive());
    s.robot_options.default_wheel_velocity = limits.number(
        "wheel_velocity_radps", s.robot_options.default_wheel_velocity, Range::positive());
    limits.finish();
    MapReader drive = r.map("drive");
    s.simulation.drive_track_scale = drive.optional_number("track_scale", Range::between(0.5, 5.0));
    drive.finish();
    MapReader imu = r.map("imu");
    sim::ImuConfig& ic = s.simulation.imu;
    ic.rate_hz = imu.number("rate_hz", ic.rate_hz, Range::between(1.0, 2000.0));
    ic.frame = imu.text("frame", ic.frame);
    ic.gyro_noise_density =
        imu.number("gyro_noise_density", ic.gyro_noise_density, Range::non_negative());
    ic.gyro_bias_sigma = imu.number("gyro_bias_sigma", ic.gyro_bias_sigma, Range::non_negative());
    ic.accel_noise_density =
        imu.number("accel_noise_density", ic.accel_noise_density, Range::non_negative());
    ic.accel_bias_sigma =
        imu.number("accel_bias_sigma", ic.accel_bias_sigma, Range::non_negative());
    imu_node_ = imu.at("frame");
    imu.finish();
    MapReader odom = r.map("odometry");
    sim::OdometryConfig& oc = s.simulation.odometry;
    oc.rate_hz = odom.number("rate_hz", oc.rate_hz, Range::between(1.0, 1000.0));
    oc.heading = odom.choice("heading", "gyro", {"gyro", "wheels"}) == "wheels"
                     ? sim::OdometryConfig::Heading::kWheels
                     : sim::OdometryConfig::Heading::kGyro;
    oc.track_scale = odom.number("track_scale", oc.track_scale, Range::between(0.5, 5.0));
    s.simulation.oracle_pose = odom.boolean("oracle_pose", false);
    oc.tilt_time_constant_s =
        odom.number("tilt_time_constant_s", oc.tilt_time_constant_s, Range::between(0.01, 1000.0));
    oc.levelling_s = odom.number("levelling_s", oc.levelling_s, Range::between(0.0, 10.0));
    oc.rest_weight = odom.number("rest_weight", oc.rest_weight, Range::between(1.0, 1000.0));
    odom.finish();
    r.finish();
  }

  void read_mission(MapReader m, const sim::TerrainConfig& terrain, sim::MissionConfig& mission,
                    navigation::NavigatorConfig& navigator, double& prior_map_cell_m) {
    if (m.has("goal")) {
      MapReader goal = m.map("goal");
      mission.waypoints.emplace_back(goal.number("x", 0.0), goal.number("y", 0.0));
      goal.finish();
    }
    for (MapReader w : m.maps("waypoints")) {
      mission.waypoints.emplace_back(w.number("x", 0.0), w.number("y", 0.0));
      w.finish();
    }
    if (m.has("goal") && m.has("waypoints"))
      m.error("waypoints", "give either goal or waypoints, not both");
    if (mission.waypoints.empty()) m.error("goal", "the mission needs a goal or waypoints");
    // The field to keep to: by default the terrain, centred on the world origin.
    robot::OperatingArea area;
    area.max = 0.5 * Eigen::Vector2d(terrain.size_x_m, terrain.size_y_m);
    area.min = -area.max;
    read_box(m.map("area"), area.min, area.max, /*record_defaults=*/true);
    for (std::size_t i = 0; i < mission.waypoints.size(); ++i) {
      const Eigen::Vector2d& w = mission.waypoints[i];
      if (area.contains(w)) continue;
      char what[200];
      std::snprintf(
          what, sizeof what,
          "(%g, %g) lies outside the mission's area, x in [%g, %g] and y in [%g, %g] (%s)", w.x(),
          w.y(), area.min.x(), area.max.x(), area.min.y(), area.max.y(),
          m.has("area") ? "mission.area" : "the terrain, the default");
      m.error(m.has("goal") ? "goal" : "waypoints", what);
    }
    mission.area = area;
    mission.tolerance_m = m.number("tolerance_m", mission.tolerance_m, Range::positive());
    mission.time_limit_s = m.number("time_limit_s", mission.time_limit_s, Range::between(0.1, 1e6));
    navigator.recovery_timeout_s =
        m.number("recovery_timeout_s", navigator.recovery_timeout_s, Range::positive());
    if (m.has("prior_map")) {
      MapReader prior = m.map("prior_map");
      prior_map_cell_m = prior.number("cell_m", 2.0, Range::between(0.2, 100.0));
      prior.finish();
    }
    m.finish();
  }

  void read_verdicts(MapReader v, sim::VerdictConfig& c) {
    c.tip_over_limit = v.angle_deg("tip_over_deg", 60.0, Range::between(1.0, 180.0));
    c.stuck_time_s = v.number("stuck_time_s", c.stuck_time_s, Range::positive());
    c.stuck_progress_m = v.number("stuck_progress_m", c.stuck_progress_m, Range::positive());
    c.collision_ends_run = v.boolean("collision_ends_run", c.collision_ends_run);
    v.finish();
  }

  void read_simulation(MapReader m, sim::SimulatorConfig& c) {
    const double rate =
        m.number("physics_rate_hz", c.physics.rate_hz, Range::between(50.0, 2000.0));
    // The clock is integer nanoseconds: the step must be a whole number of them.
    if (std::abs(1e9 / rate - std::round(1e9 / rate)) > 1e-6)
      m.error("physics_rate_hz", "1e9 / rate must be a whole number of nanoseconds");
    c.physics.rate_hz = rate;
    c.physics.solver_iterations =
        m.integer("solver_iterations", c.physics.solver_iterations, Range::between(1, 500));
    c.autonomy_rate_hz =
        m.number("autonomy_rate_hz", c.autonomy_rate_hz, Range::between(0.1, 1000.0));
    c.trajectory_rate_hz =
        m.number("trajectory_rate_hz", c.trajectory_rate_hz, Range::between(0.1, 1000.0));
    m.finish();
  }

  sim::laser::LaserConfig read_laser(MapReader m, std::size_t index,
                                     const std::string& default_mount) {
    namespace laser = sim::laser;
    const std::string preset = m.choice(
        "preset", "helpmate_spiral", {"helpmate_spiral", "rotating_utm30", "multi_beam16", "csv"});
    laser::LaserConfig c;
    std::optional<laser::RotatingFanConfig> fan;
    std::optional<laser::SpiralConfig> spiral;
    if (preset == "helpmate_spiral") {
      laser::SpiralConfig p;
      p.pulse_rate_hz = m.number("pulse_rate_hz", p.pulse_rate_hz, Range::between(100.0, 1e7));
      p.rpm = m.number("rpm", p.rpm, Range::between(200.0, 900.0));
      p.nod_depth = m.angle_deg("nod_depth_deg", 45.0, Range::between(0.0, 90.0));
      p.revolutions_per_nod =
          m.integer("revolutions_per_nod", p.revolutions_per_nod, Range::between(1, 1000));
      p.slices_per_revolution =
          m.integer("slices_per_revolution", p.slices_per_revolution, Range::between(1, 1000));
      c = laser::helpmate_spiral(p);
      spiral = p;
    } else if (preset == "rotating_utm30") {
      laser::RotatingFanConfig p;
      p.lines_per_second =
          m.number("lines_per_second", p.lines_per_second, Range::between(1.0, 1000.0));
      p.beams = m.integer("beams", p.beams, Range::between(2, 100000));
      p.field_of_view = m.angle_deg("field_of_view_deg", 270.0, Range::between(1.0, 359.0));
      p.mount_rev_per_s =
          m.number("mount_rev_per_s", p.mount_rev_per_s, Range::between(0.01, 100.0));
      if (auto axis = m.vector("mount_axis", 3)) {
        if (axis->norm() < 1e-9)
          m.error("mount_axis", "must not be zero");
        else
          std::tie(p.mount_axis_x, p.mount_axis_y, p.mount_axis_z) =
              std::tuple((*axis)[0], (*axis)[1], (*axis)[2]);
      }
      c = laser::rotating_utm30(p);
      fan = p;
    } else if (preset == "multi_beam16") {
      laser::MultiBeamConfig p;
      p.channels = m.integer("channels", p.channels, Range::between(1, 512));
      p.min_elevation = m.angle_deg("min_elevation_deg", -15.0, Range::between(-90.0, 90.0));
      p.max_elevation = m.angle_deg("max_elevation_deg", 15.0, Range::between(-90.0, 90.0));
      p.rev_per_s = m.number("rev_per_s", p.rev_per_s, Range::between(0.1, 100.0));
      p.azimuth_step = m.angle_deg("azimuth_step_deg", 0.2, Range::between(0.01, 10.0));
      c = laser::multi_beam16(p);
    } else {
      const fs::path file = m.file("file", dir_);
      const double period = m.number("period_s", 0.0, Range::non_negative());
      c = laser::helpmate_spiral();
      c.name = "csv";
      try {
        if (file.empty())
          throw robot::InputError(InputProblem{d_.file(), 0, 0, "", "a csv pattern needs a file"});
        c.pattern = laser::make_csv_pattern(file, period);
      } catch (const InputError& e) {
        m.error("file", e.what());
      }
    }
    c.name = m.text("name", index == 0 ? c.name : c.name + std::to_string(index));
    c.mount_link = m.text("mount_link", default_mount);
    MapReader mount = m.map("mount");
    const double x = mount.number("x", 0.0), y = mount.number("y", 0.0), z = mount.number("z", 0.0);
    const double roll = mount.angle_deg("roll_deg", 0.0), pitch = mount.angle_deg("pitch_deg", 0.0),
                 yaw = mount.angle_deg("yaw_deg", 0.0);
    mount.finish();
    // Upside down, as the report mounted the spiral scanner to look at the ground.
    const bool upside_down = m.boolean("upside_down", false);
    c.T_mount_sensor =
        Eigen::Translation3d(x, y, z) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
        Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
        Eigen::AngleAxisd(roll + (upside_down ? M_PI : 0.0), Eigen::Vector3d::UnitX());
    c.min_range_m = m.number("min_range_m", c.min_range_m, Range::non_negative());
    c.max_range_m = m.number("max_range_m", c.max_range_m, Range::positive());
    if (c.max_range_m <= c.min_range_m) m.error("max_range_m", "must be greater than min_range_m");
    c.reference_reflectivity =
        m.number("reference_reflectivity", c.reference_reflectivity, Range::between(0.01, 1.0));
    c.resolution_m = m.number("resolution_m", c.resolution_m, Range::non_negative());
    c.sigma_near_m = m.number("sigma_m", c.sigma_near_m, Range::non_negative());
    c.sigma_far_m = m.number("sigma_far_m", c.sigma_far_m, Range::non_negative());
    c.sigma_break_m = m.number("sigma_break_m", c.sigma_break_m, Range::positive());
    c.mixed_pixel_jump_m = m.number("mixed_pixel_jump_m", c.mixed_pixel_jump_m, Range::positive());
    c.mixed_pixel_probability =
        m.number("mixed_pixel_probability", c.mixed_pixel_probability, Range::between(0.0, 1.0));
    c.noise = m.boolean("noise", c.noise);
    c.quantize = m.boolean("quantize", c.quantize);
    c.mixed_pixels = m.boolean("mixed_pixels", c.mixed_pixels);
    mount_nodes_.push_back(
        {"sensors[" + std::to_string(index) + "].mount_link", m.at("mount_link"), c.mount_link});
    fan_configs_.push_back(fan);
    spiral_configs_.push_back(spiral);
    calibrations_.push_back(std::nullopt);
    const fs::path calibration = m.file("calibration", dir_);
    if (!calibration.empty()) {
      if (!fan)
        m.error("calibration", "a mount calibration is for the rotating_utm30 preset only");
      else
        calibrations_.back() = read_calibration(m, calibration, c.name);
    }
    m.finish();
    return c;
  }

  // A file that `crossbench calibrate` wrote: its characteristic_deg, for the sensor it names.
  std::optional<mapping::MountCharacteristic> read_calibration(MapReader& m, const fs::path& file,
                                                               const std::string& sensor) {
    if (!fs::is_regular_file(file)) {
      m.error("calibration", "file not found: " + file.string());
      return std::nullopt;
    }
    const auto problem = [&](const YAML::Node& at, const std::string& key,
                             const std::string& message) {
      const YAML::Mark mark = at.Mark();
      d_.add(InputProblem{file.string(), mark.line + 1, mark.column + 1, key, message});
    };
    try {
      const YAML::Node root = YAML::LoadFile(file.string());
      const YAML::Node name = root["sensor"], values = root["characteristic_deg"];
      if (name && name.as<std::string>() != sensor)
        problem(name, "sensor",
                "calibrates '" + name.as<std::string>() + "', not '" + sensor + "'");
      if (!values || !values.IsSequence() || values.size() != 4) {
        problem(values ? values : root, "characteristic_deg", "expected a list of 4 numbers [deg]");
        return std::nullopt;
      }
      mapping::MountCharacteristic c;
      for (std::size_t k = 0; k < 4; ++k) c[k] = values[k].as<double>() * M_PI / 180.0;
      return c;
    } catch (const YAML::Exception& e) {
      d_.add(InputProblem{file.string(), e.mark.line + 1, e.mark.column + 1, "", e.msg});
    }
    return std::nullopt;
  }

  // The maps of the autonomy. The robot's limits default from its geometry once the URDF is
  // read (cross_check): baselines from the wheelbase and track, steps from the wheel radius.
  void read_mapping(MapReader m, mapping::MappingConfig& c) {
    auto& o = c.occupancy;
    auto& e = c.elevation;
    const double res = m.number("resolution_m", o.resolution_m, Range::between(0.01, 1.0));
    o.resolution_m = e.resolution_m = res;
    const double local = m.number("local_size_m", o.local_size_m, Range::between(2.0, 200.0));
    o.local_size_m = e.local_size_m = local;
    const double composite =
        m.number("composite_size_m", o.composite_size_m, Range::between(2.0, 2000.0));
    o.composite_size_m = e.composite_size_m = composite;
    if (composite / res > 20000) {
      d_.error(m.at("composite_size_m"), m.key_path("composite_size_m"),
               "more than 20000 cells per side: use a coarser resolution_m");
    }
    o.p_hit = m.number("p_hit", o.p_hit, Range::between(0.51, 0.99));
    o.p_pass = m.number("p_pass", o.p_pass, Range::between(0.01, 0.49));
    o.obstacle_min_height_m =
        m.number("obstacle_min_height_m", o.obstacle_min_height_m, Range::between(0.0, 10.0));
    o.obstacle_max_height_m =
        m.number("obstacle_max_height_m", o.obstacle_max_height_m, Range::between(0.0, 10.0));
    if (o.obstacle_max_height_m <= o.obstacle_min_height_m) {
      d_.error(m.at("obstacle_max_height_m"), m.key_path("obstacle_max_height_m"),
               "must be above obstacle_min_height_m");
    }
    e.shadow_min_height_m = o.obstacle_min_height_m;
    o.clear_height_m = m.number("clear_height_m", o.clear_height_m, Range::between(0.0, 10.0));
    e.fill = m.choice("occlusion_fill", "minimum", {"minimum", "linear"}) == "linear"
                 ? mapping::OcclusionFill::kLinear
                 : mapping::OcclusionFill::kMinimum;
    auto& l = c.limits;
    l.climb_rad = m.angle_deg("climb_deg", l.climb_rad / kDeg, Range::between(0.0, 89.0));
    l.descent_rad = m.angle_deg("descent_deg", l.descent_rad / kDeg, Range::between(0.0, 89.0));
    l.roll_rad = m.angle_deg("roll_deg", l.roll_rad / kDeg, Range::between(0.0, 89.0));
    l.ramp_rad = m.angle_deg("ramp_deg", l.ramp_rad / kDeg, Range::between(0.0, 89.0));
    step_up_ = m.optional_number("step_up_m", Range::between(0.0, 5.0));
    step_down_ = m.optional_number("step_down_m", Range::between(0.0, 5.0));
    step_window_ = m.optional_number("step_window_m", Range::between(0.01, 2.0));
    c.point_map_voxel_m =
        m.number("point_map_voxel_m", c.point_map_voxel_m, Range::between(0.0, 10.0));
    m.finish();
  }

  void read_localization(MapReader m, Scenario& s) {
    s.localization = m.choice("method", "odometry", {"odometry", "slam"});
    mapping::SurfelSlamConfig& c = s.slam;
    c.local_map.finest_cell_m =
        m.number("finest_cell_m", c.local_map.finest_cell_m, Range::between(0.05, 5.0));
    c.key_pose_distance_m =
        m.number("key_pose_distance_m", c.key_pose_distance_m, Range::between(0.1, 100.0));
    c.edge_radius_m = m.number("edge_radius_m", c.edge_radius_m, Range::between(0.0, 100.0));
    c.start_delay_s = m.number("start_delay_s", c.start_delay_s, Range::between(0.0, 60.0));
    c.start_hold_s = m.number("start_hold_s", c.start_hold_s, Range::between(0.0, 60.0));
    c.prediction_sigma_m =
        m.number("prediction_sigma_m", c.prediction_sigma_m, Range::between(1e-4, 10.0));
    c.prediction_sigma_heading_rad =
        m.angle_deg("prediction_sigma_heading_deg", c.prediction_sigma_heading_rad / kDeg,
                    Range::between(1e-3, 90.0));
    c.prediction_sigma_vertical_m = m.number(
        "prediction_sigma_vertical_m", c.prediction_sigma_vertical_m, Range::between(1e-4, 10.0));
    c.prediction_sigma_tilt_rad =
        m.angle_deg("prediction_sigma_tilt_deg", c.prediction_sigma_tilt_rad / kDeg,
                    Range::between(1e-3, 90.0));
    c.prediction_slip_sigmas =
        m.number("prediction_slip_sigmas", c.prediction_slip_sigmas, Range::between(0.0, 1000.0));
    c.turn_slip_m_per_rad =
        m.number("turn_slip_m_per_rad", c.turn_slip_m_per_rad, Range::between(0.0, 100.0));
    c.ground_refinement = m.boolean("ground_refinement", c.ground_refinement);
    c.ground.resolution_m =
        m.number("ground_resolution_m", c.ground.resolution_m, Range::between(0.05, 1.0));
    m.finish();
  }

  // A motor_stall stops the mount of the rotating scanners it names: their pattern is built
  // again with the stall's interval.
  void apply_motor_stalls(const std::vector<sim::FaultConfig>& faults,
                          std::vector<sim::laser::LaserConfig>& lasers) {
    for (std::size_t i = 0; i < lasers.size(); ++i) {
      const auto stalls = [&](const std::string& motor) {
        std::vector<std::pair<double, double>> out;
        for (const auto& f : faults)
          if (f.type == sim::FaultType::kMotorStall && f.motor == motor &&
              (f.sensor.empty() || f.sensor == lasers[i].name))
            out.emplace_back(f.at_s, f.until_s.value_or(1e12));
        return out;
      };
      if (fan_configs_[i]) {
        sim::laser::RotatingFanConfig p = *fan_configs_[i];
        p.mount_stalls_s = stalls("rotation");
        if (!p.mount_stalls_s.empty()) lasers[i].pattern = sim::laser::make_rotating_fan(p);
      } else if (spiral_configs_[i]) {
        sim::laser::SpiralConfig p = *spiral_configs_[i];
        p.rotation_stalls_s = stalls("rotation");
        p.nod_stalls_s = stalls("nod");
        if (!p.rotation_stalls_s.empty() || !p.nod_stalls_s.empty())
          lasers[i].pattern = sim::laser::make_spiral(p);
      }
    }
  }

  sim::FaultConfig read_fault(MapReader m, const std::vector<sim::laser::LaserConfig>& lasers) {
    sim::FaultConfig f;
    // choice() has reported anything else; the fallback keeps reading the rest.
    f.type =
        sim::fault_type(m.choice("type", "breakdown",
                                 {"breakdown", "link_loss", "range_degradation", "spurious_returns",
                                  "latency", "motor_stall", "angle_characteristic", "wheel_slip",
                                  "encoder_stall", "gyro_bias"}))
            .value_or(sim::FaultType::kBreakdown);
    f.sensor = m.text("sensor", "");
    if (!f.sensor.empty() && std::none_of(lasers.begin(), lasers.end(),
                                          [&](const auto& l) { return l.name == f.sensor; }))
      m.error("sensor", "no scanner is named '" + f.sensor + "' under sensors");
    if (lasers.empty() && sim::is_scanner_fault(f.type))
      m.error("type", "a scanner fault needs a scanner under sensors");
    f.at_s = m.number("at_s", f.at_s, Range::non_negative());
    f.until_s = m.optional_number("until_s", Range::positive());
    if (f.until_s && *f.until_s <= f.at_s) m.error("until_s", "must come after at_s");
    f.rate_hz = m.number("rate_hz", f.rate_hz, Range::non_negative());
    f.duration_s = m.number("duration_s", f.duration_s, Range::positive());
    f.severity = m.number("severity", f.severity, Range::between(0.0, 1.0));
    f.delay_s = m.number("delay_s", f.delay_s, Range::non_negative());
    f.jitter_s = m.number("jitter_s", f.jitter_s, Range::non_negative());
    f.clock_offset_s = m.number("clock_offset_s", f.clock_offset_s, Range::between(-1e3, 1e3));
    f.wheel = m.integer("wheel", f.wheel, Range::between(-1, 64));
    f.bias_radps = m.number("bias_radps", f.bias_radps, Range::between(-10.0, 10.0));
    if (auto c = m.vector("characteristic_deg", 4, Range::between(-10.0, 10.0)))
      for (int k = 0; k < 4; ++k)
        f.characteristic[static_cast<std::size_t>(k)] = (*c)[k] * M_PI / 180.0;
    if (f.type == sim::FaultType::kAngleCharacteristic) {
      const sim::laser::RotatingFanConfig* fan = nullptr;
      for (std::size_t i = 0; i < lasers.size() && !fan; ++i)
        if (fan_configs_[i] && (f.sensor.empty() || f.sensor == lasers[i].name))
          fan = &*fan_configs_[i];
      if (!fan) {
        m.error("type",
                "angle_characteristic is modelled for the rotating_utm30 mount only, and "
                "no such scanner is named");
      } else {
        f.mount_rev_per_s = fan->mount_rev_per_s;
        f.mount_axis = {fan->mount_axis_x, fan->mount_axis_y, fan->mount_axis_z};
      }
    }
    if (f.type == sim::FaultType::kMotorStall) {
      if (f.rate_hz > 0.0) m.error("rate_hz", "a motor_stall takes at_s and until_s only");
      f.motor = m.choice("motor", "rotation", {"rotation", "nod"});
      bool any = false;
      for (std::size_t i = 0; i < lasers.size(); ++i) {
        if (!f.sensor.empty() && f.sensor != lasers[i].name) continue;
        any |= spiral_configs_[i].has_value() || (fan_configs_[i] && f.motor == "rotation");
      }
      if (!any)
        m.error("type",
                "motor_stall is modelled for the helpmate_spiral (rotation or nod) and the "
                "rotating_utm30 mount (rotation), and no such scanner is named");
    }
    m.finish();
    return f;
  }

  void read_expect(MapReader m, Expectations& e) {
    e.given = true;
    if (m.has("result")) e.result = m.choice("result", "success", {"success", "failure", "error"});
    if (m.has("reason")) {
      e.reason =
          m.choice("reason", "goal_reached",
                   {"goal_reached", "time_limit", "tip_over", "collision", "stuck", "unreachable",
                    "stopped_safely", "arrived_off_goal", "interrupted", "invalid_input"});
    }
    e.max_time_s = m.optional_number("max_time_s", Range::positive());
    e.max_path_ratio = m.optional_number("max_path_ratio", Range::between(1.0, 100.0));
    e.no_collision = m.boolean("no_collision", e.no_collision);
    e.no_tip_over = m.boolean("no_tip_over", e.no_tip_over);
    e.max_detection_latency_s = m.optional_number("max_detection_latency_s", Range::positive());
    e.max_ate_m = m.optional_number("max_ate_m", Range::positive());
    e.max_smoothed_ate_m = m.optional_number("max_smoothed_ate_m", Range::positive());
    m.finish();
  }

  void read_planner(MapReader m, navigation::NavigatorConfig& n) {
    const std::string type =
        m.choice("type", "grid_astar", {"grid_astar", "rrt_star", "informed_rrt_star", "bit_star"});
    if (type != "grid_astar") {
      navigation::OmplPlannerConfig o;
      o.type = type == "rrt_star"            ? navigation::OmplPlannerType::kRrtStar
               : type == "informed_rrt_star" ? navigation::OmplPlannerType::kInformedRrtStar
                                             : navigation::OmplPlannerType::kBitStar;
      const std::string motion = m.choice("motion", "skid_steer", {"skid_steer", "dubins"});
      o.motion =
          motion == "dubins" ? navigation::OmplMotion::kDubins : navigation::OmplMotion::kSkidSteer;
      if (o.motion == navigation::OmplMotion::kDubins && type != "rrt_star")
        m.error("motion",
                "dubins needs type rrt_star (Informed RRT* and BIT* need a symmetric distance)");
      o.iterations = static_cast<unsigned>(
          m.integer("iterations", static_cast<int>(o.iterations), Range::between(1, 1000000)));
      o.range_m = m.number("range_m", o.range_m, Range::positive());
      o.turning_radius_m = m.number("turning_radius_m", o.turning_radius_m, Range::positive());
      o.goal_tolerance_m = m.number("goal_tolerance_m", o.goal_tolerance_m, Range::positive());
      n.ompl = o;
    }
    n.replan_period_s = m.number("replan_period_s", n.replan_period_s, Range::between(0.05, 60.0));
    n.failures_before_unreachable = m.integer(
        "failures_before_unreachable", n.failures_before_unreachable, Range::between(1, 1000));
    n.stuck_window_s = m.number("stuck_window_s", n.stuck_window_s, Range::between(0.5, 60.0));
    n.stuck_progress_m = m.number("stuck_progress_m", n.stuck_progress_m, Range::positive());
    n.back_off_m = m.number("back_off_m", n.back_off_m, Range::between(0.0, 5.0));
    n.max_recoveries = m.integer("max_recoveries", n.max_recoveries, Range::between(0, 100));
    n.grid.resolution_m = m.number("resolution_m", n.grid.resolution_m, Range::between(0.02, 1.0));
    auto& cost = n.cost;
    cost.unknown = m.choice("unknown", "optimistic", {"optimistic", "pessimistic"}) == "pessimistic"
                       ? navigation::UnknownPolicy::kPessimistic
                       : navigation::UnknownPolicy::kOptimistic;
    cost.unknown_cost =
        static_cast<float>(m.number("unknown_cost", cost.unknown_cost, Range::between(0.0, 100.0)));
    cost.caution_radius_m =
        m.number("caution_radius_m", cost.caution_radius_m, Range::between(0.0, 5.0));
    cost.caution_cost =
        static_cast<float>(m.number("caution_cost", cost.caution_cost, Range::between(0.0, 100.0)));
    cost.use_crossability = m.boolean("crossability", cost.use_crossability);
    m.finish();
  }

  void read_controller(MapReader m, GoToGoalConfig& c) {
    c.max_speed_mps = m.number("max_speed_mps", c.max_speed_mps, Range::positive());
    c.max_yaw_rate = m.number("max_yaw_rate_radps", c.max_yaw_rate, Range::positive());
    c.heading_gain = m.number("heading_gain", c.heading_gain, Range::positive());
    c.turn_in_place_above = m.angle_deg("turn_in_place_above_deg", c.turn_in_place_above / kDeg,
                                        Range::between(0.0, 180.0));
    c.slow_down_distance_m =
        m.number("slow_down_distance_m", c.slow_down_distance_m, Range::positive());
    m.finish();
  }

 public:
  // Checks that need the whole document: material names, the URDF and frames it names.
  void cross_check(const YAML::Node& root, Scenario& s) {
    for (const auto& [key, name] : material_errors_) {
      d_.error(find(root, key), key,
               "unknown material '" + name + "' (define it under world.materials)");
    }
    if (s.urdf.empty() || !fs::is_regular_file(s.urdf)) return;
    try {
      s.robot = robot::load_robot_model(s.urdf, s.robot_options);
    } catch (const InputError& e) {
      for (auto p : e.problems()) {
        p.message += " (robot.urdf of " + d_.file() + ")";
        robot_problems_.push_back(p);
      }
      return;
    }
    for (const auto& [key, node, link] : mount_nodes_) {
      if (!s.robot.frames.count(link))
        d_.error(node, key, "link '" + link + "' is not in " + s.urdf.string());
    }
    if (!s.robot.frames.count(s.laser_mount)) {
      d_.error(laser_node_, "robot.laser_mount",
               "link '" + s.laser_mount + "' is not in " + s.urdf.string());
    }
    // A wheel climbs a step of about half its radius; it drops off more than its radius.
    auto& limits = s.mapping.limits;
    limits.baseline_along_m = std::max(s.robot.wheelbase(), 2 * s.mapping.occupancy.resolution_m);
    limits.baseline_across_m =
        std::max(s.robot.track_width(), 2 * s.mapping.occupancy.resolution_m);
    double radius = 0.0;
    for (const auto& w : s.robot.wheels) radius = std::max(radius, w.radius);
    limits.step_up_m = step_up_.value_or(0.5 * radius);
    limits.step_down_m = step_down_.value_or(1.2 * radius);
    if (step_window_) limits.step_window_m = *step_window_;
    if (s.simulation.imu.frame != "base" && !s.robot.frames.count(s.simulation.imu.frame)) {
      d_.error(imu_node_, "robot.imu.frame",
               "link '" + s.simulation.imu.frame + "' is not in " + s.urdf.string());
    }
  }

  std::vector<InputProblem> robot_problems_;
  std::optional<double> step_up_, step_down_, step_window_;

 private:
  // The node at a dotted key path, for the line of a problem found after reading.
  static YAML::Node find(const YAML::Node& root, const std::string& path) {
    YAML::Node node = root;
    std::stringstream parts(path);
    std::string part;
    while (std::getline(parts, part, '.')) {
      const auto bracket = part.find('[');
      const std::string key = part.substr(0, bracket);
      if (!node.IsMap() || !node[key]) return node;
      node.reset(node[key]);
      if (bracket != std::string::npos) {
        const std::size_t i = std::stoul(part.substr(bracket + 1));
        if (!node.IsSequence() || i >= node.size()) return node;
        node.reset(node[i]);
      }
    }
    return node;
  }

  fs::path dir_;
  Diagnostics& d_;
  std::vector<std::pair<std::string, std::string>> material_errors_;
  YAML::Node laser_node_, imu_node_;
  std::vector<std::optional<sim::laser::RotatingFanConfig>> fan_configs_;  // per sensor
  std::vector<std::optional<sim::laser::SpiralConfig>> spiral_configs_;    // per sensor
  std::vector<std::optional<mapping::MountCharacteristic>> calibrations_;  // per sensor
  std::vector<std::tuple<std::string, YAML::Node, std::string>> mount_nodes_;
};

}  // namespace

Scenario load_scenario(const fs::path& file, const std::vector<std::string>& overrides) {
  Diagnostics diagnostics(file.string());
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::BadFile&) {
    throw InputError(InputProblem{file.string(), 0, 0, "", "cannot read scenario file"});
  } catch (const YAML::ParserException& e) {
    throw InputError(InputProblem{file.string(), e.mark.line + 1, e.mark.column + 1, "",
                                  "not valid YAML: " + e.msg});
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  for (const auto& assignment : overrides) apply_override(root, assignment, diagnostics);

  Scenario s;
  s.file = file;
  YAML::Node resolved(YAML::NodeType::Map);
  ScenarioParser parser(file, diagnostics);
  parser.read(MapReader(diagnostics, root, resolved, ""), s);
  parser.cross_check(root, s);
  std::vector<InputProblem> problems = diagnostics.problems();
  problems.insert(problems.end(), parser.robot_problems_.begin(), parser.robot_problems_.end());
  if (!problems.empty()) throw InputError(problems);
  YAML::Emitter out;
  out.SetDoublePrecision(12);  // 0.7 stays 0.7, not 0.69999999999999996
  out << resolved;
  s.resolved_yaml = std::string(out.c_str()) + "\n";
  return s;
}

}  // namespace crossbench::tools
