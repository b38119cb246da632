#pragma once
// Reads YAML maps key by key into plain values, collecting every problem (file, line,
// column, key, what was expected) instead of stopping at the first, and writing each value
// as used, defaults included, into a resolved copy of the document.
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "robot/input_error.hpp"

namespace crossbench::tools {

class Diagnostics {
 public:
  explicit Diagnostics(std::string file) : file_(std::move(file)) {}
  const std::string& file() const { return file_; }
  void error(const YAML::Node& at, const std::string& key, const std::string& message);
  // Values set from the command line: their problems name the --set, not the file.
  void add_override(const std::string& key, const std::string& text) { overrides_[key] = text; }
  void add(robot::InputProblem problem) { problems_.push_back(std::move(problem)); }
  const std::vector<robot::InputProblem>& problems() const { return problems_; }

 private:
  std::string file_;
  std::map<std::string, std::string> overrides_;
  std::vector<robot::InputProblem> problems_;
};

struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;  // lo itself is not allowed
  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true}; }
  static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false}; }
  static Range between(double a, double b) { return {a, b, false}; }
};

class MapReader {
 public:
  MapReader(Diagnostics& diagnostics, YAML::Node in, YAML::Node out, std::string path);

  bool has(const std::string& key) const;
  double number(const std::string& key, double fallback, Range range = {});
  std::optional<double> optional_number(const std::string& key, Range range = {});
  // Degrees in the file (key ends in _deg), radians returned.
  double angle_deg(const std::string& key, double fallback_deg, Range range_deg = {});
  int integer(const std::string& key, int fallback, Range range = {});
  std::uint64_t unsigned_integer(const std::string& key, std::uint64_t fallback);
  bool boolean(const std::string& key, bool fallback);
  std::string text(const std::string& key, const std::string& fallback);
  // A file named relative to `base` (the scenario's folder) unless absolute; empty when
  // missing. The resolved copy records it absolute, so that it runs from anywhere.
  std::filesystem::path file(const std::string& key, const std::filesystem::path& base);
  // One of `choices`; the fallback when missing.
  std::string choice(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& choices);
  // A list of `n` numbers, e.g. [x, y].
  std::optional<Eigen::VectorXd> vector(const std::string& key, int n, Range range = {});
  // The same with a fallback (its size is n), which the resolved copy records when missing.
  Eigen::VectorXd vector(const std::string& key, const Eigen::VectorXd& fallback, Range range = {});
  MapReader map(const std::string& key);
  std::vector<MapReader> maps(const std::string& key);
  // Reports keys that no read asked for.
  void finish();

  // The node of `key` when present, else this map's own node: where a problem with it points.
  YAML::Node at(const std::string& key) const { return has(key) ? YAML::Node(in_[key]) : in_; }
  std::string key_path(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  void error(const std::string& key, const std::string& message);

 private:
  YAML::Node child(const std::string& key);
  template <class T>
  std::optional<T> scalar(const std::string& key, const char* expected);

  Diagnostics& diagnostics_;
  const YAML::Node in_;  // const: operator[] must never add keys to the user's document
  YAML::Node out_;
  std::string path_;
  std::set<std::string> used_;
  bool valid_ = true;
};

}  // namespace crossbench::tools
