// Tests of a piece's W-code job information: the weft per row (`@row length_mm` is the row's length on the
// surface, not s_w x stitches) and the machine's stitch height limit in @machine.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>

#include "data_path.hpp"
#include "weave/lang/front_end.hpp"
#include "weave/pipeline/job_info.hpp"
#include "weave/pipeline/shape.hpp"
#include "weave/wcode/make_program.hpp"
#include "weave/wcode/wcode_writer.hpp"
#include "weave/wcode/wcode_reader.hpp"

using namespace weave;

namespace {

struct Compiled {
  pipeline::Shape shape;
  wcode::Program program;
};

// A 20 mm dome: its rows turn all the way up, so many cross the warps at an angle.
constexpr const char* kDome = R"(import "materials"
machine prototype
piece dome {
  surface = hemisphere(radius = 20 mm)
  source  = plane(normal = [1, 0, 0], point = [0, 0, 0])
  stitch  = 2 mm by 1.04 mm
  warp = cotton
  weft = cotton
}
)";

Compiled compile_dome() {
  const lang::Recipe r = lang::analyze_text(test::source_path("examples/weft_dome.weave"), kDome);
  const lang::Piece& p = r.pieces.front();
  diag::Diagnostics warnings;
  Compiled c{pipeline::make_shape(p, r.machine_of(p), "", "", warnings), {}};
  const auto warps = static_cast<std::size_t>(c.shape.weaving.cols());
  const wcode::JobInfo job = pipeline::job_info(r, p, r.machine_of(p), c.shape.weaving,
                                                std::vector<std::string>(warps, "cotton"), c.shape.row_weft_mm,
                                                c.shape.row_turns);
  c.program = wcode::make_program(c.shape.weaving, job);
  return c;
}

/// Per knitting row, the weft's length through its stitches as the stitch mesh lays them, across
/// each four-sided stitch between its two warp sides' midpoints; a turn triangle (three corners,
/// or a quad at the piece's edge whose split apex lies on no warp) binds none of it: its apex warp
/// is held, so the weft turns at its base's warp. Each stitch's warps go in `warps` (a triangle's
/// apex warp in `apexes`). Rows with a stitch it cannot read (a half-row stitch, which has no warp
/// vertices) are left out.
struct SurfaceRows {
  std::map<int, double> length;
  std::map<int, std::vector<int>> warps, apexes;
};

SurfaceRows surface_rows(const compiler::KnittedMesh& m) {
  std::vector<int> warp_of(m.vertices.size(), 0);
  for (const auto& w : m.warps)
    for (int v : w.v) warp_of[static_cast<std::size_t>(v)] = w.warp;
  SurfaceRows out;
  std::map<int, bool> unreadable;
  for (const auto& f : m.faces) {
    auto P = [&](std::size_t k) { return m.vertices[static_cast<std::size_t>(f.v[k])]; };
    auto W = [&](std::size_t k) { return warp_of[static_cast<std::size_t>(f.v[k])]; };
    int on_warps = 0;
    for (std::size_t k = 0; k < f.v.size(); ++k) on_warps += W(k) != 0;
    if (f.v.size() == 4 && on_warps == 4) {
      out.length[f.row] += 0.5 * ((P(0) + P(3)) - (P(1) + P(2))).norm();
      for (std::size_t k = 0; k < 4; ++k) out.warps[f.row].push_back(W(k));
      continue;
    }
    if (on_warps == 0) {
      unreadable[f.row] = true;
      continue;
    }
    // A turn triangle: the base's two corners share a warp, the apex is the other corner (or,
    // at the piece's edge, the two split corners on no warp).
    int base = 0;
    for (std::size_t k = 0; k < f.v.size(); ++k)
      for (std::size_t l = k + 1; l < f.v.size(); ++l)
        if (W(k) != 0 && W(k) == W(l)) base = W(k);
    out.warps[f.row].push_back(base);
    for (std::size_t k = 0; k < f.v.size(); ++k)
      if (W(k) != 0 && W(k) != base) out.apexes[f.row].push_back(W(k));
  }
  for (const auto& [row, bad] : unreadable) out.length.erase(row);
  return out;
}

// Three weaving rows of three warps, the shuttle alternating; row 2 releases warp 3 `n` times.
wcode::WeavingMap three_rows(int n) {
  wcode::WeavingMap w(3, 3);
  for (int i = 1; i <= 3; ++i) {
    w.set_shuttle(i, i % 2);
    w.set_stitches(i, 2);
  }
  if (n > 1) w.set_releases(2, 3, n);
  return w;
}

std::string wcode_of(const wcode::WeavingMap& w) {
  const lang::Recipe r = lang::analyze_text(test::source_path("examples/weft_dome.weave"), kDome);
  const lang::Piece& p = r.pieces.front();
  return wcode::write_wcode(wcode::make_program(w, pipeline::job_info(r, p, r.machine_of(p), w, {})));
}

}  // namespace

TEST_CASE("weft: each row's @row length_mm is its weft's length on the surface within 1 %, between its turns",
          "[pipeline][weft]") {
  const Compiled c = compile_dome();
  REQUIRE(c.shape.stitch_mesh);
  const SurfaceRows surface = surface_rows(*c.shape.stitch_mesh);
  std::map<int, double> laid;  // weaving row -> @row length_mm
  std::map<int, std::pair<int, int>> turns;
  for (const auto& s : c.program.statements)
    if (const auto* d = std::get_if<wcode::Directive>(&s); d && d->name == "row") {
      const int row = std::stoi(d->get("index", ""));
      laid[row] = *d->number("length_mm");
      turns[row] = {static_cast<int>(*d->number("first")), static_cast<int>(*d->number("last"))};
    }
  REQUIRE(static_cast<int>(laid.size()) == c.shape.weaving.rows());
  const int knit_rows = c.shape.weaving.rows() - 1;
  REQUIRE(static_cast<int>(surface.length.size()) >= knit_rows * 9 / 10);
  int longer_than_sw = 0, apexes = 0;
  for (const auto& [row, mm] : surface.length) {
    INFO("knitting row " << row << " (weaving row " << row + 1 << ")");
    const auto [first, last] = turns.at(row + 1);
    CHECK(laid.at(row + 1) == Approx(mm).epsilon(0.01));
    // The stitches it counts lie between the row's turns, its triangles' apexes beyond them.
    for (int j : surface.warps.at(row)) CHECK((j >= first && j <= last));
    if (const auto a = surface.apexes.find(row); a != surface.apexes.end())
      for (int j : a->second) {
        CHECK((j < first || j > last));
        ++apexes;
      }
    if (mm > 1.01 * 2.0 * (last - first)) ++longer_than_sw;
  }
  // Most rows of the dome turn (short rows): the triangles the weft does not cross are many.
  CHECK(apexes >= knit_rows / 2);
  // The set-up shed lays what the first woven row does.
  CHECK(laid.at(1) == laid.at(2));
  // The rows cross the warps at an angle near the turns: s_w x columns would be short there.
  CHECK(longer_than_sw >= knit_rows / 10);
}

TEST_CASE("job_info: a job that repeats C carries the prototype's stitch height limit (review14)",
          "[pipeline][wcode][releases]") {
  // One C a row: the @machine line as always (the prototype's range is not written).
  const std::string once = wcode_of(three_rows(1));
  CHECK(once.find("height_max_mm") == std::string::npos);
  // Three C lines in row 2 (3 x 1.04 mm within the prototype's 4 mm): the limit is written.
  const std::string thrice = wcode_of(three_rows(3));
  CHECK(thrice.find("@machine name=prototype warps=") != std::string::npos);
  CHECK(thrice.find(" height_min_mm=0.5 height_max_mm=4\n") != std::string::npos);
  CHECK(wcode::check_wcode(diag::SourceFile("thrice.wcode", thrice)).ok());
  // So `weave check` refuses a fourth C line there (4 x 1.04 mm = 4.16 mm), as `weave run` on the prototype does.
  std::string four = thrice;
  const std::string row2 = "B000\nC111\nC001\nC001\n";
  const auto at = four.find(row2);
  REQUIRE(at != std::string::npos);
  four.insert(at + row2.size(), "C001\n");
  const auto result = wcode::check_wcode(diag::SourceFile("four.wcode", four));
  CHECK_FALSE(result.ok());
  CHECK(result.diagnostics.str().find("beyond the machine's height_max_mm=4") != std::string::npos);
}
