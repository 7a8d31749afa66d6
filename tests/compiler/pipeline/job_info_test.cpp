// Tests of a piece's W-code job information: the machine's stitch height limit in @machine.
#include <catch2/catch.hpp>

#include <string>

#include "data_path.hpp"
#include "weave/diag/diagnostics.hpp"
#include "weave/lang/front_end.hpp"
#include "weave/pipeline/job_info.hpp"
#include "weave/wcode/make_program.hpp"
#include "weave/wcode/wcode_reader.hpp"
#include "weave/wcode/wcode_writer.hpp"

using namespace weave;

namespace {

constexpr const char* kPrototype = R"(import "materials"
machine prototype
piece dome {
  surface = hemisphere(radius = 20 mm)
  source  = plane(normal = [1, 0, 0], point = [0, 0, 0])
  stitch  = 2 mm by 2 mm
  warp = cotton
  weft = cotton
}
)";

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
  const lang::Recipe r = lang::analyze_text(test::source_path("examples/job_info.weave"), kPrototype);
  const lang::Piece& p = r.pieces.front();
  return wcode::write_wcode(wcode::make_program(w, pipeline::job_info(r, p, r.machine_of(p), w, {})));
}

}  // namespace

TEST_CASE("job_info: a job that repeats C carries the prototype's stitch height limit (review14)",
          "[pipeline][wcode][releases]") {
  // One C a row: the @machine line as always (the prototype's range is not written).
  const std::string once = wcode_of(three_rows(1));
  CHECK(once.find("height_max_mm") == std::string::npos);
  // Two C lines in row 2 (2 x 2 mm within the prototype's 4 mm): the limit is written.
  const std::string twice = wcode_of(three_rows(2));
  CHECK(twice.find("@machine name=prototype warps=") != std::string::npos);
  CHECK(twice.find(" height_min_mm=0.5 height_max_mm=4\n") != std::string::npos);
  CHECK(wcode::check_wcode(diag::SourceFile("twice.wcode", twice)).ok());
  // So `weave check` refuses a third C line there (3 x 2 mm = 6 mm), as `weave run` on the prototype does.
  std::string thrice = twice;
  const std::string row2 = "B000\nC111\nC001\n";
  const auto at = thrice.find(row2);
  REQUIRE(at != std::string::npos);
  thrice.insert(at + row2.size(), "C001\n");
  const auto result = wcode::check_wcode(diag::SourceFile("thrice.wcode", thrice));
  CHECK_FALSE(result.ok());
  CHECK(result.diagnostics.str().find("beyond the machine's height_max_mm=4") != std::string::npos);
}
