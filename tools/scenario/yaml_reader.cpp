#include "tools/scenario/yaml_reader.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

namespace crossbench::tools {
namespace {

std::string describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  return "a map";
}

std::string range_text(const Range& r) {
  std::ostringstream s;
  if (std::isfinite(r.lo) && std::isfinite(r.hi)) {
    s << "between " << r.lo << " and " << r.hi;
  } else if (std::isfinite(r.lo)) {
    s << (r.lo_open ? "greater than " : "at least ") << r.lo;
  } else {
    s << "at most " << r.hi;
  }
  return s.str();
}

bool in_range(double v, const Range& r) {
  return std::isfinite(v) && (r.lo_open ? v > r.lo : v >= r.lo) && v <= r.hi;
}

}  // namespace

void Diagnostics::error(const YAML::Node& at, const std::string& key, const std::string& message) {
  for (const auto& [path, text] : overrides_) {
    if (key == path || key.rfind(path + ".", 0) == 0 || key.rfind(path + "[", 0) == 0) {
      problems_.push_back({"--set " + text, 0, 0, key, message});
      return;
    }
  }
  const YAML::Mark mark = at.IsDefined() ? at.Mark() : YAML::Mark::null_mark();
  problems_.push_back({file_, mark.line >= 0 ? mark.line + 1 : 0,
                       mark.column >= 0 ? mark.column + 1 : 0, key, message});
}

MapReader::MapReader(Diagnostics& diagnostics, YAML::Node in, YAML::Node out, std::string path)
    : diagnostics_(diagnostics), in_(in), out_(out), path_(std::move(path)) {
  if (in_.IsDefined() && !in_.IsNull() && !in_.IsMap()) {
    diagnostics_.error(in_, path_, "expected a map of keys, got " + describe(in_));
    valid_ = false;
  }
}

void MapReader::error(const std::string& key, const std::string& message) {
  diagnostics_.error(at(key), key_path(key), message);
}

bool MapReader::has(const std::string& key) const {
  return valid_ && in_.IsMap() && in_[key].IsDefined() && !in_[key].IsNull();
}

YAML::Node MapReader::child(const std::string& key) {
  used_.insert(key);
  return has(key) ? YAML::Node(in_[key]) : YAML::Node(YAML::NodeType::Undefined);
}

template <class T>
std::optional<T> MapReader::scalar(const std::string& key, const char* expected) {
  const YAML::Node node = child(key);
  if (!node.IsDefined()) return std::nullopt;
  try {
    if (!node.IsScalar()) throw YAML::BadConversion(node.Mark());
    return node.as<T>();
  } catch (const YAML::Exception&) {
    diagnostics_.error(node, key_path(key),
                       std::string("expected ") + expected + ", got " + describe(node));
    return std::nullopt;
  }
}

double MapReader::number(const std::string& key, double fallback, Range range) {
  const auto v = optional_number(key, range);
  out_[key] = v.value_or(fallback);
  return v.value_or(fallback);
}

std::optional<double> MapReader::optional_number(const std::string& key, Range range) {
  auto v = scalar<double>(key, "a number");
  if (v && !in_range(*v, range)) {
    diagnostics_.error(in_[key], key_path(key),
                       "expected a number " + range_text(range) + ", got " + describe(in_[key]));
    return std::nullopt;
  }
  if (v) out_[key] = *v;
  return v;
}

double MapReader::angle_deg(const std::string& key, double fallback_deg, Range range_deg) {
  return number(key, fallback_deg, range_deg) * std::numbers::pi / 180.0;
}

int MapReader::integer(const std::string& key, int fallback, Range range) {
  auto v = scalar<long long>(key, "a whole number");
  if (v && !in_range(static_cast<double>(*v), range)) {
    diagnostics_.error(
        in_[key], key_path(key),
        "expected a whole number " + range_text(range) + ", got " + describe(in_[key]));
    v.reset();
  }
  const int result = v ? static_cast<int>(*v) : fallback;
  out_[key] = result;
  return result;
}

std::uint64_t MapReader::unsigned_integer(const std::string& key, std::uint64_t fallback) {
  const auto v = scalar<std::uint64_t>(key, "a whole number >= 0");
  out_[key] = v.value_or(fallback);
  return v.value_or(fallback);
}

bool MapReader::boolean(const std::string& key, bool fallback) {
  const auto v = scalar<bool>(key, "true or false");
  out_[key] = v.value_or(fallback);
  return v.value_or(fallback);
}

std::string MapReader::text(const std::string& key, const std::string& fallback) {
  const auto v = scalar<std::string>(key, "a string");
  out_[key] = v.value_or(fallback);
  return v.value_or(fallback);
}

std::filesystem::path MapReader::file(const std::string& key, const std::filesystem::path& base) {
  const auto v = scalar<std::string>(key, "a string");
  if (!v || v->empty()) {
    out_[key] = "";
    return {};
  }
  const std::filesystem::path p(*v);
  const std::filesystem::path resolved = p.is_absolute() ? p : base / p;
  out_[key] = std::filesystem::absolute(resolved).lexically_normal().string();
  return resolved;
}

std::string MapReader::choice(const std::string& key, const std::string& fallback,
                              const std::vector<std::string>& choices) {
  const auto v = scalar<std::string>(key, "a string");
  if (v && std::find(choices.begin(), choices.end(), *v) == choices.end()) {
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
    diagnostics_.error(in_[key], key_path(key), "expected one of " + list + ", got '" + *v + "'");
  }
  const std::string result =
      v && std::find(choices.begin(), choices.end(), *v) != choices.end() ? *v : fallback;
  out_[key] = result;
  return result;
}

std::optional<Eigen::VectorXd> MapReader::vector(const std::string& key, int n, Range range) {
  const YAML::Node node = child(key);
  if (!node.IsDefined()) return std::nullopt;
  if (!node.IsSequence() || static_cast<int>(node.size()) != n) {
    diagnostics_.error(
        node, key_path(key),
        "expected a list of " + std::to_string(n) + " numbers, got " + describe(node));
    return std::nullopt;
  }
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) {
    try {
      v[i] = node[i].as<double>();
      if (!in_range(v[i], range)) throw YAML::BadConversion(node[i].Mark());
    } catch (const YAML::Exception&) {
      diagnostics_.error(
          node[i], key_path(key) + "[" + std::to_string(i) + "]",
          "expected a number " +
              (std::isfinite(range.lo) || std::isfinite(range.hi) ? range_text(range) + ", "
                                                                  : std::string()) +
              "got " + describe(node[i]));
      return std::nullopt;
    }
  }
  YAML::Node list(YAML::NodeType::Sequence);
  for (int i = 0; i < n; ++i) list.push_back(v[i]);
  list.SetStyle(YAML::EmitterStyle::Flow);
  out_[key] = list;
  return v;
}

Eigen::VectorXd MapReader::vector(const std::string& key, const Eigen::VectorXd& fallback,
                                  Range range) {
  if (child(key).IsDefined()) {
    return vector(key, static_cast<int>(fallback.size()), range).value_or(fallback);
  }
  YAML::Node list(YAML::NodeType::Sequence);
  for (int i = 0; i < fallback.size(); ++i) list.push_back(fallback[i]);
  list.SetStyle(YAML::EmitterStyle::Flow);
  out_[key] = list;
  return fallback;
}

MapReader MapReader::map(const std::string& key) {
  const YAML::Node node = child(key);
  out_[key] = YAML::Node(YAML::NodeType::Map);
  return MapReader(diagnostics_, node, out_[key], key_path(key));
}

std::vector<MapReader> MapReader::maps(const std::string& key) {
  const YAML::Node node = child(key);
  std::vector<MapReader> items;
  if (!node.IsDefined()) return items;
  if (!node.IsSequence()) {
    diagnostics_.error(node, key_path(key), "expected a list, got " + describe(node));
    return items;
  }
  YAML::Node out_list(YAML::NodeType::Sequence);
  for (std::size_t i = 0; i < node.size(); ++i) out_list.push_back(YAML::Node(YAML::NodeType::Map));
  out_[key] = out_list;
  for (std::size_t i = 0; i < node.size(); ++i) {
    items.emplace_back(diagnostics_, node[i], out_list[i],
                       key_path(key) + "[" + std::to_string(i) + "]");
  }
  return items;
}

void MapReader::finish() {
  if (!valid_ || !in_.IsMap()) return;
  for (const auto& item : in_) {
    const std::string key = item.first.as<std::string>();
    if (used_.count(key)) continue;
    std::string known;
    for (const auto& k : used_) known += (known.empty() ? "" : ", ") + k;
    diagnostics_.error(item.first, key_path(key), "unknown key (expected one of: " + known + ")");
  }
}

}  // namespace crossbench::tools
