// Tests of the pipeline after the isocurves: pass list, timings, dumps, stitch mesh file, user errors.
#include <unistd.h>
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "analytic_warps.hpp"
#include "weave/compiler/surface.hpp"
#include "slurp.hpp"

using namespace weave;
namespace fs = std::filesystem;

namespace {

compiler::SurfaceJob job_in(const fs::path& dir) {
  compiler::SurfaceJob job;
  job.piece = "dome";
  job.stitch_width_mm = 2.0;
  job.stitch_height_mm = 1.0;
  job.debug_dir = dir.string();
  job.surface.where = {"dome.weave", 4, 3};
  return job;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("weave_test_passes_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

using weave::test::slurp;

}  // namespace

TEST_CASE("pipeline: passes run in order and are timed", "[passes][pipeline]") {
  auto job = job_in("");
  job.debug_dir.clear();
  const auto r = compiler::compile_warps(job, test::cap_warps(20.0, test::kPi / 2, 2.0), {{"isocurves", 1.5}});
  std::vector<std::string> names;
  for (const auto& t : r.timings) {
    names.push_back(t.pass);
    CHECK(t.ms >= 0);
  }
  CHECK(names == std::vector<std::string>{"isocurves", "samples", "strips", "knitmap", "weaving", "lengths", "stitches"});
  CHECK(r.stats.at("warps") == static_cast<double>(r.warps.size()));
  CHECK(r.stats.at("columns") == r.map.cols());
}

TEST_CASE("pipeline: the stitch mesh PLY is written with a debug folder, one face per stitch", "[passes][pipeline]") {
  const auto dir = fresh_dir("ply");
  const auto r = compiler::compile_warps(job_in(dir), test::cap_warps(20.0, test::kPi / 2, 2.0));
  const auto ply = dir / "dome.stitches.ply";
  REQUIRE(fs::exists(ply));
  std::ifstream in(ply);
  std::string line;
  long nv = -1, nf = -1;
  while (std::getline(in, line) && line != "end_header") {
    if (line.rfind("element vertex ", 0) == 0) nv = std::stol(line.substr(15));
    if (line.rfind("element face ", 0) == 0) nf = std::stol(line.substr(13));
  }
  long stitches = 0;
  for (int i = 1; i <= r.map.rows(); ++i)
    for (int j = 1; j <= r.map.cols(); ++j) stitches += wcode::is_stitch(r.map.at(i, j));
  CHECK(nf == stitches);
  long lines = 0, quads = 0, tris = 0;
  while (std::getline(in, line)) {
    ++lines;
    if (lines > nv) (line[0] == '4' ? quads : tris) += 1;
  }
  CHECK(lines == nv + nf);
  CHECK(quads > tris);
  CHECK(tris > 0);
}

TEST_CASE("pipeline: --dump-after writes the named pass's result", "[passes][pipeline]") {
  const auto dir = fresh_dir("dump");
  const auto ws = test::cap_warps(15.0, test::kPi / 2, 2.0);
  for (const auto& [pass, file] : std::vector<std::pair<std::string, std::string>>{
           {"samples", "dome.samples.obj"}, {"strips", "dome.strips.ply"}, {"knitmap", "dome.knit"},
           {"weaving", "dome.weaving.png"}, {"lengths", "dome.lengths.csv"}}) {
    auto job = job_in(dir);
    job.dump_after = pass;
    const auto r = compiler::compile_warps(job, ws);
    INFO(pass);
    REQUIRE(fs::exists(dir / file));
    const std::string text = slurp(dir / file);
    if (pass == "knitmap") {
      // top row first, the map's characters
      std::istringstream s(text);
      std::string first, row;
      std::getline(s, first);
      CHECK(first[0] == ';');
      std::getline(s, row);
      CHECK(static_cast<int>(row.size()) == r.map.cols());
      for (int j = 1; j <= r.map.cols(); ++j) CHECK(row[static_cast<std::size_t>(j) - 1] == static_cast<char>(r.map.at(r.map.rows(), j)));
    }
    if (pass == "weaving") CHECK(text.rfind("\x89PNG", 0) == 0);
    if (pass == "lengths") CHECK(text.rfind("warp,distance_mm,length_mm,mapped_length_mm,stitches\n", 0) == 0);
  }
}

TEST_CASE("pipeline: an unknown dump pass is a user error listing the passes", "[passes][pipeline]") {
  auto job = job_in(fresh_dir("unknown"));
  job.dump_after = "stiches";
  CHECK_THROWS_WITH(compiler::compile_warps(job, test::cap_warps(15.0, test::kPi / 2, 2.0)),
                    Catch::Contains("samples, strips, knitmap, weaving, lengths, stitches"));
}

TEST_CASE("pipeline: a piece narrower than two warps is refused", "[passes][pipeline]") {
  auto job = job_in("");
  job.debug_dir.clear();
  CHECK_THROWS_AS(compiler::compile_warps(job, test::cap_warps(0.5, test::kPi / 2, 2.0)), diag::UserError);
}
