#include "tools/new_command.hpp"

#include <cstdio>
#include <fstream>

#include "embedded_files.hpp"

namespace crossbench::tools {
namespace {

struct Template {
  const char* name;
  const char* text;
  const char* about;
};

constexpr Template kTemplates[] = {
    {"flat", kTemplateFlat, "flat ground, one box, the rotating scanner"},
    {"planetary", kTemplatePlanetary, "rolling ground, craters and rocks (the flagship's kind)"},
    {"lab", kTemplateLab, "the seed report's indoor lab and its spiral scanner"},
    {"rubble", kTemplateRubble, "a rubble field with waypoints"},
};

}  // namespace

int new_command(const NewOptions& options) {
  if (options.list) {
    for (const auto& t : kTemplates) std::printf("%-10s %s\n", t.name, t.about);
    return 0;
  }
  const Template* chosen = nullptr;
  for (const auto& t : kTemplates)
    if (options.template_name == t.name) chosen = &t;
  if (!chosen) {
    std::string names;
    for (const auto& t : kTemplates) names += std::string(names.empty() ? "" : ", ") + t.name;
    std::fprintf(stderr, "crossbench: no template '%s'; there are %s\n",
                 options.template_name.c_str(), names.c_str());
    return 2;
  }
  const std::filesystem::path out = options.out.value_or(options.template_name + ".yaml");
  std::error_code ec;
  if (std::filesystem::exists(out, ec) && !options.force) {
    std::fprintf(stderr, "crossbench: %s exists; give --force to overwrite it\n", out.c_str());
    return 2;
  }
  // The shipped rover, where this build found it: the template names it by absolute path so
  // that the new file works wherever it is written.
  std::string text = chosen->text;
  const std::string placeholder = "@ROVER_URDF@";
  for (auto at = text.find(placeholder); at != std::string::npos; at = text.find(placeholder))
    text.replace(at, placeholder.size(), CROSSBENCH_ROVER_URDF);
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path(), ec);
  std::ofstream file(out);
  file << text;
  if (!file) {
    std::fprintf(stderr, "crossbench: cannot write %s\n", out.c_str());
    return 2;
  }
  std::printf("%s: a %s scenario; check it with `crossbench validate %s`\n", out.c_str(),
              chosen->name, out.c_str());
  return 0;
}

}  // namespace crossbench::tools
