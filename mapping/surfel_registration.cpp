#include "mapping/surfel_registration.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <cmath>
#include <unordered_map>
#include <vector>

namespace crossbench::mapping {

namespace {

using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

// The surfel's covariance as a plane, as generalized ICP models every local patch: its
// normal keeps the measured thickness (at least `floor`), and both in-plane directions get a
// standard deviation of kInPlaneCells cells, so that mostly the distance along the normal
// counts. A surfel's mean within its plane depends on where in the cell the scan happened to
// sample, and a scanner's pattern travels with the sensor: with the measured in-plane spread
// the floor held two UTM scans 0.3 m apart at 8-12 cm from their true offset in the lab, and
// 1 cell leaves 2-9 mm. Wider is not better: a Gaussian spread far beyond the 3x3x3
// neighbourhood is thin there, so the uniform outlier term takes over the pairs whose noisy
// means sit a little off, and the fit gets much noisier. With 10 cells two noisy scans of a
// corner ended 11-35 mm off, with 3 cells 2-5 mm (tests/surfel_test); noise-free lab pairs
// 0.2-1.1 mm and 0.4-0.7 mm.
constexpr double kInPlaneCells = 3.0;

// Deterministic annealing: each level's first assignments blur every Gaussian by a fraction
// of the cell (isotropic), shrinking geometrically, so that matches far off along a normal
// still pull before the Gaussians become as sharp as the surfels rather than going to the
// outlier term. (Measured: the noise-free lab pairs land where they did without it; it does
// not make noisy pairs converge, see the mapping README.)
constexpr double kAnnealingStart = 0.5;
constexpr double kAnnealingDecay = 0.6;

// Fewer scene surfels than this in a coarse stage, and the stage is skipped.
constexpr std::size_t kMinStageSurfels = 20;

// A cell that one scan line crosses is a strip: its points lie in the line's fan plane, and
// with range noise (which moves points along their beams, so within that plane) they span it
// exactly, so its smallest eigenvector is the fan plane's normal, not the surface's. Lines of
// one pattern from nearby poses are near parallel, so strips matched by that normal pull the
// scene's lines onto the model's: in the lab, 80 mm along the walls with the UTM's noise. A
// strip takes its normal from the coarser cell around it when that one is flat and crossed by
// several lines, else from its neighbourhood at its own level; otherwise it has none, and it
// is matched as a point against surfels that do.
constexpr double kStripSpread = 0.1;     // second spread under this many cells: a strip
constexpr double kParentFlatness = 0.1;  // flat: smallest eigenvalue under 0.1 x the second

struct Shape {
  Eigen::Matrix3d covariance;
  bool oriented = true;  // false: a strip without a normal, its covariance a point's
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // the plane's, when oriented
};

// A surfel as a plane, from its points' eigen-decomposition `es`.
Shape plane_shape(const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>& es, double size,
                  double floor) {
  const double in_plane = kInPlaneCells * kInPlaneCells * size * size;
  const Eigen::Vector3d shape(std::max(es.eigenvalues()(0), floor * floor), in_plane, in_plane);
  return {es.eigenvectors() * shape.asDiagonal() * es.eigenvectors().transpose(), true,
          es.eigenvectors().col(0)};
}

bool is_strip(const Eigen::Vector3d& eigenvalues, double size) {
  return eigenvalues(1) < kStripSpread * kStripSpread * size * size;
}

// The normal of a patch that several lines cross, if it is flat and not a strip itself.
bool flat_normal(const Eigen::Matrix3d& covariance, double size, Eigen::Vector3d& normal) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(covariance);
  if (is_strip(es.eigenvalues(), size) ||
      !(std::max(es.eigenvalues()(0), 0.0) < kParentFlatness * es.eigenvalues()(1)))
    return false;
  normal = es.eigenvectors().col(0);
  return true;
}

// The pooled scatter of the surfels in a surfel's 3x3x3 neighbourhood at its own level (its
// own included), zero if it has no neighbour. Where the coarser cell is a strip too (a slope
// or a wall far off crossed by one fan line per cell), the neighbourhood often holds the
// next line: on the ramp world's slope, strips matched as bare points slid the scan metres
// along the ramp (tests/surfel_test).
Eigen::Matrix3d neighbourhood_covariance(const SurfelMap& map, const Surfel& s) {
  std::vector<Surfel> near;
  Surfel q;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (map.surfel(s.level, s.cell + Eigen::Vector3i(dx, dy, dz), q)) near.push_back(q);
  if (near.size() < 2) return Eigen::Matrix3d::Zero();
  double count = 0.0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Surfel& c : near) {
    count += c.points;
    mean += c.points * c.mean;
  }
  mean /= count;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Surfel& c : near)
    scatter += c.points * (c.covariance + (c.mean - mean) * (c.mean - mean).transpose());
  return scatter / count;
}

Shape strip_aware_shape(const SurfelMap& map, const Surfel& s, double floor) {
  const double size = map.cell_size(s.level);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(s.covariance);
  if (!is_strip(es.eigenvalues(), size)) return plane_shape(es, size, floor * size);
  const double point = floor * size * floor * size;
  // Without range noise the points lie on the surface, and a strip's own smallest
  // eigenvector is a fair guess at its normal (the bunny, noise-free scans).
  const Shape as_point = s.range_variance > 0.0 ? Shape{point * Eigen::Matrix3d::Identity(), false}
                                                : plane_shape(es, size, floor * size);
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  Surfel parent;
  const bool from_parent = s.level + 1 < map.config().levels &&
                           map.surfel(s.level + 1, map.cell_of(s.level + 1, s.mean), parent) &&
                           flat_normal(parent.covariance, map.cell_size(s.level + 1), n);
  if (!from_parent && !flat_normal(neighbourhood_covariance(map, s), size, n)) return as_point;
  const double thickness = std::max(n.dot(s.covariance * n), point);
  const double in_plane = kInPlaneCells * kInPlaneCells * size * size;
  return {
      thickness * n * n.transpose() + in_plane * (Eigen::Matrix3d::Identity() - n * n.transpose()),
      true, n};
}

// One scene-to-model pairing of the current assignment: its weight and the Gaussian it is
// measured with, both held fixed through the M-step.
struct Pairing {
  int scene = 0;
  Eigen::Vector3d model_mean;
  Eigen::Matrix3d information;
  double weight = 0.0;
};

// The model's surfels by (level, cell), computed once per registration rather than per
// lookup: each is looked up by up to 27 scene surfels in every iteration.
class ModelSurfels {
 public:
  ModelSurfels(const SurfelMap& model, double floor) : model_(model), floor_(floor) {}
  const Surfel* get(int level, const Eigen::Vector3i& cell, bool* oriented) {
    const std::uint64_t key = (static_cast<std::uint64_t>(level) << 60) ^
                              (static_cast<std::uint64_t>(cell.x() & 0xFFFFF) << 40) ^
                              (static_cast<std::uint64_t>(cell.y() & 0xFFFFF) << 20) ^
                              static_cast<std::uint64_t>(cell.z() & 0xFFFFF);
    auto [it, inserted] = cache_.try_emplace(key);
    if (inserted) {
      Surfel& s = it->second.surfel;
      it->second.valid = model_.surfel(level, cell, s);
      if (it->second.valid) {
        const Shape shape = strip_aware_shape(model_, s, floor_);
        s.covariance = shape.covariance;
        it->second.oriented = shape.oriented;
      }
    }
    if (!it->second.valid) return nullptr;
    if (oriented) *oriented = it->second.oriented;
    return &it->second.surfel;
  }

 private:
  struct Entry {
    bool valid = false;
    bool oriented = true;
    Surfel surfel;
  };
  const SurfelMap& model_;
  double floor_;
  std::unordered_map<std::uint64_t, Entry> cache_;
};

// The scene surfels of one coarse-to-fine stage, their covariances as planes: the stage's
// level whole, and each coarser level where the finer windows do not reach.
struct SceneSurfel {
  Surfel surfel;
  bool oriented = true;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // its plane's, when oriented
};
std::vector<SceneSurfel> stage_surfels(const SurfelMap& scene, int stage, double floor) {
  std::vector<SceneSurfel> out;
  for (int l = stage; l < scene.config().levels; ++l) {
    for (Surfel s : scene.surfels(l, l != stage)) {
      const Shape shape = strip_aware_shape(scene, s, floor);
      s.covariance = shape.covariance;
      out.push_back({s, shape.oriented, shape.normal});
    }
  }
  return out;
}

class Registration {
 public:
  Registration(const SurfelMap& model, const SurfelRegistrationConfig& config)
      : model_(model), cache_(model, config.covariance_floor), config_(config) {}

  // E-step: the soft assignment of every scene surfel under the pose T.
  std::vector<Pairing> assign(const std::vector<SceneSurfel>& scene, const Eigen::Isometry3d& T,
                              double annealing, int& matched) {
    std::vector<Pairing> pairings;
    matched = 0;
    const Eigen::Matrix3d R = T.linear();
    for (int i = 0; i < static_cast<int>(scene.size()); ++i) {
      const Surfel& s = scene[static_cast<std::size_t>(i)].surfel;
      const bool scene_oriented = scene[static_cast<std::size_t>(i)].oriented;
      const Eigen::Vector3d p = T * s.mean;
      const double size = model_.cell_size(s.level);
      const Eigen::Matrix3d scene_cov = R * s.covariance * R.transpose();
      const Eigen::Vector3i centre = model_.cell_of(s.level, p);
      if (!seen_by_model(s.level, centre, R * scene[static_cast<std::size_t>(i)].normal)) continue;
      const std::size_t first = pairings.size();
      double total = 0.0;
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            bool model_oriented = true;
            const Surfel* m =
                cache_.get(s.level, centre + Eigen::Vector3i(dx, dy, dz), &model_oriented);
            // Two strips without normals: neither says which way the surface faces.
            if (!m || !(scene_oriented || model_oriented)) continue;
            const double blur = annealing * size;
            const Eigen::Matrix3d cov =
                m->covariance + scene_cov + blur * blur * Eigen::Matrix3d::Identity();
            // A sum of positive semi-definite shapes and the floor: positive definite, so its
            // closed-form 3x3 inverse (no factorization) is safe.
            const double det = cov.determinant();
            if (!(det > 0.0)) continue;
            const Eigen::Matrix3d information = cov.inverse();
            const Eigen::Vector3d d = p - m->mean;
            const double mahalanobis = d.dot(information * d);
            const double density =
                std::exp(-0.5 * mahalanobis) / (std::pow(2.0 * M_PI, 1.5) * std::sqrt(det));
            Pairing pairing;
            pairing.scene = i;
            pairing.model_mean = m->mean;
            pairing.information = information;
            pairing.weight = density;
            pairings.push_back(pairing);
            total += density;
          }
      const std::size_t count = pairings.size() - first;
      if (count == 0) continue;
      ++matched;
      // Mixture: each candidate with prior (1 - p_out) / count, and an outlier density that
      // is uniform over the 3x3x3 neighbourhood.
      const double prior = (1.0 - config_.outlier_probability) / static_cast<double>(count);
      const double outlier = config_.outlier_probability / (27.0 * size * size * size);
      const double normalizer = prior * total + outlier;
      for (std::size_t k = first; k < pairings.size(); ++k)
        pairings[k].weight = prior * pairings[k].weight / normalizer;
    }
    return pairings;
  }

  // Whether the model holds a surfel in `centre` or either cell beside it along the normal's
  // main axis (along every axis for a surfel without a normal). A scene surfel beyond what the
  // model has seen has no counterpart there: paired with the model's surfels beside it, it is
  // only drawn towards the seen side, which at the map's edge ahead of a moving robot is
  // always backwards. Measured with it and without (sequence_bench's FromTruth, and
  // registration_bench): the planetary field's scans 31 against 55 mm back along the track on
  // average, the noisy lab pair 11 mm and 0.10 deg off against 25 mm and 0.16 deg.
  bool seen_by_model(int level, const Eigen::Vector3i& centre, const Eigen::Vector3d& normal) {
    int main_axis = -1;
    if (normal.squaredNorm() > 0.0) normal.cwiseAbs().maxCoeff(&main_axis);
    for (int axis = 0; axis < 3; ++axis) {
      if (main_axis >= 0 && axis != main_axis) continue;
      for (int k = -1; k <= 1; ++k) {
        Eigen::Vector3i cell = centre;
        cell[axis] += k;
        if (cache_.get(level, cell, nullptr)) return true;
      }
    }
    return false;
  }

  // The M-step's objective and its Gauss-Newton system under a fixed assignment.
  static double cost(const std::vector<SceneSurfel>& scene, const std::vector<Pairing>& pairings,
                     const Eigen::Isometry3d& T, Matrix6* H = nullptr, Vector6* g = nullptr) {
    double c = 0.0;
    if (H) H->setZero();
    if (g) g->setZero();
    for (const Pairing& pr : pairings) {
      const Eigen::Vector3d p = T * scene[static_cast<std::size_t>(pr.scene)].surfel.mean;
      const Eigen::Vector3d d = p - pr.model_mean;
      const Eigen::Vector3d Wd = pr.information * d;
      c += pr.weight * d.dot(Wd);
      if (!H) continue;
      Eigen::Matrix<double, 3, 6> J;
      J.leftCols<3>().setIdentity();
      J.rightCols<3>() = -skew(p);
      const Eigen::Matrix<double, 6, 3> JtW = J.transpose() * pr.information;
      H->noalias() += pr.weight * JtW * J;
      g->noalias() += pr.weight * J.transpose() * Wd;
    }
    return c;
  }

 private:
  const SurfelMap& model_;
  ModelSurfels cache_;
  const SurfelRegistrationConfig& config_;
};

// The prior's term r^T L r, r = (t - t0, rotation vector of R R0^T), and its Gauss-Newton
// system under a left perturbation, added to H and g. With `robust` > 0 the horizontal part
// (x, y) is a Cauchy term: robust^2 log(1 + s / robust^2) of its squared Mahalanobis s.
double prior_cost(const Eigen::Isometry3d& T, const Eigen::Isometry3d& T0, const Matrix6& L,
                  double robust, Matrix6* H = nullptr, Vector6* g = nullptr) {
  if (L.isZero()) return 0.0;
  Vector6 r;
  r.head<3>() = T.translation() - T0.translation();
  const Eigen::AngleAxisd a(T.linear() * T0.linear().transpose());
  r.tail<3>() = a.angle() * a.axis();
  Matrix6 L_h = Matrix6::Zero();
  if (robust > 0.0) L_h.topLeftCorner<2, 2>() = L.topLeftCorner<2, 2>();
  const Matrix6 L_rest = L - L_h;
  const double s = r.dot(L_h * r);
  const double c2 = robust * robust;
  const double w = robust > 0.0 ? 1.0 / (1.0 + s / c2) : 0.0;
  if (H) {
    Matrix6 J = Matrix6::Identity();
    J.topRightCorner<3, 3>() = -skew(T.translation());
    const Matrix6 L_w = L_rest + w * L_h;
    const Matrix6 JtL = J.transpose() * L_w;
    H->noalias() += JtL * J;
    g->noalias() += JtL * r;
  }
  return r.dot(L_rest * r) + (robust > 0.0 ? c2 * std::log1p(s / c2) : 0.0);
}

Eigen::Isometry3d apply(const Vector6& delta, const Eigen::Isometry3d& T) {
  const Eigen::Vector3d phi = delta.tail<3>();
  const double angle = phi.norm();
  Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
  if (angle > 0.0) D.linear() = Eigen::AngleAxisd(angle, phi / angle).toRotationMatrix();
  D.translation() = delta.head<3>();
  Eigen::Isometry3d out = D * T;
  // Re-orthonormalize so that many small updates do not let the rotation drift from SO(3).
  out.linear() = Eigen::Quaterniond(out.linear()).normalized().toRotationMatrix();
  return out;
}

}  // namespace

Eigen::Matrix<double, 6, 6> information_about(const Eigen::Matrix<double, 6, 6>& information,
                                              const Eigen::Vector3d& shift) {
  // About the new point, d(translation) becomes d(translation) - [shift]x d(rotation); the
  // information is carried through that map's inverse.
  Matrix6 S_inverse = Matrix6::Identity();
  S_inverse.topRightCorner<3, 3>() = skew(shift);
  return S_inverse.transpose() * information * S_inverse;
}

SurfelRegistrationResult register_surfels(const SurfelMap& scene, const SurfelMap& model,
                                          const Eigen::Isometry3d& initial_T_model_scene,
                                          const SurfelRegistrationConfig& config) {
  SurfelRegistrationResult result;
  result.T_model_scene = initial_T_model_scene;
  Registration registration(model, config);
  const Eigen::Isometry3d& offset = config.prior_scene_offset;
  const Eigen::Isometry3d prior_mean = config.prior_mean.value_or(initial_T_model_scene * offset);
  const int levels = std::min(scene.config().levels, model.config().levels);
  const int first_stage = config.coarse_to_fine ? levels - 1 : 0;
  Matrix6 H = Matrix6::Zero();
  for (int stage = first_stage; stage >= 0; --stage) {
    const std::vector<SceneSurfel> surfels = stage_surfels(scene, stage, config.covariance_floor);
    result.surfels = static_cast<int>(surfels.size());
    // A stage of a handful of surfels cannot fix six degrees of freedom: a coarse level that
    // holds a small object whole is skipped rather than allowed to turn it over.
    if (stage > 0 && surfels.size() < kMinStageSurfels) continue;
    bool level_converged = false;
    double lambda = 1e-4;
    for (int it = 0; it < config.max_iterations_per_level && !level_converged; ++it) {
      ++result.iterations;
      const double annealing = kAnnealingStart * std::pow(kAnnealingDecay, it);
      const auto pairings =
          registration.assign(surfels, result.T_model_scene, annealing, result.matched);
      if (pairings.empty()) break;
      Vector6 g;
      // Two statements: cost() clears H and g, so it must come before the prior adds to them
      // (the operands of + are not sequenced).
      double before = Registration::cost(surfels, pairings, result.T_model_scene, &H, &g);
      result.scene_information = H;
      before += prior_cost(result.T_model_scene * offset, prior_mean, config.prior_information,
                           config.prior_horizontal_cauchy, &H, &g);
      // Levenberg-Marquardt on the fixed assignment: damp until the step lowers the cost.
      for (int attempt = 0; attempt < 10; ++attempt) {
        Matrix6 A = H;
        A.diagonal() += lambda * H.diagonal().cwiseMax(1e-12);
        const Vector6 delta = A.ldlt().solve(-g);
        const Eigen::Isometry3d candidate = apply(delta, result.T_model_scene);
        if (Registration::cost(surfels, pairings, candidate) +
                prior_cost(candidate * offset, prior_mean, config.prior_information,
                           config.prior_horizontal_cauchy) <=
            before) {
          result.T_model_scene = candidate;
          lambda = std::max(lambda * 0.3, 1e-9);
          level_converged = annealing < 1e-3 &&
                            delta.head<3>().norm() < config.converged_translation_m &&
                            delta.tail<3>().norm() < config.converged_rotation_rad;
          break;
        }
        lambda *= 10.0;
        if (attempt == 9) level_converged = true;  // no step lowers the cost: at the optimum
      }
    }
    if (stage == 0) result.converged = level_converged;
  }
  // The covariance of the final assignment's Gaussian likelihood.
  Eigen::FullPivLU<Matrix6> lu(H);
  if (lu.isInvertible()) result.covariance = lu.inverse();
  return result;
}

SurfelRegistrationResult register_scan(const std::vector<ScanBeam>& beams, const SurfelMap& map,
                                       const Eigen::Isometry3d& predicted_T_map_sensor,
                                       const SurfelRegistrationConfig& config) {
  // Frame A: the map's axes, its origin on the coarsest level's lattice next to the sensor.
  const double lattice = map.cell_size(map.config().levels - 1);
  const Eigen::Vector3d origin =
      (predicted_T_map_sensor.translation() / lattice).array().round() * lattice;
  const Eigen::Isometry3d T_A_sensor = Eigen::Translation3d(-origin) * predicted_T_map_sensor;
  SurfelMapConfig scene_config = map.config();
  scene_config.max_points_per_cell = 0;
  SurfelMap scene(scene_config, T_A_sensor.translation());
  for (const ScanBeam& b : beams) {
    const Eigen::Vector3d point = T_A_sensor * b.point;
    scene.insert(point, (point - T_A_sensor * b.origin).normalized(), b.sigma_m);
  }
  SurfelRegistrationConfig in_A = config;
  in_A.prior_mean = config.prior_mean.value_or(predicted_T_map_sensor);
  in_A.prior_scene_offset = T_A_sensor;
  SurfelRegistrationResult result =
      register_surfels(scene, map, Eigen::Isometry3d(Eigen::Translation3d(origin)), in_A);
  result.T_model_scene = result.T_model_scene * T_A_sensor;
  return result;
}

}  // namespace crossbench::mapping
