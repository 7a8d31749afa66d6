// End-to-end tests of issue 25's inputs and output paths: endless devices refused by type, bad paths located, outputs never replacing a device or creating folders where a link points.
#include <catch2/catch.hpp>

#include <array>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <sstream>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/core.h>

#include "data_path.hpp"
#include "process.hpp"
#include "temp_dir.hpp"
#include "weave/diag/atomic_file.hpp"
#include "weave/diag/read_input.hpp"
#include "weave/lang/front_end.hpp"
#include "weave/compiler/surface.hpp"
#include "weave/pipeline/compile.hpp"
#include "weave/pipeline/fit_to_machine.hpp"
#include "weave/pipeline/shape.hpp"

using namespace weave;
using weave::test::TempDir;
using weave::test::run_weave;
namespace fs = std::filesystem;

namespace {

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
      {{"compile", "/dev/zero", "-o", dir.file("c"), "--no-predict"}, "cannot read recipe"},
  };
  for (const auto& [args, what] : cases) {
    INFO(args[0] << " " << args.back());
    const auto r = run_weave(dir, args);
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.err, Catch::Contains("/dev/zero: error: " + what + ": it is a device, not a file"));
  }
  // A chart named in a recipe: the reason, at the recipe's line.
  diag::write_file_atomic(dir.file("z.weave"), "machine m {\n  warps = 40\n}\npiece p {\n  machine = m\n  knitmap = \"/dev/zero\"\n"
                                               "  stitch = 2 mm by 1 mm\n  warp = cotton\n  weft = cotton\n}\n");
  const auto r = run_weave(dir, {"compile", dir.file("z.weave"), "-o", dir.file("zo"), "--no-predict"});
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
    const auto r = run_weave(dir, {"compile", dir.file("i.weave"), "-o", dir.file("io"), "--no-predict"});
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.err, Catch::Contains("i.weave:1:8: error:"));
    CHECK(r.err.find("internal error") == std::string::npos);
  }
  diag::write_file_atomic(dir.file("m.weave"), "piece p {\n  surface = mesh(path = \"" + long_name + ".obj\")\n}\n");
  auto r = run_weave(dir, {"compile", dir.file("m.weave"), "-o", dir.file("mo"), "--no-predict"});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("m.weave:2:"));
  CHECK(r.err.find("internal error") == std::string::npos);
  diag::write_file_atomic(dir.file("c.weave"), "piece p {\n  knitmap = \"" + long_name + ".knit\"\n}\n");
  r = run_weave(dir, {"compile", dir.file("c.weave"), "-o", dir.file("co"), "--no-predict"});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("c.weave:2:"));
  CHECK(r.err.find("internal error") == std::string::npos);
  r = run_weave(dir, {"compile", dir.file(long_name + ".weave"), "-o", dir.file("lo"), "--no-predict"});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("cannot read recipe: the name is too long"));
  r = run_weave(dir, {"run", small_job(dir), "-q", "-y", "--report", dir.file(long_name + ".json")});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("cannot write file"));
  CHECK(r.err.find("internal error") == std::string::npos);
}

TEST_CASE("outputs: the GPIO trace never replaces a device and a folder is refused before the job", "[outputs][cli]") {
  TempDir dir("trace");
  const std::string job = small_job(dir);
  REQUIRE(is_device("/dev/full"));
  auto r = run_weave(dir, {"run", job, "--backend", "gpio", "--device", "virtual:/dev/full", "--yes", "-q", "--report",
                           dir.file("r.json")});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("/dev/full: error: cannot write file: No space left on device"));
  CHECK(is_device("/dev/full"));
  CHECK(r.err.find("could not finish") == std::string::npos);
  fs::create_directories(dir.path() / "D");
  r = run_weave(dir, {"run", job, "--backend", "gpio", "--device", "virtual:" + dir.file("D"), "--yes", "-q", "--report",
                      dir.file("r2.json")});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("D: error: cannot write file: it is a folder, not a file"));
  CHECK_FALSE(fs::exists(dir.file("r2.json")));  // refused before the job: no run to report
  CHECK(fs::is_empty(dir.path() / "D"));
  // A link is followed (the link kept), a FIFO written through.
  fs::create_symlink("real.vcd", dir.path() / "link.vcd");
  r = run_weave(dir, {"run", job, "--backend", "gpio", "--device", "virtual:" + dir.file("link.vcd"), "--yes", "-q"});
  CHECK(r.exit_code == 0);
  CHECK(fs::is_symlink(dir.path() / "link.vcd"));
  CHECK(fs::file_size(dir.path() / "real.vcd") > 100);
  // A dangling link into a missing folder: refused, the folder not made.
  fs::create_symlink(dir.file("nonexist/x.vcd"), dir.path() / "dangling.vcd");
  r = run_weave(dir, {"run", job, "--backend", "gpio", "--device", "virtual:" + dir.file("dangling.vcd"), "--yes", "-q"});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("weave creates no folder where a link points"));
  CHECK_FALSE(fs::exists(dir.path() / "nonexist"));
}

TEST_CASE("outputs: a dangling link in the output folder creates no folder at its target", "[outputs][cli]") {
  TempDir dir("dangling");
  fs::create_directories(dir.path() / "out");
  const std::string target = dir.file("nonexist/x");
  fs::create_symlink(target, dir.path() / "out/dome.knit");
  const auto r = run_weave(dir, {"compile", test::source_path("examples/hemisphere.weave"), "-o", dir.file("out"), "-q", "--no-predict"});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("out/dome.knit: error: cannot write file: it is a symbolic link to " + target));
  CHECK_FALSE(fs::exists(dir.path() / "nonexist"));
  CHECK_FALSE(fs::exists(dir.file("out/dome.wcode")));  // refused before the job: nothing written
  // With the folder there, the link is followed and kept.
  fs::create_directories(dir.path() / "nonexist");
  const auto ok = run_weave(dir, {"compile", test::source_path("examples/hemisphere.weave"), "-o", dir.file("out"), "-q", "--no-predict"});
  CHECK(ok.exit_code == 0);
  CHECK(fs::is_symlink(dir.path() / "out/dome.knit"));
  CHECK(fs::file_size(target) > 0);
}

namespace {

/// A recipe for one mesh piece, the mesh beside it.
std::string mesh_recipe(const TempDir& dir, const std::string& name, const std::string& mesh_args,
                        const std::string& extra = "") {
  const std::string path = dir.file(name + ".weave");
  diag::write_file_atomic(path, "import \"materials\"\npiece " + name + " {\n  surface = mesh(" + mesh_args +
                                    ")\n  source = plane(normal = [1, 0, 0], point = [0, 0, 0] mm)\n"
                                    "  stitch = 2 mm by 1 mm\n" + extra + "  warp = cotton\n  weft = cotton\n}\n");
  return path;
}

/// The 60 x 60 mm plate of tests/data/geom (441 vertices, 800 faces), `keep` choosing faces by
/// their centre, then `tail` appended.
std::string plate_obj(const TempDir& dir, const std::string& name, const std::function<bool(double, double)>& keep,
                      const std::string& tail = "") {
  std::istringstream in(diag::read_input(test::data_path("geom/plate60.obj"), diag::InputKind::mesh));
  std::vector<std::array<double, 2>> v;
  std::string out, line;
  while (std::getline(in, line)) {
    if (line.rfind("v ", 0) == 0) {
      double x = 0, y = 0;
      std::sscanf(line.c_str(), "v %lf %lf", &x, &y);
      v.push_back({x, y});
      out += line + "\n";
    } else if (line.rfind("f ", 0) == 0) {
      int a = 0, b = 0, c = 0;
      std::sscanf(line.c_str(), "f %d %d %d", &a, &b, &c);
      const double cx = (v[a - 1][0] + v[b - 1][0] + v[c - 1][0]) / 3, cy = (v[a - 1][1] + v[b - 1][1] + v[c - 1][1]) / 3;
      if (keep(cx, cy)) out += line + "\n";
    }
  }
  diag::write_file_atomic(dir.file(name), out + tail);
  return name;
}

}  // namespace

TEST_CASE("inputs: a mesh with unused vertices is repaired with one note, not an internal error", "[inputs][mesh]") {
  TempDir dir("unused");
  const auto all = [](double, double) { return true; };
  for (const char* stray : {"v 500 0 0\n", "v 1e5 0 0\n", "v 1e300 0 0\n"}) {
    INFO(stray);
    const std::string recipe = mesh_recipe(dir, "p", "path = \"" + plate_obj(dir, "p.obj", all, stray) + "\"");
    const auto r = run_weave(dir, {"compile", recipe, "-o", dir.file("out"), "--no-predict"});
    INFO(r.err);
    CHECK(r.exit_code == 0);
    CHECK_THAT(r.err, Catch::Contains("p.weave:3:13: note: mesh `" + dir.file("p.obj") +
                                      "` repaired as it was read: dropped 1 unused vertex"));
    CHECK_THAT(r.err, Catch::Contains("is 60 x 60 x 0 mm at `units = mm`"));
    CHECK_THAT(r.out, Catch::Contains("29 warps x 61 rows"));  // the stray vertex changes nothing
  }
}

TEST_CASE("inputs: a plate with a hole made by deleting faces compiles with the dart the compiler suggests", "[inputs][mesh]") {
  TempDir dir("hole");
  // Faces deleted over [3, 12] x [0, 9] mm: an inner boundary, and four vertices left unused.
  const std::string obj = plate_obj(dir, "hole.obj", [](double x, double y) { return !(x > 3 && x < 12 && y > 0 && y < 9); });
  auto r = run_weave(dir, {"compile", mesh_recipe(dir, "hole", "path = \"" + obj + "\""), "-o", dir.file("o1"), "--no-predict"});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("it has 2 boundary loops") && Catch::Contains("dart from"));
  for (const char* dart : {"  dart from [12, 3, 0] to [30, 3, 0] mm\n", "  dart from [3, 3, 0] to [-30, 3, 0] mm\n"}) {
    INFO(dart);
    r = run_weave(dir, {"compile", mesh_recipe(dir, "hole", "path = \"" + obj + "\"", dart), "-o", dir.file("o2"), "--no-predict"});
    INFO(r.err);
    CHECK(r.exit_code == 0);
    CHECK_THAT(r.err, Catch::Contains("dropped 4 unused vertices"));
  }
}

TEST_CASE("inputs: a mesh modelled in cm is reported with its size and `units = cm` suggested", "[inputs][mesh]") {
  TempDir dir("units");
  // The plate at a tenth of its size: a 6 x 6 mm piece, 3 warps across at 2 mm.
  std::string small;
  std::istringstream in(diag::read_input(test::data_path("geom/plate60.obj"), diag::InputKind::mesh));
  for (std::string line; std::getline(in, line);) {
    double x = 0, y = 0, z = 0;
    if (std::sscanf(line.c_str(), "v %lf %lf %lf", &x, &y, &z) == 3) line = fmt::format("v {} {} {}", x / 10, y / 10, z / 10);
    small += line + "\n";
  }
  diag::write_file_atomic(dir.file("cm.obj"), small);
  auto r = run_weave(dir, {"compile", mesh_recipe(dir, "cm", "path = \"cm.obj\""), "-o", dir.file("o"), "-q", "--no-predict"});
  CHECK_THAT(r.err, Catch::Contains("warning: mesh `" + dir.file("cm.obj") + "` is 6 x 6 x 0 mm at `units = mm`: about 3 "
                                    "warps across, small for machine `prototype` (100 warps at 2 mm); if it was "
                                    "modelled in cm, write `units = cm` (60 x 60 x 0 mm)"));
  // Written so, it is the 60 mm plate.
  r = run_weave(dir, {"compile", mesh_recipe(dir, "cm", "path = \"cm.obj\", units = cm"), "-o", dir.file("o"), "--no-predict"});
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.err, Catch::Contains("is 60 x 60 x 0 mm at `units = cm`"));
  CHECK(r.err.find("warning: mesh") == std::string::npos);
  CHECK_THAT(r.out, Catch::Contains("29 warps x 61 rows"));
  // A mesh in metres read as cm is too large: `units = m` is not what helps, mm is.
  r = run_weave(dir, {"compile", mesh_recipe(dir, "m", "path = \"" + plate_obj(dir, "p.obj", [](double, double) { return true; }) +
                                                          "\", units = m"),
                      "-o", dir.file("o"), "--no-predict"});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("is 60000 x 60000 x 0 mm at `units = m`: larger than machine `prototype` weaves") &&
                        Catch::Contains("if it was modelled in mm, write `units = mm` (60 x 60 x 0 mm)"));
}

namespace {

/// A hemisphere piece on a machine of 10,000 fine warps (the example of a job too big).
std::string fine_recipe(const TempDir& dir, const std::string& radius, const std::string& stitch) {
  const std::string path = dir.file("fine.weave");
  diag::write_file_atomic(path, "import \"materials\"\nmachine fine : prototype {\n  warps = 10000\n  reed_pitch = " +
                                    stitch.substr(0, stitch.find(' ')) + " mm\n  stitch_height_min = 0.01 mm\n"
                                    "  max_rows = 100000\n}\npiece big {\n  machine = fine\n  surface = hemisphere(radius = " +
                                    radius + " mm)\n  source = plane(normal = [1, 0, 0], point = [0, 0, 0])\n  stitch = " +
                                    stitch + "\n  warp = cotton\n  weft = cotton\n}\n");
  return path;
}

}  // namespace

TEST_CASE("inputs: a job too big for memory is refused before the geometry, with the estimate", "[inputs][size]") {
  TempDir dir("huge");
  const std::string recipe = fine_recipe(dir, "100", "0.05 mm by 0.01 mm");
  auto r = run_weave(dir, {"compile", recipe, "-o", dir.file("o"), "--no-predict"});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("fine.weave:12:23: error: this piece is too large to compile in memory: at 0.05 mm "
                                    "by 0.01 mm its 62800 mm2 make about 4188 warps x 29991 rows (125599423 stitches) "
                                    "and a geodesic field on 58011888 triangles, about 53198 MB") &&
                        Catch::Contains("use a larger stitch"));
  CHECK_FALSE(fs::exists(dir.file("o")));
  // --json still prints its result object.
  r = run_weave(dir, {"compile", recipe, "-o", dir.file("o"), "--json", "--no-predict"});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.out, Catch::Contains("\"ok\": false") && Catch::Contains("too large to compile in memory"));
}

TEST_CASE("outputs: the page of a large piece thins its 3D mesh and stays a few MB", "[outputs][size]") {
  TempDir dir("page");
  // 124 000 field triangles, a 288 x 578 knitting map: about 110 000 stitch faces.
  const auto r = run_weave(dir, {"compile", fine_recipe(dir, "46", "0.5 mm by 0.25 mm"), "-o", dir.file("o"), "-q", "--no-predict"});
  REQUIRE(r.exit_code == 0);
  const std::string page = diag::read_input(dir.file("o/big.html"), diag::InputKind::report);
  CHECK(page.size() < 5u << 20);  // 43 MB before it was thinned
  CHECK_THAT(page, Catch::Contains("A large piece: the stitches of one pick in 3 and one warp in 3 drawn."));
}

TEST_CASE("inputs: a polyline source from corner to corner of a plate compiles", "[inputs][geometry]") {
  // Its level d = 2 mm passes exactly through mesh vertices (d = 2.0000000000000004): the
  // isocurve enters and leaves a face at one vertex, which broke the orientation check (exit 3).
  TempDir dir("corner");
  const std::string recipe = dir.file("c.weave");
  diag::write_file_atomic(recipe, "import \"materials\"\npiece p {\n  surface = plate(width = 80 mm, height = 60 mm)\n"
                                  "  source = polyline(points = [[-40, -30, 0], [40, 30, 0]])\n"
                                  "  stitch = 2 mm by 1 mm\n  warp = cotton\n  weft = cotton\n}\n");
  auto r = run_weave(dir, {"compile", recipe, "-o", dir.file("o"), "-q", "--no-predict"});
  INFO(r.err);
  CHECK(r.exit_code == 0);
  r = run_weave(dir, {"compile", recipe, "-o", dir.file("o"), "--json", "--no-predict"});
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("\"ok\": true"));
  // The same from the corner to the centre is a user error (folded levels), with the fix.
  diag::write_file_atomic(recipe, "import \"materials\"\npiece p {\n  surface = plate(width = 80 mm, height = 60 mm)\n"
                                  "  source = polyline(points = [[-40, -30, 0], [0, 0, 0]])\n"
                                  "  stitch = 2 mm by 1 mm\n  warp = cotton\n  weft = cotton\n}\n");
  r = run_weave(dir, {"compile", recipe, "-o", dir.file("o2"), "--json", "--no-predict"});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("c.weave:3:13: error:") && Catch::Contains("cut a dart there"));
  CHECK_THAT(r.out, Catch::Contains("\"ok\": false"));
}

TEST_CASE("outputs: debug dumps go through the atomic writer, so a failed write leaves the old file", "[outputs][debug]") {
  TempDir dir("debug");
  fs::create_directories(dir.path() / "dbg");
  const std::string field = dir.file("dbg/dome.field.ply");
  diag::write_file_atomic(field, "OLD\n");
  const lang::Recipe recipe = lang::load_recipe(test::source_path("examples/hemisphere.weave"));
  pipeline::CompileOptions options;
  options.output_dir = dir.file("out");
  options.debug_dir = dir.file("dbg");
  options.piece = "dome";
  diag::testing::write_fault = [](const std::string& path) {
    return path.size() > 15 && path.substr(path.size() - 15) == "/dome.field.ply" ? ENOSPC : 0;
  };
  std::string err;
  try {
    pipeline::compile(recipe, options);
  } catch (const diag::UserError& e) {
    err = e.diagnostics().str();
  }
  diag::testing::write_fault = nullptr;
  CHECK_THAT(err, Catch::Contains(field + ": error: cannot write file: No space left on device"));
  CHECK(diag::read_input(field, diag::InputKind::mesh) == "OLD\n");
  // Without the fault every dump is written, the link to it followed.
  fs::remove(field);
  fs::create_directories(dir.path() / "elsewhere");
  fs::create_symlink(dir.file("elsewhere/f.ply"), field);
  pipeline::compile(recipe, options);
  CHECK(fs::is_symlink(field));
  CHECK(fs::file_size(dir.file("elsewhere/f.ply")) > 1000);
  CHECK(fs::file_size(dir.file("dbg/dome.isocurves.obj")) > 1000);
  CHECK(fs::file_size(dir.file("dbg/dome.stitches.ply")) > 1000);
}

TEST_CASE("inputs: source = auto says when no direction fits the machine, and prefers an axis when it gives the same job", "[inputs][auto]") {
  TempDir dir("auto");
  const auto plate = [&](const std::string& size) {
    const std::string path = dir.file("a.weave");
    diag::write_file_atomic(path, "import \"materials\"\npiece p {\n  surface = plate(" + size +
                                      ")\n  source = auto\n  stitch = 2 mm by 1 mm\n  warp = cotton\n  weft = cotton\n}\n");
    return path;
  };
  auto r = run_weave(dir, {"compile", plate("width = 300 mm, height = 300 mm"), "-o", dir.file("o"), "--no-predict"});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("a.weave:4:12: error: source = auto: no candidate source makes a weavable piece "
                                    "(every candidate needs at least 151 warps across, in every direction, and the "
                                    "machine has 100: make the surface smaller or use a machine with more warps)"));
  CHECK(r.err.find("darts = auto") == std::string::npos);  // darts would not help
  r = run_weave(dir, {"compile", plate("width = 300 mm, height = 150 mm"), "-o", dir.file("o"), "--no-predict"});
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.err, Catch::Contains("source = auto chose plane(normal = [0, 1, 0], point = [0, 0, 0] mm)") &&
                        Catch::Contains("75 warps"));
}

namespace {

/// Runs `weave args` with `stdin_text`; a run still going after `hang_s` is killed and reported
/// as exit_code = -SIGKILL (a guard against hangs, far above any of these commands' time).
test::ProcessResult weave_run_guarded(const TempDir& dir, std::vector<std::string> args, const std::string& stdin_text,
                                      int hang_s = 600) {
  args.insert(args.begin(), test::weave_exe());
  std::string in_path;
  if (!stdin_text.empty()) {
    in_path = dir.file("stdin.txt");
    diag::write_file_atomic(in_path, stdin_text);
  }
  const pid_t pid = test::spawn(args, dir.file("out.txt"), dir.file("err.txt"), in_path);
  for (int waited_ms = 0; !test::has_exited(pid) && waited_ms < hang_s * 1000; waited_ms += 20)
    ::usleep(20'000);
  if (!test::has_exited(pid)) ::kill(pid, SIGKILL);
  test::ProcessResult r;
  r.exit_code = test::wait_exit(pid);
  diag::read_file_if_exists(dir.file("out.txt"), r.out);
  diag::read_file_if_exists(dir.file("err.txt"), r.err);
  return r;
}

std::string piece_recipe(const TempDir& dir, const std::string& name, const std::string& body) {
  diag::write_file_atomic(dir.file(name), "import \"materials\"\npiece p {\n" + body + "  warp = cotton\n  weft = cotton\n}\n");
  return dir.file(name);
}

}  // namespace

TEST_CASE("inputs: every example command of issue 25 ends with exit 0, 1 or 2, never 3, a signal or a hang",
          "[inputs][cli][issue25]") {
  TempDir dir("issue25");
  const bool nonexist_before = fs::exists("/nonexist");
  REQUIRE(is_device("/dev/full"));
  const std::string S = small_job(dir);
  // J: the hemisphere example's 71-warp dome, compiled.
  REQUIRE(run_weave(dir, {"compile", test::source_path("examples/hemisphere.weave"), "-o", dir.file("ok"), "-q", "--no-predict"}).exit_code == 0);
  const std::string J = dir.file("ok/dome.wcode");
  fs::create_directories(dir.path() / "D");
  fs::create_directories(dir.path() / "out");
  fs::create_symlink("/nonexist/x", dir.path() / "out/dome.knit");  // the issue's own dangling link
  const auto all = [](double, double) { return true; };
  // A state file with its clock tampered with.
  REQUIRE(run_weave(dir, {"run", S, "-q", "-y", "--state", dir.file("s1.json")}).exit_code == 0);
  std::string state = diag::read_input(dir.file("s1.json"), diag::InputKind::state);
  const auto clock = state.find("\"clock_s\":");
  REQUIRE(clock != std::string::npos);
  state.replace(clock, state.find_first_of(",}", clock) - clock, "\"clock_s\": -1e6");
  diag::write_file_atomic(dir.file("tampered.json"), state);
  diag::write_file_atomic(dir.file("lower.wcode"), "@machine warps=4\nA\nb0101\nC1111\nD0\nE\n");
  diag::write_file_atomic(dir.file("timing.wcode"), "@timing shuttle_ms=99999999999999\nA\nB01\nC11\nD0\nE\n");
  diag::write_file_atomic(dir.file("bad.wcode"), "A\nB01\nQ\n");
  diag::write_file_atomic(dir.file("import.weave"), "import \"" + std::string(400, 'a') + "\"\n");
  diag::write_file_atomic(dir.file("zero.weave"), "machine m {\n  warps = 40\n}\npiece p {\n  machine = m\n  knitmap = "
                                                  "\"/dev/zero\"\n  stitch = 2 mm by 1 mm\n  warp = cotton\n  weft = cotton\n}\n");
  const std::string plate = "  surface = plate(width = 80 mm, height = 60 mm)\n";
  struct Example {
    std::string what;
    std::vector<std::string> args;
    std::string stdin_text;
  };
  const std::vector<Example> examples{
      {"1 trace on /dev/full", {"run", S, "--backend", "gpio", "--device", "virtual:/dev/full", "--yes", "-q"}, ""},
      {"1 trace on a folder", {"run", S, "--backend", "gpio", "--device", "virtual:" + dir.file("D"), "--yes", "-q"}, ""},
      {"2 dangling link", {"compile", test::source_path("examples/hemisphere.weave"), "-o", dir.file("out"), "-q", "--no-predict"}, ""},
      {"3 v 500", {"compile", mesh_recipe(dir, "u1", "path = \"" + plate_obj(dir, "u1.obj", all, "v 500 0 0\n") + "\""), "-o", dir.file("o3a"), "-q", "--no-predict"}, ""},
      {"3 v 1e5", {"compile", mesh_recipe(dir, "u2", "path = \"" + plate_obj(dir, "u2.obj", all, "v 1e5 0 0\n") + "\""), "-o", dir.file("o3b"), "-q", "--no-predict"}, ""},
      {"3 v 1e300", {"compile", mesh_recipe(dir, "u3", "path = \"" + plate_obj(dir, "u3.obj", all, "v 1e300 0 0\n") + "\""), "-o", dir.file("o3c"), "-q", "--no-predict"}, ""},
      {"3 hole with the suggested dart",
       {"compile", mesh_recipe(dir, "hole", "path = \"" + plate_obj(dir, "hole.obj", [](double x, double y) { return !(x > 3 && x < 12 && y > 0 && y < 9); }) + "\"",
                               "  dart from [12, 3, 0] to [30, 3, 0] mm\n"),
        "-o", dir.file("o3d"), "-q", "--no-predict"}, ""},
      {"4 polyline corner to corner", {"compile", piece_recipe(dir, "c.weave", plate + "  source = polyline(points = [[-40, -30, 0], [40, 30, 0]])\n  stitch = 2 mm by 1 mm\n"), "-o", dir.file("o4"), "--json", "--no-predict"}, ""},
      {"5 a 10000-warp job", {"compile", fine_recipe(dir, "100", "0.05 mm by 0.01 mm"), "-o", dir.file("o5"), "-q", "--no-predict"}, ""},
      {"6 run --state /dev/zero", {"run", S, "-q", "-y", "--state", "/dev/zero"}, ""},
      {"6 run --profile /dev/zero", {"run", S, "-q", "-y", "--profile", "/dev/zero"}, ""},
      {"6 run --pins /dev/zero", {"run", S, "-q", "-y", "--backend", "gpio", "--device", "virtual:" + dir.file("t.vcd"), "--pins", "/dev/zero"}, ""},
      {"6 check /dev/zero", {"check", "/dev/zero"}, ""},
      {"6 export /dev/zero", {"export", "/dev/zero", "--wif", dir.file("x.wif")}, ""},
      {"6 knit2wcode /dev/zero", {"knit2wcode", "/dev/zero", "-o", dir.file("k.wcode")}, ""},
      {"6 compile /dev/zero", {"compile", "/dev/zero", "-o", dir.file("o6"), "--no-predict"}, ""},
      {"6 knitmap = /dev/zero", {"compile", dir.file("zero.weave"), "-o", dir.file("o6b"), "--no-predict"}, ""},
      {"10 tampered clock", {"run", S, "-q", "-y", "--state", dir.file("tampered.json"), "--resume"}, ""},
      {"11 a wide job on the rig", {"run", J, "--backend", "gpio", "--device", "virtual:" + dir.file("t.vcd"), "-y", "-q"}, ""},
      {"12 auto on 300 x 300", {"compile", piece_recipe(dir, "a1.weave", "  surface = plate(width = 300 mm, height = 300 mm)\n  source = auto\n  stitch = 2 mm by 1 mm\n"), "-o", dir.file("o12a"), "-q", "--no-predict"}, ""},
      {"12 auto on 300 x 150", {"compile", piece_recipe(dir, "a2.weave", "  surface = plate(width = 300 mm, height = 150 mm)\n  source = auto\n  stitch = 2 mm by 1 mm\n"), "-o", dir.file("o12b"), "-q", "--no-predict"}, ""},
      {"13 --speed on mcu", {"run", S, "--backend", "mcu", "--device", dir.file("no.sock"), "--speed", "2", "-y"}, ""},
      {"13 --state on mcu", {"run", S, "--backend", "mcu", "--device", dir.file("no.sock"), "--state", dir.file("m.json"), "-y"}, ""},
      {"13 --device on sim", {"run", S, "--backend", "sim", "--device", "x", "-y", "-q"}, ""},
      {"13 --backend foo", {"run", S, "--backend", "foo"}, ""},
      {"14 lower-case b", {"check", dir.file("lower.wcode")}, ""},
      {"14 2 mm x 1.04 mm", {"compile", piece_recipe(dir, "x.weave", "  surface = hemisphere(radius = 30 mm)\n  stitch = 2 mm x 1.04 mm\n"), "-o", dir.file("o14a"), "--no-predict"}, ""},
      {"14 colour", {"compile", piece_recipe(dir, "col.weave", "  surface = hemisphere(radius = 30 mm)\n  colour = red\n"), "-o", dir.file("o14b"), "--no-predict"}, ""},
      {"14 STEP in the REPL", {"repl", S}, "STEP\nquit\n"},
      {"14 export of bad W-code", {"export", dir.file("bad.wcode"), "--wif", dir.file("bad.wif")}, ""},
      {"14 shuttle_ms=99999999999999", {"check", dir.file("timing.wcode")}, ""},
      {"15 a mesh in cm", {"compile", mesh_recipe(dir, "cm", "path = \"" + plate_obj(dir, "cm.obj", all) + "\", units = m"), "-o", dir.file("o15"), "-q", "--no-predict"}, ""},
      {"16 compile --help", {"compile", "--help"}, ""},
      {"23 a 400-character import", {"compile", dir.file("import.weave"), "-o", dir.file("o23"), "--no-predict"}, ""},
  };
  for (const Example& e : examples) {
    INFO(e.what);
    const auto r = weave_run_guarded(dir, e.args, e.stdin_text);
    INFO(r.err);
    CHECK(r.exit_code >= 0);  // no signal (and no hang: that would be SIGKILL)
    CHECK(r.exit_code <= 2);  // 3 is an internal error
    CHECK(r.err.find("internal error") == std::string::npos);
  }
  CHECK(is_device("/dev/full"));
  CHECK(fs::is_empty(dir.path() / "D"));
  if (!nonexist_before) {
    CHECK_FALSE(fs::exists("/nonexist"));
  }
}

TEST_CASE("inputs: the biggest job the default machine allows compiles in under 2 GB, near its estimate",
          "[inputs][size]") {
  // Machine `prototype` (stdlib/machines.weave): 100 warps at 2 mm, at most 4000 rows, at least
  // 0.5 mm a row. A 198 x 1990 mm plate across the warps is 99 warps x 3981 rows: the widest and
  // longest piece it weaves (200 mm gives 101 warps, 1999.5 mm 4017 rows).
  TempDir dir("biggest");
  const std::string path = piece_recipe(dir, "big.weave", "  surface = plate(width = 198 mm, height = 1990 mm)\n"
                                                          "  source = plane(normal = [1, 0, 0], point = [0, 0, 0])\n"
                                                          "  stitch = 2 mm by 0.5 mm\n");
  // The estimate the size guard judges, taken where the guard runs (before the geometry).
  const lang::Recipe recipe = lang::load_recipe(path);
  REQUIRE(recipe.pieces.size() == 1);
  const lang::Piece& piece = recipe.pieces.front();
  geom::SurfaceJob job = pipeline::surface_job(piece);
  struct Measured {};
  pipeline::JobEstimate estimate;
  job.before_geometry = [&](const geom::SurfaceMeasure& m, std::vector<diag::Diagnostic>&) {
    estimate = pipeline::estimate_job(piece, m);
    throw Measured{};
  };
  CHECK_THROWS_AS(compiler::compile_surface(job), Measured);
  CHECK(estimate.bytes < 2e9);
  // The compile itself, its peak resident memory from the kernel (not a time: any speed). The
  // estimate is the geometry's: without the prediction (1.56 GB with it, docs/predict.md).
  const pid_t pid = test::spawn({test::weave_exe(), "compile", path, "-o", dir.file("o"), "--no-predict"},
                                dir.file("out.txt"), dir.file("err.txt"));
  int status = 0;
  struct rusage usage {};
  REQUIRE(::wait4(pid, &status, 0, &usage) == pid);
  std::string out, err;
  diag::read_file_if_exists(dir.file("out.txt"), out);
  diag::read_file_if_exists(dir.file("err.txt"), err);
  INFO(err);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  CHECK_THAT(out, Catch::Contains("99 warps x 3981 rows"));
  const double peak = static_cast<double>(usage.ru_maxrss) * 1024;
  INFO("peak RSS " << peak / 1e6 << " MB, estimate " << estimate.bytes / 1e6 << " MB");
  CHECK(peak < 2e9);
#if !defined(__SANITIZE_ADDRESS__)
  // The estimate stays above the measure (it is what refuses a job), and not by more than 4x.
  // (Under AddressSanitizer the shadow memory and redzones inflate the measure: only the 2 GB holds.)
  CHECK(estimate.bytes >= peak);
  CHECK(estimate.bytes <= 4 * peak);
#endif
}
