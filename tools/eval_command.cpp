#include "tools/eval_command.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <stdexcept>

#include "robot/input_error.hpp"
#include "tools/trajectory_eval.hpp"

namespace crossbench::tools {

namespace {

constexpr const char* kEvalUsage =
    "usage: crossbench eval ate --gt A.tum --est B.tum [--align se3|sim3|none] [--max-dt S] "
    "[--json]\n"
    "       crossbench eval rpe --gt A.tum --est B.tum [--delta D] [--unit s|m|frames] "
    "[--max-dt S] [--json]\n"
    "ate      absolute trajectory error (m) after aligning the estimate onto ground truth\n"
    "         (default se3, Umeyama); poses associated within --max-dt (default 0.02 s).\n"
    "rpe      relative pose error over pose pairs --delta apart (default 1 s; metres along\n"
    "         the ground truth or frames), translation (m) and rotation (deg).\n";

int eval_usage_error(const std::string& message) {
  std::fprintf(stderr, "crossbench eval: %s\n\n%s", message.c_str(), kEvalUsage);
  return 2;
}

bool parse_positive(const std::string& text, double& out) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !std::isfinite(v) || v <= 0.0) return false;
  out = v;
  return true;
}

nlohmann::json stats_json(const ErrorStats& s) {
  return {{"count", s.count}, {"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median},
          {"std", s.std},     {"min", s.min},   {"max", s.max}};
}

const char* alignment_name(Alignment a) {
  return a == Alignment::none ? "none" : a == Alignment::se3 ? "se3" : "sim3";
}

const char* unit_name(DeltaUnit u) {
  return u == DeltaUnit::seconds ? "s" : u == DeltaUnit::metres ? "m" : "frames";
}

void print_stats(const char* title, const ErrorStats& s) {
  std::printf(
      "%s (%zu pairs)\n  rmse   %.6f\n  mean   %.6f\n  median %.6f\n  std    %.6f\n"
      "  min    %.6f\n  max    %.6f\n",
      title, s.count, s.rmse, s.mean, s.median, s.std, s.min, s.max);
}

}  // namespace

int eval_command(const std::vector<std::string>& args) {
  if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
    std::fputs(kEvalUsage, stdout);
    return 0;
  }
  if (args.empty() || (args[0] != "ate" && args[0] != "rpe"))
    return eval_usage_error(args.empty() ? "needs ate or rpe" : "unknown metric '" + args[0] + "'");
  const bool ate = args[0] == "ate";
  std::string gt_file, est_file;
  Alignment alignment = Alignment::se3;
  DeltaUnit unit = DeltaUnit::seconds;
  double max_dt = 0.02, delta = 1.0;
  bool json = false;
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& arg = args[i];
    const auto value = [&]() -> std::optional<std::string> {
      if (i + 1 < args.size()) return args[++i];
      return std::nullopt;
    };
    if (arg == "--gt" || arg == "--est") {
      const auto v = value();
      if (!v) return eval_usage_error(arg + " needs a TUM file");
      (arg == "--gt" ? gt_file : est_file) = *v;
    } else if (arg == "--align" && ate) {
      const auto v = value();
      if (!v || !parse_alignment(*v, alignment))
        return eval_usage_error("--align needs se3, sim3 or none");
    } else if (arg == "--max-dt") {
      const auto v = value();
      if (!v || !parse_positive(*v, max_dt))
        return eval_usage_error("--max-dt needs a positive number of seconds");
    } else if (arg == "--delta" && !ate) {
      const auto v = value();
      if (!v || !parse_positive(*v, delta))
        return eval_usage_error("--delta needs a positive number");
    } else if (arg == "--unit" && !ate) {
      const auto v = value();
      if (!v || !parse_delta_unit(*v, unit)) return eval_usage_error("--unit needs s, m or frames");
    } else if (arg == "--json") {
      json = true;
    } else {
      return eval_usage_error("unknown option '" + arg + "' for eval " + args[0]);
    }
  }
  if (gt_file.empty() || est_file.empty()) return eval_usage_error("needs --gt and --est");
  try {
    const auto gt = read_tum(gt_file);
    const auto est = read_tum(est_file);
    if (ate) {
      const AteResult r = absolute_trajectory_error(gt, est, max_dt, alignment);
      if (json) {
        std::printf("%s\n", nlohmann::json{{"metric", "ate"},
                                           {"unit", "m"},
                                           {"align", alignment_name(alignment)},
                                           {"scale", r.scale},
                                           {"translation", stats_json(r.translation_m)}}
                                .dump(2)
                                .c_str());
      } else {
        print_stats("ATE translation (m)", r.translation_m);
        if (alignment == Alignment::sim3) std::printf("  scale  %.6f\n", r.scale);
      }
    } else {
      const RpeResult r = relative_pose_error(gt, est, max_dt, delta, unit);
      if (json) {
        std::printf("%s\n", nlohmann::json{{"metric", "rpe"},
                                           {"delta", delta},
                                           {"delta_unit", unit_name(unit)},
                                           {"translation_m", stats_json(r.translation_m)},
                                           {"rotation_deg", stats_json(r.rotation_deg)}}
                                .dump(2)
                                .c_str());
      } else {
        print_stats("RPE translation (m)", r.translation_m);
        print_stats("RPE rotation (deg)", r.rotation_deg);
      }
    }
  } catch (const robot::InputError& e) {
    for (const auto& p : e.problems())
      std::fprintf(stderr, "crossbench eval: %s\n", p.to_string().c_str());
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "crossbench eval: %s\n", e.what());
    return 2;
  }
  return 0;
}

}  // namespace crossbench::tools
