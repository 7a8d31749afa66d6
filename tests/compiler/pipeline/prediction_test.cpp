// Tests of the compile's predict stage: a prediction that cannot be made is a warning at the piece, not a failed compile.
#include <catch2/catch.hpp>

#include <memory>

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

TEST_CASE("prediction: a W-code it cannot read leaves the compile good, with a warning at the piece and the reason",
          "[pipeline][predict]") {
  const auto p = plate("cap", "width = 12 mm, height = 8 mm");
  // The paper's strict W-code has no `@stitch`: the prediction cannot size the fabric from it.
  const wcode::Program strict = wcode::lower_to_strict(p->program);
  diag::Diagnostics got;
  pipeline::CompilePrediction c;
  REQUIRE_NOTHROW(c = pipeline::predict_for_compile(p->piece(), strict, p->samples, p->shape.where, got, 1e12));
  CHECK_THAT(c.error, Catch::Contains("@stitch width_mm=W height_mm=H"));
  CHECK(c.ply.empty());
  CHECK(c.strain_png.empty());
  CHECK_FALSE(c.page);
  CHECK_FALSE(got.has_errors());
  REQUIRE(got.items().size() >= 2);
  const diag::Diagnostic& w = got.items().front();
  CHECK(w.severity == diag::Severity::warning);
  CHECK(w.where.file == p->shape.where.file);
  CHECK(w.where.line == p->shape.where.line);
  CHECK_THAT(w.message, Catch::Contains("piece cap: no shape prediction: ") && Catch::Contains("@stitch") &&
                            Catch::Contains("no cap.predicted.ply or .strain.png"));
  // The prediction's own diagnostic, located in the W-code, follows as a note.
  CHECK(got.items()[1].severity == diag::Severity::note);
  CHECK(got.items()[1].where.file == "cap.wcode");
}

TEST_CASE("prediction: a fabric too large for the memory weave may use is a warning at the piece, not a lay",
          "[pipeline][predict]") {
  const auto p = plate("strip", "width = 10 mm, height = 6 mm");
  diag::Diagnostics got;
  // 1 kB: less than one pick's lay.
  const pipeline::CompilePrediction small = pipeline::predict_for_compile(p->piece(), p->program, p->samples, p->shape.where, got, 1e3);
  CHECK_THAT(small.error, Catch::Contains(" picks would need about ") && Catch::Contains("more than the 0 MB weave may use"));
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
