// Tests of the W-code's weft per row: `@row length_mm` is the row's length on the surface, not s_w x stitches.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>

#include "data_path.hpp"
#include "weave/lang/front_end.hpp"
#include "weave/pipeline/job_info.hpp"
#include "weave/pipeline/shape.hpp"
#include "weave/wcode/make_program.hpp"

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
                                                std::vector<std::string>(warps, "cotton"), c.shape.row_weft_mm);
  c.program = wcode::make_program(c.shape.weaving, job);
  return c;
}

/// Per knitting row, the weft's length through its stitches as the stitch mesh lays them: across
/// a four-sided stitch between its two warp sides' midpoints, across a turn triangle from its warp
/// side's midpoint to its apex (the corner on the other warp). Rows with a stitch it cannot read
/// (a half-row stitch, which has no warp vertices) are left out.
std::map<int, double> surface_rows(const compiler::KnittedMesh& m) {
  std::vector<int> warp_of(m.vertices.size(), 0);
  for (const auto& w : m.warps)
    for (int v : w.v) warp_of[static_cast<std::size_t>(v)] = w.warp;
  std::map<int, double> len;
  std::map<int, bool> unreadable;
  for (const auto& f : m.faces) {
    auto P = [&](std::size_t k) { return m.vertices[static_cast<std::size_t>(f.v[k])]; };
    if (f.v.size() == 4) {
      len[f.row] += 0.5 * ((P(0) + P(3)) - (P(1) + P(2))).norm();
      continue;
    }
    int apex = -1;
    for (std::size_t k = 0; k < 3; ++k) {
      const int a = warp_of[static_cast<std::size_t>(f.v[(k + 1) % 3])], b = warp_of[static_cast<std::size_t>(f.v[(k + 2) % 3])];
      if (a != 0 && a == b && warp_of[static_cast<std::size_t>(f.v[k])] != 0) apex = static_cast<int>(k);
    }
    if (apex < 0) {
      unreadable[f.row] = true;
      continue;
    }
    const auto k = static_cast<std::size_t>(apex);
    len[f.row] += (0.5 * (P((k + 1) % 3) + P((k + 2) % 3)) - P(k)).norm();
  }
  for (const auto& [row, bad] : unreadable) len.erase(row);
  return len;
}

}  // namespace

TEST_CASE("weft: each row's @row length_mm is its weft's length on the surface within 1 %", "[pipeline][weft]") {
  const Compiled c = compile_dome();
  REQUIRE(c.shape.stitch_mesh);
  const std::map<int, double> surface = surface_rows(*c.shape.stitch_mesh);
  std::map<int, double> laid;  // weaving row -> @row length_mm
  std::map<int, int> stitches;
  for (const auto& s : c.program.statements)
    if (const auto* d = std::get_if<wcode::Directive>(&s); d && d->name == "row") {
      const int row = std::stoi(d->get("index", ""));
      laid[row] = *d->number("length_mm");
      stitches[row] = std::stoi(d->get("stitches", ""));
    }
  REQUIRE(static_cast<int>(laid.size()) == c.shape.weaving.rows());
  const int knit_rows = c.shape.weaving.rows() - 1;
  REQUIRE(static_cast<int>(surface.size()) >= knit_rows * 9 / 10);
  int longer_than_sw = 0;
  for (const auto& [row, mm] : surface) {
    INFO("knitting row " << row << " (weaving row " << row + 1 << ")");
    CHECK(laid.at(row + 1) == Approx(mm).epsilon(0.01));
    if (mm > 1.01 * 2.0 * stitches.at(row + 1)) ++longer_than_sw;
  }
  // The set-up shed lays what the first woven row does.
  CHECK(laid.at(1) == laid.at(2));
  // The rows cross the warps at an angle near the turns: s_w x stitches would be short there.
  CHECK(longer_than_sw >= knit_rows / 10);
}
