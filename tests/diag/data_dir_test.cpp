// Shipped data lookup: $VAR wins, then the installed layout beside the executable, then the build tree unless $WEAVE_NO_BUILD_TREE.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "weave/diag/data_dir.hpp"

using namespace weave;
namespace fs = std::filesystem;

namespace {

/// Sets (or, with nullptr, unsets) one environment variable for a scope, restoring it after.
struct EnvVar {
  std::string name;
  bool had = false;
  std::string old;
  EnvVar(const char* n, const char* value) : name(n) {
    if (const char* v = std::getenv(n)) had = true, old = v;
    if (value) ::setenv(n, value, 1);
    else ::unsetenv(n);
  }
  ~EnvVar() {
    if (had) ::setenv(name.c_str(), old.c_str(), 1);
    else ::unsetenv(name.c_str());
  }
};

const std::string kKind = "data-dir-test-" + std::to_string(::getpid());

}  // namespace

TEST_CASE("data_dir: the executable's folder is where the test runs from", "[data_dir]") {
  const fs::path exe = fs::read_symlink("/proc/self/exe");
  CHECK(diag::executable_dir() == exe.parent_path().string());
}

TEST_CASE("data_dir: the variable wins, even over an installed folder and the build tree", "[data_dir]") {
  EnvVar v("WEAVE_DATA_DIR_TEST", "/some/where");
  CHECK(diag::data_dir(kKind, "WEAVE_DATA_DIR_TEST", "/build/tree") == "/some/where");
}

TEST_CASE("data_dir: an empty variable counts as unset", "[data_dir]") {
  EnvVar v("WEAVE_DATA_DIR_TEST", "");
  EnvVar off("WEAVE_NO_BUILD_TREE", nullptr);
  CHECK(diag::data_dir(kKind, "WEAVE_DATA_DIR_TEST", "/build/tree") == "/build/tree");
}

TEST_CASE("data_dir: the installed layout beside the executable wins over the build tree", "[data_dir]") {
  EnvVar v("WEAVE_DATA_DIR_TEST", nullptr);
  EnvVar off("WEAVE_NO_BUILD_TREE", nullptr);
  const fs::path installed = fs::path(diag::executable_dir()).parent_path() / "share" / "weave" / kKind;
  const std::string expected = installed.string();
  CHECK(diag::data_dir(kKind, "WEAVE_DATA_DIR_TEST", "/build/tree") == "/build/tree");  // not there yet
  fs::create_directories(installed);
  const std::string found = diag::data_dir(kKind, "WEAVE_DATA_DIR_TEST", "/build/tree");
  fs::remove(installed);
  CHECK(found == expected);
}

TEST_CASE("data_dir: WEAVE_NO_BUILD_TREE turns the build tree off, and the installed path is named instead", "[data_dir]") {
  EnvVar v("WEAVE_DATA_DIR_TEST", nullptr);
  EnvVar off("WEAVE_NO_BUILD_TREE", "1");
  const fs::path installed = fs::path(diag::executable_dir()).parent_path() / "share" / "weave" / kKind;
  CHECK(diag::data_dir(kKind, "WEAVE_DATA_DIR_TEST", "/build/tree") == installed.string());
}
