#include "tools/run_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>

#include "embedded_files.hpp"
#include "tools/run_record.hpp"

namespace crossbench::tools {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Centimetres are plenty for a picture, and keep the data file small.
double cm(double v) { return std::round(v * 100.0) / 100.0; }

double yaw_of(const Eigen::Isometry3d& T) { return std::atan2(T.linear()(1, 0), T.linear()(0, 0)); }

json pose(const Eigen::Isometry3d& T) {
  const Eigen::Vector3d p = T.translation();
  return {cm(p.x()), cm(p.y()), cm(p.z()), std::round(yaw_of(T) * 1000.0) / 1000.0};
}

// The latest of `poses` (in time order) at or before `t`, or the first if `t` precedes them.
const Eigen::Isometry3d& pose_at(const std::vector<StampedPose>& poses, double t) {
  const auto after = std::upper_bound(poses.begin(), poses.end(), t,
                                      [](double v, const StampedPose& p) { return v < p.t; });
  return after == poses.begin() ? after->T : std::prev(after)->T;
}

json trajectory(const ReportInputs& in) {
  json t = json::array(), gt = json::array(), est = json::array(), cost = json::array();
  json odometry = json::array(), speed = json::array(), command = json::array();
  // At most about 2000 samples: enough for every plot and path at screen resolution.
  const std::size_t stride = std::max<std::size_t>(1, in.samples.size() / 2000);
  for (std::size_t k = 0; k < in.samples.size(); k += stride) {
    const auto& s = in.samples[k];
    t.push_back(std::round(robot::to_seconds(s.stamp) * 1000.0) / 1000.0);
    gt.push_back(pose(s.T_world_base));
    if (in.estimate.empty()) {
      est.push_back(pose(s.T_odom_base));
    } else {
      est.push_back(pose(pose_at(in.estimate, robot::to_seconds(s.stamp))));
      odometry.push_back(pose(s.T_odom_base));
    }
    speed.push_back(cm(s.velocity_world.head<2>().norm()));
    command.push_back(cm(std::abs(s.command.linear)));
    if (in.cost) {
      const Eigen::Vector3d p = s.T_world_base.translation();
      const float c = in.cost->cost(in.cost->window().cell_of(p.x(), p.y()));
      cost.push_back(std::isfinite(c) ? json(std::round(c * 1000.0) / 1000.0) : json(nullptr));
    }
  }
  json out = {{"t", t},         {"gt", gt},           {"est", est},
              {"speed", speed}, {"command", command}, {"cost", cost}};
  if (!in.estimate.empty()) out["odometry"] = odometry;
  return out;
}

// The true terrain at most 200 nodes a side.
json terrain(const sim::Heightfield& field) {
  const int stride = std::max(1, (std::max(field.nx(), field.ny()) + 199) / 200);
  const int nx = (field.nx() - 1) / stride + 1, ny = (field.ny() - 1) / stride + 1;
  json z = json::array();
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) z.push_back(cm(field.at(i * stride, j * stride)));
  return {{"nx", nx},
          {"ny", ny},
          {"x0", field.origin().x()},
          {"y0", field.origin().y()},
          {"step", field.resolution() * stride},
          {"z", z}};
}

// At most 150,000 points, evenly thinned.
json cloud(const std::vector<mapping::MapPoint>& points) {
  json xyz = json::array();
  const std::size_t stride = std::max<std::size_t>(1, (points.size() + 149'999) / 150'000);
  for (std::size_t k = 0; k < points.size(); k += stride) {
    const auto& p = points[k].position;
    xyz.push_back(cm(p.x()));
    xyz.push_back(cm(p.y()));
    xyz.push_back(cm(p.z()));
  }
  return xyz;
}

// The objects' triangles (static ones, moving ones where they start) with their material
// index, at most 200,000: vertices x y z flat, then faces as vertex indices.
json objects(const sim::World& world) {
  json vertices = json::array(), faces = json::array(), materials = json::array();
  constexpr std::size_t kMaxTriangles = 200'000;
  std::size_t triangles = 0;
  const auto add = [&](const robot::TriangleMesh& mesh, const Eigen::Isometry3d& T,
                       const auto& keep, const auto& material_of) {
    for (std::size_t t = 0; t < mesh.triangles.size() && triangles < kMaxTriangles; ++t) {
      if (!keep(t)) continue;
      const std::size_t base = vertices.size() / 3;
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d v = T * mesh.vertices[mesh.triangles[t][k]].cast<double>();
        vertices.push_back(cm(v.x()));
        vertices.push_back(cm(v.y()));
        vertices.push_back(cm(v.z()));
        faces.push_back(base + k);
      }
      materials.push_back(material_of(t));
      ++triangles;
    }
  };
  const auto& object = world.triangle_object();
  const auto& material = world.triangle_material();
  add(
      world.static_mesh(), Eigen::Isometry3d::Identity(),
      [&](std::size_t t) { return object[t] >= 0; }, [&](std::size_t t) { return material[t]; });
  for (const auto& m : world.moving_objects())
    add(
        m.mesh, m.T_world_object(0, world.terrain()), [](std::size_t) { return true; },
        [&](std::size_t) { return m.material; });
  json names = json::array();
  for (const auto& m : world.materials()) names.push_back(m.name);
  return {{"vertices", vertices}, {"faces", faces}, {"materials", materials}, {"names", names}};
}

bool copy_if_there(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  if (!fs::is_regular_file(from, ec)) return false;
  fs::copy_file(from, to, fs::copy_options::overwrite_existing, ec);
  return !ec;
}

}  // namespace

std::vector<std::string> write_report(const fs::path& dir, const ReportInputs& in) {
  json data;
  {
    std::ifstream file(dir / "summary.json");
    std::stringstream text;
    text << file.rdbuf();
    data["summary"] = json::parse(text.str(), nullptr, false);
  }
  data["partial"] = in.partial;
  data["trajectory"] = trajectory(in);
  json plans = json::array();
  for (const auto& p : in.plans) {
    json path = json::array();
    for (const auto& q : p.path) path.push_back({cm(q.x()), cm(q.y())});
    plans.push_back({{"t", robot::to_seconds(p.stamp)}, {"waypoint", p.waypoint}, {"path", path}});
  }
  data["plans"] = plans;
  json waypoints = json::array();
  for (const auto& w : in.waypoints) waypoints.push_back({w.x(), w.y()});
  data["waypoints"] = waypoints;
  if (in.pictures.max.x() > in.pictures.min.x()) {
    json images;
    for (const char* name : {"occupancy", "elevation", "crossability", "cost"}) {
      const std::string file = std::string(name) + ".png";
      if (std::find(in.pictures.files.begin(), in.pictures.files.end(), file) !=
          in.pictures.files.end())
        images[name] = file;
    }
    data["maps"] = {{"extent",
                     {{"x", {in.pictures.min.x(), in.pictures.max.x()}},
                      {"y", {in.pictures.min.y(), in.pictures.max.y()}}}},
                    {"images", images}};
  }
  if (in.terrain) data["terrain"] = terrain(*in.terrain);
  if (in.world) data["objects"] = objects(*in.world);
  data["cloud"] = cloud(in.cloud);

  // `</` never occurs in JSON numbers; in strings nlohmann escapes nothing, so a scenario
  // name holding "</script>" is harmless here only because this is a separate .js file.
  write_text(dir / "report_data.js",
             "// This run's data for report.html, written by crossbench run.\n"
             "window.CROSSBENCH_REPORT = " +
                 data.dump() + ";\n");
  write_text(dir / "report.html", kReportHtml);
  write_text(dir / "report.js", kReportJs);
  std::vector<std::string> files{"report.html", "report.js", "report_data.js"};
  const fs::path three = CROSSBENCH_THREE_JS_DIR;
  if (copy_if_there(three / "three.min.js", dir / "three.min.js")) files.push_back("three.min.js");
  if (copy_if_there(three / "examples/js/controls/OrbitControls.js", dir / "OrbitControls.js"))
    files.push_back("OrbitControls.js");
  return files;
}

}  // namespace crossbench::tools
