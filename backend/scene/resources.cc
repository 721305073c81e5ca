// Where the robots/ and scenes/ folders are: $TANDEM_HOME, else upwards from the executable,
// else upwards from the current folder.
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string>

#include "scene/world.h"

namespace tandem::scene {

namespace fs = std::filesystem;

namespace {

bool HoldsResources(const fs::path& dir) {
  std::error_code ec;
  return fs::is_directory(dir / "robots", ec) && fs::is_directory(dir / "scenes", ec);
}

std::optional<fs::path> FindUpwards(fs::path dir) {
  for (; !dir.empty(); dir = dir.parent_path()) {
    if (HoldsResources(dir)) {
      return dir;
    }
    if (dir == dir.root_path()) {
      break;
    }
  }
  return std::nullopt;
}

}  // namespace

fs::path ResourceRoot() {
  if (const char* home = std::getenv("TANDEM_HOME"); home != nullptr && *home != '\0') {
    if (!HoldsResources(home)) {
      throw std::runtime_error(std::string("TANDEM_HOME=") + home +
                               " does not hold robots/ and scenes/");
    }
    return fs::absolute(home).lexically_normal();
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    if (auto root = FindUpwards(exe.parent_path())) {
      return *root;
    }
  }
  if (auto root = FindUpwards(fs::current_path())) {
    return *root;
  }
  throw std::runtime_error(
      "cannot find the folder holding robots/ and scenes/ (looked upwards from the executable " +
      exe.string() + " and the current folder); set TANDEM_HOME");
}

fs::path DefaultScenePath() { return ResourceRoot() / "scenes" / "default.json"; }

}  // namespace tandem::scene
