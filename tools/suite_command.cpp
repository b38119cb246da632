#include "tools/suite_command.hpp"

#include <sys/wait.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>

#include "tools/shell_quote.hpp"

namespace crossbench::tools {

namespace {

namespace fs = std::filesystem;

struct Row {
  std::string name;
  bool ran = false;
  bool passed = false;
  std::string result, reason, why;
  double sim_s = 0.0, wall_s = 0.0;
  std::optional<double> ate_m;  // the localization the robot drove on, if evaluated
};

// The ATE column's cell: centimetres, or "-" for a run without a localization figure.
std::string ate_cell(const Row& r) {
  if (!r.ate_m) return "-";
  char cell[32];
  std::snprintf(cell, sizeof cell, "%.1f", 100.0 * *r.ate_m);
  return cell;
}

std::string xml(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

Row run_one(const SuiteOptions& options, const fs::path& scenario) {
  Row row;
  row.name = scenario.stem().string();
  const fs::path dir = options.out / row.name;
  std::error_code ec;
  fs::remove_all(dir, ec);
  std::string sets;
  for (const auto& o : options.overrides) sets += " --set " + shell_quote(o);
  const std::string command = shell_quote(options.binary.string()) + " run " +
                              shell_quote(scenario.string()) + " --out " +
                              shell_quote(dir.string()) + sets + " --quiet > " +
                              shell_quote((options.out / (row.name + ".log")).string()) + " 2>&1";
  const int status = std::system(command.c_str());
  row.ran = WIFEXITED(status);
  std::ifstream in(dir / "summary.json");
  if (!in) {
    row.why = "no summary.json (see " + row.name + ".log)";
    return row;
  }
  try {
    const nlohmann::json s = nlohmann::json::parse(in);
    row.result = s.value("result", "");
    row.reason = s.value("reason", "");
    row.sim_s = s.value("sim_time_s", 0.0);
    row.wall_s = s.value("wall_time_s", 0.0);
    if (s.contains("localization") && s["localization"].contains("ate_m"))
      row.ate_m = s["localization"]["ate_m"].value("rmse", 0.0);
    if (s.contains("expect")) {
      row.passed = s["expect"].value("passed", false);
      for (const auto& c : s["expect"]["checks"]) {
        if (c.value("passed", false)) continue;
        if (!row.why.empty()) row.why += "; ";
        row.why += c.value("name", "") + ": expected " + c.value("expected", "") + ", got " +
                   c.value("actual", "");
      }
    } else {
      row.why = "no expectations in summary.json";
    }
  } catch (const std::exception& e) {
    row.why = std::string("unreadable summary.json: ") + e.what();
  }
  return row;
}

void write_junit(const fs::path& file, const std::vector<Row>& rows) {
  int failures = 0;
  double total = 0.0;
  for (const auto& r : rows) {
    failures += !r.passed;
    total += r.wall_s;
  }
  std::ofstream out(file);
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out << "<testsuites><testsuite name=\"crossbench\" tests=\"" << rows.size() << "\" failures=\""
      << failures << "\" time=\"" << total << "\">\n";
  for (const auto& r : rows) {
    out << "  <testcase classname=\"missions\" name=\"" << xml(r.name) << "\" time=\"" << r.wall_s
        << "\">";
    if (!r.passed) out << "<failure message=\"" << xml(r.why) << "\"/>";
    out << "<system-out>" << xml(r.result + " (" + r.reason + ")") << "</system-out></testcase>\n";
  }
  out << "</testsuite></testsuites>\n";
}

// DIR/index.html: one row per scenario, linking its report, with the elevation map as a
// thumbnail where the run made one.
void write_index(const fs::path& dir, const std::vector<Row>& rows) {
  std::ofstream out(dir / "index.html");
  int missed = 0;
  for (const auto& r : rows) missed += !r.passed;
  out << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>crossbench "
         "suite</title>\n<style>body{font:14px/1.4 system-ui,sans-serif;margin:24px;color:#1d2330;"
         "background:#f4f3ef}table{border-collapse:collapse;background:#fff}td,th{padding:6px "
         "12px;border-bottom:1px solid #ddd;text-align:left;vertical-align:middle}th{color:#5b6375;"
         "font-weight:500}.met{color:#2f8f4e;font-weight:600}.missed{color:#c0392b;font-weight:600}"
         "img{height:56px;border-radius:3px}</style></head><body>\n<h1>crossbench suite</h1>\n<p>"
      << rows.size() << " scenarios, " << missed
      << " missed their expectations.</p>\n<table>\n<tr><th>scenario</th><th>map</th><th>result"
         "</th><th>reason</th><th>sim [s]</th><th>wall [s]</th><th>ATE [cm]</th>"
         "<th>expectations</th></tr>\n";
  char times[64];
  for (const auto& r : rows) {
    const std::string name = xml(r.name);
    const bool report = fs::exists(dir / r.name / "report.html");
    out << "<tr><td>" << (report ? "<a href=\"" + name + "/report.html\">" + name + "</a>" : name)
        << "</td><td>";
    if (fs::exists(dir / r.name / "elevation.png"))
      out << "<img src=\"" << name << "/elevation.png\" alt=\"elevation map of " << name << "\">";
    std::snprintf(times, sizeof times, "</td><td>%.1f</td><td>%.2f</td>", r.sim_s, r.wall_s);
    out << "</td><td>" << xml(r.result) << "</td><td>" << xml(r.reason) << times << "<td>"
        << ate_cell(r) << "</td><td class=\""
        << (r.passed ? "met\">met" : "missed\">MISSED: " + xml(r.why)) << "</td></tr>\n";
  }
  out << "</table>\n</body></html>\n";
}

}  // namespace

int suite_command(const SuiteOptions& options) {
  if (options.scenarios.empty()) {
    std::fprintf(stderr, "crossbench: suite needs scenario files\n");
    return 2;
  }
  std::error_code ec;
  fs::create_directories(options.out, ec);
  if (ec) {
    std::fprintf(stderr, "crossbench: cannot create %s: %s\n", options.out.c_str(),
                 ec.message().c_str());
    return 2;
  }
  std::vector<Row> rows(options.scenarios.size());
  std::atomic<std::size_t> next{0};
  std::mutex print;
  const auto worker = [&] {
    for (std::size_t i = next++; i < rows.size(); i = next++) {
      rows[i] = run_one(options, options.scenarios[i]);
      const std::lock_guard<std::mutex> lock(print);
      std::printf("%-20s %s\n", rows[i].name.c_str(), rows[i].passed ? "ok" : "MISSED");
      std::fflush(stdout);
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < std::max(1, options.jobs); ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();

  // ATE: the pose the autonomy drove on (trajectory_est.tum) against the truth, after SE(3)
  // alignment; with `--set localization.method=slam` the SLAM's, world by world.
  int width = 20;  // the name column, as wide as the longest name
  for (const auto& r : rows) width = std::max(width, static_cast<int>(r.name.size()));
  std::printf("\n%-*s %-8s %-14s %8s %8s %8s  %s\n", width, "scenario", "result", "reason",
              "sim [s]", "wall [s]", "ATE [cm]", "expectations");
  int missed = 0;
  for (const auto& r : rows) {
    missed += !r.passed;
    std::printf("%-*s %-8s %-14s %8.1f %8.2f %8s  %s\n", width, r.name.c_str(), r.result.c_str(),
                r.reason.c_str(), r.sim_s, r.wall_s, ate_cell(r).c_str(),
                r.passed ? "met" : ("MISSED: " + r.why).c_str());
  }
  std::printf("\n%zu scenarios, %d missed their expectations\n", rows.size(), missed);
  if (options.junit) write_junit(*options.junit, rows);
  write_index(options.out, rows);
  std::printf("reports: %s\n", fs::absolute(options.out / "index.html").lexically_normal().c_str());
  return missed == 0 ? 0 : 1;
}

}  // namespace crossbench::tools
