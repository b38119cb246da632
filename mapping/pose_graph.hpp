#pragma once
// The allocentric map's SE(3) pose graph: key poses as nodes, map-to-map registrations as
// edges (a relative pose with its information), optimized with Ceres (inside the .cpp).
#include <Eigen/Geometry>

#include <vector>

namespace crossbench::mapping {

struct PoseGraphEdge {
  int from = 0;
  int to = 0;
  Eigen::Isometry3d T_from_to = Eigen::Isometry3d::Identity();  // the measurement
  // Over the error (translation, rotation) of the measurement, in the `from` node's frame
  // (the inverse of a registration's covariance).
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Identity();
};

struct PoseGraphSummary {
  int iterations = 0;
  double initial_cost = 0.0;
  double final_cost = 0.0;
  bool converged = false;
};

class PoseGraph {
 public:
  // Returns the node's id (0, 1, ...). The first node is held fixed: it anchors the map.
  int add_node(const Eigen::Isometry3d& T_map_node);
  // Throws std::invalid_argument for an unknown node, a self-loop or an information matrix
  // that is not symmetric positive definite.
  void add_edge(const PoseGraphEdge& edge);

  // Levenberg-Marquardt on every node but the first, single-threaded (deterministic).
  PoseGraphSummary optimize(int max_iterations = 50);

  std::size_t node_count() const { return nodes_.size(); }
  const std::vector<PoseGraphEdge>& edges() const { return edges_; }
  Eigen::Isometry3d pose(int node) const;

 private:
  struct Node {
    double translation[3];
    double rotation[4];  // Eigen's quaternion storage: x, y, z, w
  };
  std::vector<Node> nodes_;
  std::vector<PoseGraphEdge> edges_;
};

}  // namespace crossbench::mapping
