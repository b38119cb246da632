#include "mapping/pose_graph.hpp"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>

#include <stdexcept>
#include <string>

namespace crossbench::mapping {

namespace {

// The error of one edge: the measured relative pose against the one the nodes imply, as
// (translation, 2 x the quaternion's vector part), whitened by the information's square root.
class EdgeError {
 public:
  EdgeError(const Eigen::Isometry3d& measured, const Eigen::Matrix<double, 6, 6>& information)
      : t_measured_(measured.translation()), q_measured_(measured.linear()) {
    sqrt_information_ = information.llt().matrixU();
  }

  template <typename T>
  bool operator()(const T* t_a, const T* q_a, const T* t_b, const T* q_b, T* out) const {
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> pa(t_a), pb(t_b);
    const Eigen::Map<const Eigen::Quaternion<T>> qa(q_a), qb(q_b);
    const Eigen::Quaternion<T> qa_inv = qa.conjugate();
    const Eigen::Quaternion<T> q_ab = qa_inv * qb;
    const Eigen::Matrix<T, 3, 1> t_ab = qa_inv * (pb - pa);
    const Eigen::Quaternion<T> dq = q_measured_.template cast<T>() * q_ab.conjugate();
    Eigen::Map<Eigen::Matrix<T, 6, 1>> residual(out);
    residual.template head<3>() = t_ab - t_measured_.template cast<T>();
    residual.template tail<3>() = T(2.0) * dq.vec();
    residual.applyOnTheLeft(sqrt_information_.template cast<T>());
    return true;
  }

 private:
  Eigen::Vector3d t_measured_;
  Eigen::Quaterniond q_measured_;
  Eigen::Matrix<double, 6, 6> sqrt_information_;
};

}  // namespace

int PoseGraph::add_node(const Eigen::Isometry3d& T_map_node) {
  Node n;
  Eigen::Map<Eigen::Vector3d>(n.translation) = T_map_node.translation();
  const Eigen::Quaterniond q(T_map_node.linear());
  Eigen::Map<Eigen::Quaterniond>(n.rotation) = q.normalized();
  nodes_.push_back(n);
  return static_cast<int>(nodes_.size()) - 1;
}

void PoseGraph::add_edge(const PoseGraphEdge& edge) {
  const int n = static_cast<int>(nodes_.size());
  if (edge.from < 0 || edge.from >= n || edge.to < 0 || edge.to >= n)
    throw std::invalid_argument("pose graph: edge " + std::to_string(edge.from) + " -> " +
                                std::to_string(edge.to) + " names a node that does not exist");
  if (edge.from == edge.to) throw std::invalid_argument("pose graph: an edge needs two nodes");
  const Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(edge.information);
  if (!edge.information.isApprox(edge.information.transpose()) || llt.info() != Eigen::Success ||
      !edge.information.allFinite())
    throw std::invalid_argument(
        "pose graph: an edge's information is not symmetric positive "
        "definite");
  edges_.push_back(edge);
}

PoseGraphSummary PoseGraph::optimize(int max_iterations) {
  ceres::Problem problem;
  for (const auto& e : edges_) {
    auto* cost = new ceres::AutoDiffCostFunction<EdgeError, 6, 3, 4, 3, 4>(
        new EdgeError(e.T_from_to, e.information));
    Node& a = nodes_[static_cast<std::size_t>(e.from)];
    Node& b = nodes_[static_cast<std::size_t>(e.to)];
    problem.AddResidualBlock(cost, nullptr, a.translation, a.rotation, b.translation, b.rotation);
  }
  for (auto& n : nodes_)
    if (problem.HasParameterBlock(n.rotation))
      problem.SetManifold(n.rotation, new ceres::EigenQuaternionManifold);
  if (!nodes_.empty() && problem.HasParameterBlock(nodes_[0].translation)) {
    problem.SetParameterBlockConstant(nodes_[0].translation);
    problem.SetParameterBlockConstant(nodes_[0].rotation);
  }
  PoseGraphSummary summary;
  if (edges_.empty()) return summary;
  ceres::Solver::Options options;
  options.max_num_iterations = max_iterations;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  // Eigen's own sparse Cholesky, compiled in: SuiteSparse's goes through whichever BLAS the
  // machine's alternatives pick (ATLAS here, OpenBLAS with its per-CPU kernels elsewhere).
  options.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
  options.num_threads = 1;  // results must not depend on the machine
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary s;
  ceres::Solve(options, &problem, &s);
  summary.iterations = static_cast<int>(s.iterations.size());
  summary.initial_cost = s.initial_cost;
  summary.final_cost = s.final_cost;
  summary.converged = s.termination_type == ceres::CONVERGENCE;
  return summary;
}

Eigen::Isometry3d PoseGraph::pose(int node) const {
  const Node& n = nodes_.at(static_cast<std::size_t>(node));
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Map<const Eigen::Quaterniond>(n.rotation).normalized().toRotationMatrix();
  T.translation() = Eigen::Map<const Eigen::Vector3d>(n.translation);
  return T;
}

}  // namespace crossbench::mapping
