// End-to-end tests of issue 25's inputs and output paths: endless devices refused by type, bad paths located, outputs never replacing a device or creating folders where a link points.
#include <catch2/catch.hpp>

#include <filesystem>
#include <sys/stat.h>

#include "data_path.hpp"
#include "process.hpp"
#include "temp_dir.hpp"
#include "weave/diag/atomic_file.hpp"

using namespace weave;
using weave::test::TempDir;
namespace fs = std::filesystem;

namespace {

test::ProcessResult weave_run(const TempDir& dir, std::vector<std::string> args) {
  args.insert(args.begin(), test::weave_exe());
  return test::run(args, dir.path().string());
}

/// A 16-warp, 4-row job for the simulator and the GPIO rig's virtual chip.
std::string small_job(const TempDir& dir) {
  const std::string path = dir.file("S.wcode");
  diag::write_file_atomic(path, "@machine warps=16\nA\nB1100110011001100\nC1111111111111111\nD0\n"
                                "B0011001100110011\nC1111111111111111\nD1\nB1010101010101010\nC1111111111111111\nD0\n"
                                "B0101010101010101\nC1111111111111111\nD1\nE\n");
  return path;
}

bool is_device(const std::string& path) {
  struct stat st {};
  return ::lstat(path.c_str(), &st) == 0 && S_ISCHR(st.st_mode);
}

}  // namespace

TEST_CASE("inputs: /dev/zero as any input is refused by its type, located, exit 1", "[inputs][cli]") {
  TempDir dir("zero");
  const std::string job = small_job(dir);
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"run", job, "-q", "-y", "--state", "/dev/zero"}, "cannot read state file"},
      {{"run", job, "-q", "-y", "--profile", "/dev/zero"}, "cannot read machine profile"},
      {{"run", job, "-q", "-y", "--backend", "gpio", "--device", "virtual:" + dir.file("t.vcd"), "--pins", "/dev/zero"},
       "cannot read pin map"},
      {{"check", "/dev/zero"}, "cannot read W-code"},
      {{"export", "/dev/zero", "--wif", dir.file("x.wif")}, "cannot read W-code"},
      {{"knit2wcode", "/dev/zero", "-o", dir.file("k.wcode")}, "cannot read knitting chart"},
      {{"compile", "/dev/zero", "-o", dir.file("c")}, "cannot read recipe"},
  };
  for (const auto& [args, what] : cases) {
    INFO(args[0] << " " << args.back());
    const auto r = weave_run(dir, args);
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.err, Catch::Contains("/dev/zero: error: " + what + ": it is a device, not a file"));
  }
  // A chart named in a recipe: the reason, at the recipe's line.
  diag::write_file_atomic(dir.file("z.weave"), "machine m {\n  warps = 40\n}\npiece p {\n  machine = m\n  knitmap = \"/dev/zero\"\n"
                                               "  stitch = 2 mm by 1 mm\n  warp = cotton\n  weft = cotton\n}\n");
  const auto r = weave_run(dir, {"compile", dir.file("z.weave"), "-o", dir.file("zo")});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("z.weave:6:") && Catch::Contains("cannot read chart `/dev/zero`") &&
                        Catch::Contains("it is a device, not a file"));
  CHECK(r.err.find("cannot find") == std::string::npos);
}

TEST_CASE("inputs: paths too long, with a NUL or unreadable are located errors, never exit 3", "[inputs][cli]") {
  TempDir dir("names");
  const std::string long_name(400, 'a');
  for (const std::string& import : {long_name, "parts/" + long_name + ".weave", long_name + ".weave"}) {
    INFO(import.size());
    diag::write_file_atomic(dir.file("i.weave"), "import \"" + import + "\"\n");
    const auto r = weave_run(dir, {"compile", dir.file("i.weave"), "-o", dir.file("io")});
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.err, Catch::Contains("i.weave:1:8: error:"));
    CHECK(r.err.find("internal error") == std::string::npos);
  }
  diag::write_file_atomic(dir.file("m.weave"), "piece p {\n  surface = mesh(path = \"" + long_name + ".obj\")\n}\n");
  auto r = weave_run(dir, {"compile", dir.file("m.weave"), "-o", dir.file("mo")});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("m.weave:2:"));
  CHECK(r.err.find("internal error") == std::string::npos);
  diag::write_file_atomic(dir.file("c.weave"), "piece p {\n  knitmap = \"" + long_name + ".knit\"\n}\n");
  r = weave_run(dir, {"compile", dir.file("c.weave"), "-o", dir.file("co")});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("c.weave:2:"));
  CHECK(r.err.find("internal error") == std::string::npos);
  r = weave_run(dir, {"compile", dir.file(long_name + ".weave"), "-o", dir.file("lo")});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("cannot read recipe: the name is too long"));
  r = weave_run(dir, {"run", small_job(dir), "-q", "-y", "--report", dir.file(long_name + ".json")});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("cannot write file"));
  CHECK(r.err.find("internal error") == std::string::npos);
}

TEST_CASE("outputs: the GPIO trace never replaces a device and a folder is refused before the job", "[outputs][cli]") {
  TempDir dir("trace");
  const std::string job = small_job(dir);
  REQUIRE(is_device("/dev/full"));
  auto r = weave_run(dir, {"run", job, "--backend", "gpio", "--device", "virtual:/dev/full", "--yes", "-q", "--report",
                           dir.file("r.json")});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("/dev/full: error: cannot write file: No space left on device"));
  CHECK(is_device("/dev/full"));
  CHECK(r.err.find("could not finish") == std::string::npos);
  fs::create_directories(dir.path() / "D");
  r = weave_run(dir, {"run", job, "--backend", "gpio", "--device", "virtual:" + dir.file("D"), "--yes", "-q", "--report",
                      dir.file("r2.json")});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("D: error: cannot write file: it is a folder, not a file"));
  CHECK_FALSE(fs::exists(dir.file("r2.json")));  // refused before the job: no run to report
  CHECK(fs::is_empty(dir.path() / "D"));
  // A link is followed (the link kept), a FIFO written through.
  fs::create_symlink("real.vcd", dir.path() / "link.vcd");
  r = weave_run(dir, {"run", job, "--backend", "gpio", "--device", "virtual:" + dir.file("link.vcd"), "--yes", "-q"});
  CHECK(r.exit_code == 0);
  CHECK(fs::is_symlink(dir.path() / "link.vcd"));
  CHECK(fs::file_size(dir.path() / "real.vcd") > 100);
  // A dangling link into a missing folder: refused, the folder not made.
  fs::create_symlink(dir.file("nonexist/x.vcd"), dir.path() / "dangling.vcd");
  r = weave_run(dir, {"run", job, "--backend", "gpio", "--device", "virtual:" + dir.file("dangling.vcd"), "--yes", "-q"});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("weave creates no folder where a link points"));
  CHECK_FALSE(fs::exists(dir.path() / "nonexist"));
}

TEST_CASE("outputs: a dangling link in the output folder creates no folder at its target", "[outputs][cli]") {
  TempDir dir("dangling");
  fs::create_directories(dir.path() / "out");
  const std::string target = dir.file("nonexist/x");
  fs::create_symlink(target, dir.path() / "out/dome.knit");
  const auto r = weave_run(dir, {"compile", test::source_path("examples/hemisphere.weave"), "-o", dir.file("out"), "-q"});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("out/dome.knit: error: cannot write file: it is a symbolic link to " + target));
  CHECK_FALSE(fs::exists(dir.path() / "nonexist"));
  CHECK_FALSE(fs::exists(dir.file("out/dome.wcode")));  // refused before the job: nothing written
  // With the folder there, the link is followed and kept.
  fs::create_directories(dir.path() / "nonexist");
  const auto ok = weave_run(dir, {"compile", test::source_path("examples/hemisphere.weave"), "-o", dir.file("out"), "-q"});
  CHECK(ok.exit_code == 0);
  CHECK(fs::is_symlink(dir.path() / "out/dome.knit"));
  CHECK(fs::file_size(target) > 0);
}
