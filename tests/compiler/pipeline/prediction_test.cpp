// Tests of the compile's predict stage: a prediction that cannot be made is a warning at the piece, not a failed compile.
#include <catch2/catch.hpp>

#include "data_path.hpp"
#include "weave/lang/front_end.hpp"
#include "weave/pipeline/prediction.hpp"
#include "weave/pipeline/shape.hpp"
#include "weave/wcode/make_program.hpp"

using namespace weave;

TEST_CASE("prediction: a W-code it cannot read leaves the compile good, with a warning at the piece and the reason",
          "[pipeline][predict]") {
  const lang::Recipe r = lang::analyze_text(test::source_path("examples/predict_cap.weave"), R"(import "materials"
machine prototype
piece cap {
  surface = plate(width = 12 mm, height = 8 mm)
  stitch  = 2 mm by 1.04 mm
  warp = cotton
  weft = cotton
}
)");
  const lang::Piece& p = r.pieces.front();
  diag::Diagnostics warnings;
  const pipeline::Shape shape = pipeline::make_shape(p, r.machine_of(p), "", "", warnings);
  REQUIRE(shape.stitch_mesh);
  // The paper's strict W-code has no `@stitch`: the prediction cannot size the fabric from it.
  const wcode::Program strict = wcode::lower_to_strict(wcode::make_program(shape.weaving));
  diag::Diagnostics got;
  pipeline::CompilePrediction c;
  REQUIRE_NOTHROW(c = pipeline::predict_for_compile(p, strict, pipeline::stitch_samples(*shape.stitch_mesh), shape.where, got));
  CHECK_THAT(c.error, Catch::Contains("@stitch width_mm=W height_mm=H"));
  CHECK(c.ply.empty());
  CHECK(c.strain_png.empty());
  CHECK_FALSE(c.page);
  CHECK_FALSE(got.has_errors());
  REQUIRE(got.items().size() >= 2);
  const diag::Diagnostic& w = got.items().front();
  CHECK(w.severity == diag::Severity::warning);
  CHECK(w.where.file == shape.where.file);
  CHECK(w.where.line == shape.where.line);
  CHECK_THAT(w.message, Catch::Contains("piece cap: no shape prediction: ") && Catch::Contains("@stitch") &&
                            Catch::Contains("no cap.predicted.ply or .strain.png"));
  // The prediction's own diagnostic, located in the W-code, follows as a note.
  CHECK(got.items()[1].severity == diag::Severity::note);
  CHECK(got.items()[1].where.file == "cap.wcode");
}
