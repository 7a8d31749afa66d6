// Tests of the compile's predict stage: a fabric too large is a warning at the piece, bad input thrown, an internal error returned for exit 3.
#include <catch2/catch.hpp>

#include <exception>
#include <memory>
#include <new>
#include <stdexcept>

#include <fmt/format.h>

#include "data_path.hpp"
#include "weave/lang/front_end.hpp"
#include "weave/pipeline/job_info.hpp"
#include "weave/pipeline/prediction.hpp"
#include "weave/pipeline/shape.hpp"
#include "weave/wcode/make_program.hpp"

using namespace weave;

namespace {

// A plate piece through the geometry: its recipe, shape, W-code and the stitch mesh's samples.
struct Plate {
  lang::Recipe recipe;
  pipeline::Shape shape;
  wcode::Program program;
  std::vector<predict::NodeSample> samples;
  const lang::Piece& piece() const { return recipe.pieces.front(); }
};

std::unique_ptr<Plate> plate(const std::string& name, const std::string& size) {
  auto p = std::make_unique<Plate>();
  p->recipe = lang::analyze_text(test::source_path("examples/" + name + ".weave"),
                                 fmt::format("import \"materials\"\nmachine prototype\npiece {} {{\n  surface = plate({})\n"
                                             "  stitch  = 2 mm by 1.04 mm\n  warp = cotton\n  weft = cotton\n}}\n",
                                             name, size));
  const lang::Piece& piece = p->piece();
  const lang::Machine& machine = p->recipe.machine_of(piece);
  diag::Diagnostics warnings;
  p->shape = pipeline::make_shape(piece, machine, "", "", warnings);
  REQUIRE(p->shape.stitch_mesh);
  const auto warps = static_cast<std::size_t>(p->shape.weaving.cols());
  p->program = wcode::make_program(p->shape.weaving,
                                   pipeline::job_info(p->recipe, piece, machine, p->shape.weaving,
                                                      std::vector<std::string>(warps, "cotton"), p->shape.row_weft_mm,
                                                      p->shape.row_turns));
  p->samples = pipeline::stitch_samples(*p->shape.stitch_mesh);
  return p;
}

}  // namespace

TEST_CASE("prediction: a W-code it cannot read is bad input, thrown located in the W-code (exit 1), not a warning",
          "[pipeline][predict]") {
  const auto p = plate("cap", "width = 12 mm, height = 8 mm");
  // The paper's strict W-code has no `@stitch`: the prediction cannot size the fabric from it.
  const wcode::Program strict = wcode::lower_to_strict(p->program);
  diag::Diagnostics got;
  try {
    (void)pipeline::predict_for_compile(p->piece(), strict, p->samples, p->shape.where, got, 1e12);
    FAIL("no UserError");
  } catch (const diag::UserError& e) {
    REQUIRE_FALSE(e.diagnostics().empty());
    const diag::Diagnostic& d = e.diagnostics().items().front();
    CHECK(d.where.file == "cap.wcode");
    CHECK_THAT(d.message, Catch::Contains("@stitch width_mm=W height_mm=H"));
  }
  CHECK(got.items().empty());
}

TEST_CASE("prediction: an internal error is returned as the report's prediction {error}, bad input and out of memory thrown",
          "[pipeline][predict]") {
  // No input makes the prediction break an invariant on demand (and no fault-injection hook exists):
  // the mapping predict_for_compile applies to what the prediction throws, directly.
  const pipeline::CompilePrediction bug =
      pipeline::prediction_failure(std::make_exception_ptr(diag::InternalError("assertion `x` failed: a fabric")));
  CHECK(bug.internal);
  CHECK(bug.error == "an internal error, a bug in weave (please report it with the recipe): assertion `x` failed: a fabric");
  CHECK(bug.json == nlohmann::ordered_json{{"error", bug.error}});
  CHECK(bug.ply.empty());
  CHECK_FALSE(bug.page);
  const pipeline::CompilePrediction other = pipeline::prediction_failure(std::make_exception_ptr(std::out_of_range("vector")));
  CHECK(other.internal);
  CHECK_THAT(other.error, Catch::EndsWith("a bug in weave (please report it with the recipe): vector"));
  CHECK_THROWS_AS(pipeline::prediction_failure(std::make_exception_ptr(diag::UserError("mesh.obj: the file changed"))),
                  diag::UserError);
  CHECK_THROWS_AS(pipeline::prediction_failure(std::make_exception_ptr(std::bad_alloc())), std::bad_alloc);
}

TEST_CASE("prediction: a fabric too large for the memory weave may use is a warning at the piece, not a lay",
          "[pipeline][predict]") {
  const auto p = plate("strip", "width = 10 mm, height = 6 mm");
  diag::Diagnostics got;
  // 1 kB: less than one pick's lay.
  const pipeline::CompilePrediction small = pipeline::predict_for_compile(p->piece(), p->program, p->samples, p->shape.where, got, 1e3);
  CHECK_THAT(small.error, Catch::Contains(" picks would need about ") && Catch::Contains("more than the 0 MB weave may use"));
  CHECK_FALSE(small.internal);
  CHECK(small.ply.empty());
  REQUIRE(got.items().size() == 1);
  CHECK(got.items().front().severity == diag::Severity::warning);
  // The control: with room, the same W-code is predicted.
  diag::Diagnostics room;
  const pipeline::CompilePrediction made = pipeline::predict_for_compile(p->piece(), p->program, p->samples, p->shape.where, room, 1e12);
  CHECK(made.error.empty());
  CHECK(made.ply.rfind("ply\n", 0) == 0);
  CHECK(made.json.contains("strain_pct"));
}
