// Finding shipped data: $VAR, then the installed layout next to the executable, then the build tree as a last resort.
#include "weave/diag/data_dir.hpp"

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace weave::diag {

namespace fs = std::filesystem;

std::string executable_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec || exe.empty()) return "";
  return exe.parent_path().string();
}

std::string data_dir(const std::string& kind, const char* env_var, const std::string& build_tree) {
  if (const char* env = env_var ? std::getenv(env_var) : nullptr; env && *env) return env;
  const std::string exe = executable_dir();
  std::string installed;
  if (!exe.empty()) {
    installed = (fs::path(exe).parent_path() / "share" / "weave" / kind).string();
    std::error_code ec;
    if (fs::is_directory(installed, ec)) return installed;
  }
  const char* no_build_tree = std::getenv("WEAVE_NO_BUILD_TREE");
  if (!build_tree.empty() && !(no_build_tree && *no_build_tree)) return build_tree;
  return installed;
}

}  // namespace weave::diag
