#include "robot/resource_path.hpp"

#include <cstdlib>
#include <sstream>

namespace crossbench::robot {
namespace {

namespace fs = std::filesystem;

// As rospack does: a package is a folder holding a package.xml, anywhere below a root; the
// folder name is taken as the package name (the manifest's <name> almost always agrees).
std::optional<fs::path> find_package(const std::string& name, const fs::path& root) {
  std::error_code ec;
  if (root.filename() == name && fs::is_directory(root, ec)) return root;
  if (fs::is_directory(root / name, ec)) return root / name;
  constexpr int kMaxDepth = 6;
  fs::recursive_directory_iterator it(root, fs::directory_options::skip_permission_denied, ec);
  for (; !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (it.depth() > kMaxDepth) {
      it.disable_recursion_pending();
      continue;
    }
    if (it->is_directory(ec) && it->path().filename() == name &&
        fs::exists(it->path() / "package.xml", ec)) {
      return it->path();
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<fs::path> resolve_resource(const std::string& uri, const fs::path& base_dir) {
  const std::string kPackage = "package://";
  const std::string kFile = "file://";
  if (uri.rfind(kPackage, 0) == 0) {
    const std::string rest = uri.substr(kPackage.size());
    const auto slash = rest.find('/');
    const std::string name = rest.substr(0, slash);
    const std::string inside = slash == std::string::npos ? "" : rest.substr(slash + 1);
    const char* env = std::getenv("ROS_PACKAGE_PATH");
    if (env == nullptr) return std::nullopt;
    std::stringstream roots(env);
    std::string root;
    while (std::getline(roots, root, ':')) {
      if (root.empty()) continue;
      if (auto dir = find_package(name, root)) return *dir / inside;
    }
    return std::nullopt;
  }
  if (uri.rfind(kFile, 0) == 0) return fs::path(uri.substr(kFile.size()));
  const fs::path path(uri);
  if (path.is_absolute()) return path;
  return base_dir / path;
}

}  // namespace crossbench::robot
