// crossbench: the command-line entry point.
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "tools/calibrate_command.hpp"
#include "tools/eval_command.hpp"
#include "tools/new_command.hpp"
#include "tools/preview_command.hpp"
#include "tools/provenance.hpp"
#include "tools/run_command.hpp"
#include "tools/scan_command.hpp"
#include "tools/suite_command.hpp"
#include "tools/sweep_command.hpp"
#include "tools/validate_command.hpp"

namespace {

constexpr const char* kUsage =
    "usage: crossbench run SCENARIO [--out DIR] [--seed N] [--threads N] [--set PATH=VALUE]... "
    "[--quiet]\n"
    "       crossbench scan SCENARIO [--out DIR] [--seed N] [--set PATH=VALUE]...\n"
    "       crossbench suite SCENARIO... [-j N] [--out DIR] [--junit FILE]\n"
    "                            [--set PATH=VALUE]...\n"
    "       crossbench sweep SCENARIO --param PATH=START:STOP:STEP [--seeds N] [-j N] [--out DIR]\n"
    "                            [--set PATH=VALUE]...\n"
    "       crossbench eval ate|rpe --gt A.tum --est B.tum [options]   (crossbench eval --help)\n"
    "       crossbench validate FILE... [--set PATH=VALUE]...\n"
    "       crossbench preview SCENARIO --out PNG [--px-per-m N] [--set PATH=VALUE]...\n"
    "       crossbench new --template flat|planetary|lab|rubble [--out FILE] [--force] | --list\n"
    "       crossbench calibrate SCENARIO --out FILE [--sensor NAME] [--turns N] [--set "
    "PATH=VALUE]...\n"
    "       crossbench version\n"
    "\n"
    "run      runs the closed-loop mission of SCENARIO (a YAML file, see worlds/README.md) and\n"
    "         writes summary.json, scenario.resolved.yaml, trajectory_gt.tum and odometry.tum\n"
    "         into DIR (default runs/<scenario>-<time>/). Exit 0 success, 1 failure, 2 error.\n"
    "suite    runs each SCENARIO (N at a time, every --set applied to each) into DIR/<name>/\n"
    "         (default runs/suite), prints a table, writes JUnit XML to FILE; exit 0 only if\n"
    "         every scenario met its expect:.\n"
    "sweep    runs SCENARIO for every value of one --set PATH (START to STOP by STEP) and seeds\n"
    "         1..N, N at a time, into DIR (default runs/sweep); writes sweep.csv,\n"
    "         success_rate.csv and success_rate.png (the success rate against the value).\n"
    "scan     one full 3D scan of each of the scenario's scanners from its start pose, written\n"
    "         as DIR/<sensor>.ply (returns) and DIR/<sensor>_truth.ply (true hits).\n"
    "validate checks each scenario FILE and builds its world without running it; prints every\n"
    "         problem with file, line, column and key. Exit 0 only when all files are valid.\n"
    "preview  a top-down picture of SCENARIO's world: terrain hill-shaded by height, objects in\n"
    "         their materials' colours, one scan from the start (cyan), start, waypoints, goal.\n"
    "new      writes a commented starting scenario (default ./<template>.yaml) to edit.\n"
    "calibrate estimates a rotating scanner's mount characteristic from its returns while the\n"
    "         rover stands at the start; writes YAML for the sensor's `calibration: FILE`.\n"
    "--set    overrides one scenario value: dots for keys, [i] for list items, e.g.\n"
    "         --set mission.time_limit_s=60 --set world.objects[2].pose.x=4\n";

int usage_error(const std::string& message) {
  std::fprintf(stderr, "crossbench: %s\n\n%s", message.c_str(), kUsage);
  return 2;
}

bool parse_integer(const char* text, long long lo, long long hi, long long& out) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text, &end, 10);
  if (errno != 0 || end == text || *end != '\0' || v < lo || v > hi) return false;
  out = v;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  using crossbench::tools::RunOptions;
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") ||
      !std::strcmp(argv[1], "help")) {
    std::fputs(kUsage, argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  const std::string command = argv[1];
  if (command == "version") {
    const auto p = crossbench::tools::provenance();
    std::printf("crossbench %s (%s, %s, %s)\n", p.version.c_str(), p.commit.c_str(),
                p.build_type.c_str(), p.compiler.c_str());
    return 0;
  }
  if (command == "eval") {
    const std::vector<std::string> args(argv + 2, argv + argc);
    return crossbench::tools::eval_command(args);
  }
  // `crossbench run --help` and the like: the usage, as for `crossbench --help`.
  for (int i = 2; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
      std::fputs(kUsage, stdout);
      return 0;
    }
  }
  if (command == "validate") {
    crossbench::tools::ValidateOptions validate;
    for (int i = 2; i < argc; ++i) {
      const std::string arg = argv[i];
      if (arg == "--set") {
        if (i + 1 >= argc || !std::strchr(argv[i + 1], '='))
          return usage_error("--set needs PATH=VALUE");
        validate.overrides.push_back(argv[++i]);
      } else if (!arg.empty() && arg[0] == '-') {
        return usage_error("unknown option '" + arg + "'");
      } else {
        validate.files.push_back(arg);
      }
    }
    if (validate.files.empty()) return usage_error("validate needs scenario files");
    return crossbench::tools::validate_command(validate);
  }
  if (command == "calibrate") {
    crossbench::tools::CalibrateOptions calibrate;
    for (int i = 2; i < argc; ++i) {
      const std::string arg = argv[i];
      const char* v = i + 1 < argc ? argv[i + 1] : nullptr;
      if (arg == "--out" || arg == "--sensor" || arg == "--turns" || arg == "--set") {
        if (!v) return usage_error(arg + " needs a value");
        ++i;
        if (arg == "--out") {
          calibrate.out = v;
        } else if (arg == "--sensor") {
          calibrate.sensor = v;
        } else if (arg == "--turns") {
          char* end = nullptr;
          calibrate.turns = std::strtod(v, &end);
          if (*end != '\0' || !(calibrate.turns >= 1.0 && calibrate.turns <= 100.0))
            return usage_error("--turns needs a number from 1 to 100");
        } else {
          if (!std::strchr(v, '=')) return usage_error("--set needs PATH=VALUE");
          calibrate.overrides.push_back(v);
        }
      } else if (arg == "--quiet") {
        // nothing to quieten: calibrate prints one line
      } else if (!arg.empty() && arg[0] == '-') {
        return usage_error("unknown option '" + arg + "'");
      } else if (calibrate.scenario.empty()) {
        calibrate.scenario = arg;
      } else {
        return usage_error("more than one scenario given ('" + arg + "')");
      }
    }
    if (calibrate.scenario.empty()) return usage_error("calibrate needs a scenario file");
    if (calibrate.out.empty()) return usage_error("calibrate needs --out FILE");
    return crossbench::tools::calibrate_command(calibrate);
  }
  if (command == "new") {
    crossbench::tools::NewOptions create;
    for (int i = 2; i < argc; ++i) {
      const std::string arg = argv[i];
      if (arg == "--template" || arg == "--out") {
        if (i + 1 >= argc) return usage_error(arg + " needs a value");
        if (arg == "--template")
          create.template_name = argv[++i];
        else
          create.out = argv[++i];
      } else if (arg == "--force") {
        create.force = true;
      } else if (arg == "--list") {
        create.list = true;
      } else {
        return usage_error("unknown argument '" + arg + "'");
      }
    }
    if (!create.list && create.template_name.empty())
      return usage_error("new needs --template NAME (or --list)");
    return crossbench::tools::new_command(create);
  }
  if (command == "preview") {
    crossbench::tools::PreviewOptions preview;
    for (int i = 2; i < argc; ++i) {
      const std::string arg = argv[i];
      const char* v = i + 1 < argc ? argv[i + 1] : nullptr;
      if (arg == "--out") {
        if (!v) return usage_error("--out needs a PNG file");
        preview.out = argv[++i];
      } else if (arg == "--px-per-m") {
        char* end = nullptr;
        const double n = v ? std::strtod(v, &end) : 0.0;
        if (!v || *end != '\0' || !(n >= 0.1 && n <= 1000))
          return usage_error("--px-per-m needs a number from 0.1 to 1000");
        preview.px_per_m = n;
        ++i;
      } else if (arg == "--set") {
        if (!v || !std::strchr(v, '=')) return usage_error("--set needs PATH=VALUE");
        preview.overrides.push_back(argv[++i]);
      } else if (!arg.empty() && arg[0] == '-') {
        return usage_error("unknown option '" + arg + "'");
      } else if (preview.scenario.empty()) {
        preview.scenario = arg;
      } else {
        return usage_error("more than one scenario given ('" + arg + "')");
      }
    }
    if (preview.scenario.empty()) return usage_error("preview needs a scenario file");
    if (preview.out.empty()) return usage_error("preview needs --out PNG");
    return crossbench::tools::preview_command(preview);
  }
  if (command == "sweep") {
    crossbench::tools::SweepOptions sweep;
    sweep.binary = std::filesystem::canonical("/proc/self/exe");
    for (int i = 2; i < argc; ++i) {
      const std::string arg = argv[i];
      const auto value = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
      long long n;
      if (arg == "-j" || arg == "--jobs") {
        const char* v = value();
        if (!v || !parse_integer(v, 1, 64, n))
          return usage_error("-j needs a whole number from 1 to 64");
        sweep.jobs = static_cast<int>(n);
      } else if (arg == "--seeds") {
        const char* v = value();
        if (!v || !parse_integer(v, 1, 10000, n))
          return usage_error("--seeds needs a whole number from 1 to 10000");
        sweep.seeds = static_cast<int>(n);
      } else if (arg == "--set") {
        const char* v = value();
        if (!v || !std::strchr(v, '=')) return usage_error("--set needs PATH=VALUE");
        sweep.overrides.push_back(v);
      } else if (arg == "--param") {
        const char* v = value();
        if (!v) return usage_error("--param needs PATH=START:STOP:STEP");
        sweep.param = v;
      } else if (arg == "--out") {
        const char* v = value();
        if (!v) return usage_error("--out needs a directory");
        sweep.out = v;
      } else if (!arg.empty() && arg[0] == '-') {
        return usage_error("unknown option '" + arg + "'");
      } else if (sweep.scenario.empty()) {
        sweep.scenario = arg;
      } else {
        return usage_error("more than one scenario given ('" + arg + "')");
      }
    }
    if (sweep.scenario.empty()) return usage_error("sweep needs a scenario file");
    if (sweep.param.empty()) return usage_error("sweep needs --param PATH=START:STOP:STEP");
    return crossbench::tools::sweep_command(sweep);
  }
  if (command == "suite") {
    crossbench::tools::SuiteOptions suite;
    suite.binary = std::filesystem::canonical("/proc/self/exe");
    for (int i = 2; i < argc; ++i) {
      const std::string arg = argv[i];
      const auto value = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
      if (arg == "-j" || arg == "--jobs") {
        const char* v = value();
        long long jobs;
        if (!v || !parse_integer(v, 1, 64, jobs))
          return usage_error("-j needs a whole number from 1 to 64");
        suite.jobs = static_cast<int>(jobs);
      } else if (arg == "--out") {
        const char* v = value();
        if (!v) return usage_error("--out needs a directory");
        suite.out = v;
      } else if (arg == "--junit") {
        const char* v = value();
        if (!v) return usage_error("--junit needs a file");
        suite.junit = v;
      } else if (arg == "--set") {
        const char* v = value();
        if (!v || !std::strchr(v, '=')) return usage_error("--set needs PATH=VALUE");
        suite.overrides.push_back(v);
      } else if (!arg.empty() && arg[0] == '-') {
        return usage_error("unknown option '" + arg + "'");
      } else {
        suite.scenarios.push_back(arg);
      }
    }
    if (suite.scenarios.empty()) return usage_error("suite needs scenario files");
    return crossbench::tools::suite_command(suite);
  }
  if (command != "run" && command != "scan")
    return usage_error("unknown command '" + command + "'");
  RunOptions options;
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto value = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    if (arg == "--out") {
      const char* v = value();
      if (!v) return usage_error("--out needs a directory");
      options.out = v;
    } else if (arg == "--seed") {
      const char* v = value();
      long long seed;
      if (!v || !parse_integer(v, 0, std::numeric_limits<long long>::max(), seed))
        return usage_error("--seed needs a whole number >= 0");
      options.seed = static_cast<std::uint64_t>(seed);
    } else if (arg == "--threads") {
      const char* v = value();
      long long threads;
      if (!v || !parse_integer(v, 1, 256, threads))
        return usage_error("--threads needs a whole number from 1 to 256");
      options.threads = static_cast<int>(threads);
    } else if (arg == "--set") {
      const char* v = value();
      if (!v || !std::strchr(v, '=')) return usage_error("--set needs PATH=VALUE");
      options.overrides.push_back(v);
    } else if (arg.rfind("--set=", 0) == 0) {
      options.overrides.push_back(arg.substr(6));
    } else if (arg == "--quiet") {
      options.quiet = true;
    } else if (!arg.empty() && arg[0] == '-') {
      return usage_error("unknown option '" + arg + "'");
    } else if (options.scenario.empty()) {
      options.scenario = arg;
    } else {
      return usage_error("more than one scenario given ('" + arg + "')");
    }
  }
  if (options.scenario.empty()) return usage_error(command + " needs a scenario file");
  if (command == "scan") {
    crossbench::tools::ScanOptions scan{options.scenario, options.out, options.overrides};
    if (options.seed) scan.overrides.push_back("seed=" + std::to_string(*options.seed));
    return crossbench::tools::scan_command(scan);
  }
  return crossbench::tools::run_command(options);
}
