// Semantic analysis tests: names, units, ranges, materials rules, imports and the typed recipe.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "data_path.hpp"
#include "weave/lang/front_end.hpp"

using namespace weave::lang;
using namespace weave::diag;

namespace {
std::string good(const std::string& f) { return weave::test::data_path("lang/good/" + f); }

Recipe ok(const std::string& body) {
  try {
    return analyze_text(good("inline.weave"), "import \"materials\"\n" + body);
  } catch (const UserError& e) {
    FAIL("unexpected errors:\n" << e.diagnostics().str());
  }
  return {};
}

// Every error as "LINE:COL: message" (file omitted: it is always the inline one).
std::vector<std::string> errors(const std::string& body) {
  std::vector<std::string> out;
  try {
    analyze_text(good("inline.weave"), "import \"materials\"\n" + body);
  } catch (const UserError& e) {
    for (const auto& d : e.diagnostics().items())
      if (d.severity == Severity::error)
        out.push_back(std::to_string(d.where.line) + ":" + std::to_string(d.where.column) + ": " + d.message);
  }
  return out;
}

const char* kChart = "piece c {\n  knitmap = \"chart.knit\"\n  stitch = 2 mm by 1 mm\n  warp = cotton\n  weft = cotton\n}\n";
}  // namespace

TEST_CASE("analyze: the core syntax becomes a typed recipe", "[analyze]") {
  Recipe r = load_recipe(good("core.weave"));
  REQUIRE(r.pieces.size() == 2);
  const Piece& dome = r.pieces[0];
  CHECK(dome.machine == "prototype");
  REQUIRE(dome.surface);
  CHECK(dome.surface->kind == SurfaceKind::hemisphere);
  CHECK(dome.surface->params.at("radius") == 46);
  CHECK(dome.source.kind == SourceKind::plane);
  CHECK(dome.source.normal == Vec3{1, 0, 0});
  CHECK(dome.stitch_width_mm == 2);
  CHECK(dome.stitch_height_mm == Approx(1.04));
  CHECK(dome.auto_darts);
  CHECK(dome.warp == "cotton");
  CHECK(dome.weft == "red_cotton");
  REQUIRE(dome.warp_selectors.size() == 1);
  CHECK(dome.warp_selectors[0].every == 7);
  REQUIRE(dome.inlays.size() == 1);
  CHECK(dome.inlays[0].after_rows == std::vector<int>{40, 80});
  CHECK(r.materials.at("red_cotton").color == "#c0392b");
  CHECK(r.materials.at("red_cotton").diameter_mm == r.materials.at("cotton").diameter_mm);  // inherited
  CHECK(r.machines.at("wide").warps == 200);
  CHECK(r.machines.at("wide").reed_pitch_mm == 2);
  const Piece& chart = r.pieces[1];
  CHECK_FALSE(chart.surface);
  CHECK(chart.knitmap == good("chart.knit"));
}

TEST_CASE("analyze: examples/hemisphere.weave is the normative core syntax", "[analyze][examples]") {
  Recipe r = load_recipe(weave::test::source_path("examples/hemisphere.weave"));
  REQUIRE(r.pieces.size() == 2);
  CHECK(r.pieces[0].name == "dome");
  CHECK(r.pieces[1].name == "chart");
}

TEST_CASE("analyze: the prototype machine matches the paper", "[analyze][stdlib]") {
  Recipe r = ok("");
  const Machine& m = r.machines.at("prototype");
  CHECK(m.warps == 100);
  CHECK(m.reed_pitch_mm == 2);
  // 138 rows of the cotton hemisphere in about 140 minutes (Table 2).
  CHECK(138 * m.timings.row_ms(2.0) / 60000.0 == Approx(140).margin(2));
  CHECK(m.timings.row_ms(2.0) == Approx(60900));
  CHECK(r.machines.at("bench_rig").warps == 16);
  CHECK(r.machines.at("bench_rig").reed_pitch_mm == 2);
  CHECK(r.materials.at("optical_fibre").stiff);
  CHECK_FALSE(r.materials.at("optical_fibre").tolerates_uturn);
  CHECK(r.materials.at("steel_wire").tolerates_uturn);
  CHECK(r.materials.at("conductive_copper").resistance_ohm_per_m.has_value());
}

TEST_CASE("analyze: lengths need units, and say which", "[analyze]") {
  CHECK(errors("piece p {\n  surface = hemisphere(radius = 46)\n  stitch = 2 mm by 1 mm\n  warp = cotton\n  weft = cotton\n}\n") ==
        std::vector<std::string>{"3:33: `46` is a length and needs a unit: write `46 mm` (mm, cm or m)"});
  CHECK(errors("piece p {\n  surface = hemisphere(radius = 46 in)\n  stitch = 2 mm by 1 mm\n  warp = cotton\n  weft = cotton\n}\n") ==
        std::vector<std::string>{"3:36: unknown unit `in`: a length is written in mm, cm or m"});
  CHECK(errors("piece p {\n  surface = hemisphere(radius = 4 deg)\n  stitch = 2 mm by 1 mm\n  warp = cotton\n  weft = cotton\n}\n") ==
        std::vector<std::string>{"3:35: `4 deg` is an angle, but a length is expected here (mm, cm or m)"});
  auto r = ok("piece p {\n  surface = cap(radius = 4.6 cm, angle = 1 rad)\n  stitch = 2 mm by 1 mm\n  warp = cotton\n  weft = cotton\n}\n");
  CHECK(r.pieces[0].surface->params.at("radius") == Approx(46));
  CHECK(r.pieces[0].surface->params.at("angle") == Approx(57.29578));
}

TEST_CASE("analyze: stitch width is the reed pitch and height is in range", "[analyze]") {
  CHECK(errors("piece p {\n  knitmap = \"chart.knit\"\n  stitch = 2.5 mm by 1 mm\n  warp = cotton\n  weft = cotton\n}\n") ==
        std::vector<std::string>{"4:12: stitch width 2.5 mm must equal the reed pitch of machine `prototype` (2 mm): the "
                                 "reed fixes it; write `2 mm by ...`"});
  CHECK(errors("piece p {\n  knitmap = \"chart.knit\"\n  stitch = 2 mm by 0 mm\n  warp = cotton\n  weft = cotton\n}\n") ==
        std::vector<std::string>{"4:20: stitch height must be greater than 0 (found 0 mm)"});
  // A machine that allows tiny stitches still refuses a map too large to make.
  CHECK(errors("machine fine : prototype {\n  stitch_height_min = 0.001 mm\n}\nmachine fine\n"
               "piece p {\n  surface = hemisphere(radius = 46 mm)\n  stitch = 2 mm by 0.001 mm\n  warp = cotton\n  weft = cotton\n}\n") ==
        std::vector<std::string>{"8:20: stitch height 0.001 mm would need about 144513 rows for this surface; machine `fine` "
                                 "weaves at most 4000 (use a larger stitch height)"});
}

TEST_CASE("analyze: materials rules", "[analyze][materials]") {
  CHECK(errors(std::string(kChart).replace(std::string(kChart).find("weft = cotton"), 13, "weft = optical_fibre")) ==
        std::vector<std::string>{"6:10: `optical_fibre` is stiff and cannot make the weft's U-turn at each row end: use it as "
                                 "a warp, or lay it in between rows with `inlay optical_fibre after rows ...`"});
  // Steel wire tolerates the U-turn: allowed both ways.
  ok(std::string(kChart).replace(std::string(kChart).find("weft = cotton"), 13, "weft = steel_wire"));
  // A derived material inherits stiffness.
  CHECK(errors("material glow : optical_fibre {\n  color = \"#00ff00\"\n}\n" +
               std::string(kChart).replace(std::string(kChart).find("weft = cotton"), 13, "weft = glow"))
            .at(0)
            .rfind("9:10: `glow` is stiff", 0) == 0);
  auto r = ok("piece p {\n  knitmap = \"chart.knit\"\n  stitch = 2 mm by 1 mm\n  warp = cotton\n  warp[3, 5, 10..12] = steel_wire\n"
              "  warp[every 4 from center] = optical_fibre\n  weft = cotton\n  inlay optical_fibre after rows 2, 4..5\n}\n");
  auto warps = assign_warp_materials(r.pieces[0], 15, 8);
  CHECK(warps[2] == "steel_wire");
  CHECK(warps[9] == "steel_wire");
  CHECK(warps[3] == "optical_fibre");   // warp 4 = 8 - 4
  CHECK(warps[7] == "optical_fibre");   // warp 8 = centre
  CHECK(warps[11] == "optical_fibre");  // warp 12: the later selector wins
  CHECK(warps[0] == "cotton");
  CHECK(r.pieces[0].inlays[0].after_rows == std::vector<int>{2, 4, 5});
  CHECK_THROWS_AS(assign_warp_materials(r.pieces[0], 11, 6), UserError);  // warp 12 does not exist
}

TEST_CASE("analyze: names resolve with did-you-mean, duplicates point at both", "[analyze]") {
  CHECK(errors("piece p {\n  knitmap = \"chart.knit\"\n  stich = 2 mm by 1 mm\n  warp = coton\n  weft = cotton\n}\n") ==
        std::vector<std::string>{"4:3: unknown key `stich` in a piece; did you mean `stitch`?",
                                 "5:10: unknown material `coton`; did you mean `cotton`?"});
  try {
    analyze_text(good("inline.weave"), "import \"materials\"\nmaterial a {\n}\nmaterial a {\n}\n");
    FAIL("no error");
  } catch (const UserError& e) {
    const auto& items = e.diagnostics().items();
    REQUIRE(items.size() >= 2);
    CHECK(items[0].message == "material `a` is defined twice");
    CHECK(items[0].where.line == 4);
    CHECK(items[1].severity == Severity::note);
    CHECK(items[1].where.line == 2);
  }
}

TEST_CASE("analyze: warnings for unused materials", "[analyze]") {
  Recipe r = ok("material spare : cotton {\n}\n");
  REQUIRE(r.warnings.items().size() == 1);
  CHECK(r.warnings.items()[0].message == "material `spare` is never used");
  CHECK(r.warnings.items()[0].severity == Severity::warning);
}

TEST_CASE("analyze: imports by module and by relative path, cycles are errors", "[analyze][imports]") {
  Recipe r = load_recipe(good("uses_common.weave"));
  CHECK(r.materials.count("shared_red"));
  CHECK(r.files.size() >= 3);
  try {
    load_recipe(weave::test::data_path("lang/bad/import_cycle.weave"));
    FAIL("no error");
  } catch (const UserError& e) {
    CHECK(e.diagnostics().items().at(0).message ==
          "import cycle: import_cycle.weave -> cycle_b.weave -> import_cycle.weave; remove one of these imports");
    CHECK(e.diagnostics().items().at(0).where.file == weave::test::data_path("lang/bad/parts/cycle_b.weave"));
  }
  CHECK(errors("import \"materals\"\n").at(0).find("no standard module `materals`") != std::string::npos);
}

TEST_CASE("analyze: a main file that imports itself is a cycle, under any spelling of its name", "[analyze][imports]") {
  // The main file's canonical name is asked of the file system only when it imports: an import of
  // itself must still be caught, not load the file on disk a second time (its definitions twice).
  for (const std::string& name : {good("core.weave"), good("common/../core.weave")}) {
    INFO(name);
    try {
      analyze_text(name, "import \"core.weave\"\nmaterial mine { }\n");
      FAIL("no error");
    } catch (const UserError& e) {
      std::vector<std::string> errs;
      for (const auto& d : e.diagnostics().items())
        if (d.severity == Severity::error) errs.push_back(d.message);
      CHECK(errs == std::vector<std::string>{"import cycle: core.weave -> core.weave; remove one of these imports"});
      CHECK(e.diagnostics().items().at(0).where.file == name);
    }
  }
}

TEST_CASE("analyze: a standard module whose symlink is retargeted in the same process is the new file", "[analyze][imports]") {
  // The standard modules' canonical names are kept once resolved, as long as the file at the
  // path is the same (a long-lived process: the REPL, the language server, watch). Module `m` is
  // a symlink to other/one.weave, then to other/two.weave, which the recipe also imports by
  // its relative path: the same file twice is one import, not two definitions of `two`.
  namespace fs = std::filesystem;
  const fs::path dir = fs::current_path() / "analyze-retargeted-module";
  fs::remove_all(dir);
  fs::create_directories(dir / "stdlib");
  fs::create_directories(dir / "other");
  for (const char* f : {"prelude.weave", "machines.weave", "materials.weave"})
    fs::copy_file(weave::test::source_path(std::string("stdlib/") + f), dir / "stdlib" / f);
  std::ofstream(dir / "other" / "one.weave") << "material one { }\n";
  std::ofstream(dir / "other" / "two.weave") << "material two { }\n";
  LoadOptions o;
  o.stdlib_dir = (dir / "stdlib").string();
  const std::string recipe = (dir / "r.weave").string(), text = "import \"m\"\nimport \"other/two.weave\"\n";
  fs::create_symlink(dir / "other" / "one.weave", dir / "stdlib" / "m.weave");
  CHECK(analyze_text(recipe, text, o).materials.count("one") == 1);
  fs::remove(dir / "stdlib" / "m.weave");
  fs::create_symlink(dir / "other" / "two.weave", dir / "stdlib" / "m.weave");
  try {
    const Recipe r = analyze_text(recipe, text, o);
    CHECK(r.materials.count("two") == 1);
    CHECK(r.materials.count("one") == 0);
  } catch (const UserError& e) {
    FAIL("unexpected errors:\n" << e.diagnostics().str());
  }
  fs::remove_all(dir);
}

TEST_CASE("analyze: the stdlib folder can be overridden", "[analyze][imports]") {
  LoadOptions o;
  o.stdlib_dir = weave::test::data_path("lang/no_such_stdlib");
  CHECK_THROWS_WITH(analyze_text("x.weave", "", o), Catch::Contains("cannot find the standard library"));
}

TEST_CASE("analyze: $WEAVE_STDLIB overrides the built-in stdlib folder", "[analyze][imports]") {
  ::setenv("WEAVE_STDLIB", weave::test::data_path("lang/no_such_stdlib").c_str(), 1);
  CHECK(stdlib_dir() == weave::test::data_path("lang/no_such_stdlib"));
  CHECK_THROWS_WITH(analyze_text("x.weave", ""), Catch::Contains("cannot find the standard library"));
  LoadOptions o;
  o.stdlib_dir = weave::test::source_path("stdlib");  // --stdlib wins over the environment
  CHECK_NOTHROW(analyze_text("x.weave", "import \"materials\"\n", o));
  ::unsetenv("WEAVE_STDLIB");
  CHECK(stdlib_dir() == weave::test::source_path("stdlib"));
}

TEST_CASE("analyze: source = auto and auto(families)", "[analyze][source]") {
  const std::string head = "piece p {\n  surface = hemisphere(radius = 46 mm)\n  stitch = 2 mm by 1 mm\n  warp = cotton\n  weft = cotton\n";
  Recipe all = ok(head + "  source = auto\n}\n");
  CHECK(all.pieces[0].source.kind == SourceKind::automatic);
  CHECK(all.pieces[0].source.families == std::vector<std::string>{"planes", "boundary", "points"});
  Recipe two = ok(head + "  source = auto(points, planes)\n}\n");
  CHECK(two.pieces[0].source.kind == SourceKind::automatic);
  CHECK(two.pieces[0].source.families == std::vector<std::string>{"points", "planes"});
  // Bad input: located, with the families named.
  auto e = errors(head + "  source = auto(plane)\n}\n");
  REQUIRE(e.size() == 1);
  CHECK(e[0].find("7:17: `plane` is not a candidate family of `source = auto`; did you mean `planes`?") == 0);
  e = errors(head + "  source = auto(planes, planes)\n}\n");
  REQUIRE(e.size() == 1);
  CHECK(e[0] == "7:25: candidate family `planes` is listed twice");
  e = errors(head + "  source = auto()\n}\n");
  REQUIRE(e.size() == 1);
  CHECK(e[0].find("`auto()` lists no candidate family") != std::string::npos);
  e = errors(head + "  source = auto(family = planes)\n}\n");
  REQUIRE(e.size() == 1);
  CHECK(e[0].find("takes candidate families, not `family = ...`") != std::string::npos);
  e = errors(head + "  source = auto(\"planes\")\n}\n");
  REQUIRE(e.size() == 1);
  CHECK(e[0].find("is not a candidate family") != std::string::npos);
}

TEST_CASE("analyze: a builtin surface declaration must match the surface catalogue", "[analyze][surfaces]") {
  // The prelude's declarations agree with the catalogue (every recipe loads them).
  for (const auto& s : surface_catalogue()) CHECK(surface_info(s.kind).name == s.name);
  CHECK(find_surface("sphere") == nullptr);
  // A declaration that spells a catalogue surface differently is the compiler's own mistake.
  LoadOptions bare;
  bare.prelude = false;
  try {
    analyze_text(good("inline.weave"), "builtin surface plate(width: length)\n", bare);
    FAIL("a plate without its height was accepted");
  } catch (const InternalError& e) {
    CHECK_THAT(e.what(), Catch::Contains("`builtin surface plate(width: length)` does not match the compiler's surface "
                                         "catalogue `plate(width: length, height: length)`"));
  }
  // A default the catalogue does not have is refused too.
  CHECK_THROWS_WITH(analyze_text(good("inline.weave"), "builtin surface cap(radius: length, angle: angle = 80 deg)\n", bare),
                    Catch::Contains("`builtin surface cap(radius: length, angle: angle = 80 deg)` does not match the "
                                    "compiler's surface catalogue `cap(radius: length, angle: angle = 90 deg)`"));
  // Same names, types and defaults: accepted.
  analyze_text(good("inline.weave"), "builtin surface plate(width: length, height: length)\n", bare);
}

TEST_CASE("analyze: every unit converts by its own factor", "[analyze][units]") {
  // One value per unit, each distinct so that a wrong factor (or two units swapped) shows.
  Recipe r = ok(
      "machine u : prototype {\n"
      "  reed_pitch = 0.3 cm\n"          // cm: 10 mm
      "  stitch_height_max = 0.0035 m\n"  // m: 1000 mm
      "  stitch_height_min = 0.7 mm\n"    // mm: 1
      "  time_init = 0.75 min\n"          // min: 60000 ms
      "  time_lift = 7 s\n"               // s: 1000 ms
      "  time_shuttle = 1234 ms\n"        // ms: 1
      "}\n"
      "material wire : cotton {\n  resistance = 2.5 ohm_per_m\n}\n"
      "piece a {\n  surface = cap(radius = 0.05 m, angle = 1 rad)\n  source = plane(normal = [1, 0, 0])\n"
      "  stitch = 0.2 cm by 0.0015 m\n  warp = cotton\n  weft = cotton\n}\n"
      "piece b {\n  surface = cylinder(radius = 2.5 cm, angle = 120 deg, length = 40 mm)\n"
      "  source = plane(normal = [1, 0, 0])\n  stitch = 2 mm by 1 mm\n  warp = cotton\n  weft = cotton\n}\n"
      "piece c {\n  surface = mesh(\"../../geom/square.obj\", units = m, scale = 2)\n  source = plane(normal = [1, 0, 0])\n"
      "  stitch = 2 mm by 1 mm\n  warp = cotton\n  weft = cotton\n}\n"
      "piece d {\n  surface = mesh(\"../../geom/square.obj\", units = cm)\n  source = plane(normal = [1, 0, 0])\n"
      "  stitch = 2 mm by 1 mm\n  warp = cotton\n  weft = cotton\n}\n");
  const Machine& m = r.machines.at("u");
  CHECK(m.reed_pitch_mm == Approx(3));
  CHECK(m.stitch_height_max_mm == Approx(3.5));
  CHECK(m.stitch_height_min_mm == Approx(0.7));
  CHECK(m.timings.init_ms == Approx(45000));
  CHECK(m.timings.lift_ms == Approx(7000));
  CHECK(m.timings.shuttle_ms == Approx(1234));
  CHECK(r.materials.at("wire").resistance_ohm_per_m.value() == Approx(2.5));
  REQUIRE(r.pieces.size() == 4);
  CHECK(r.pieces[0].stitch_width_mm == Approx(2));
  CHECK(r.pieces[0].stitch_height_mm == Approx(1.5));
  REQUIRE(r.pieces[0].surface);
  CHECK(r.pieces[0].surface->params.at("radius") == Approx(50));
  CHECK(r.pieces[0].surface->params.at("angle") == Approx(57.29577951));
  REQUIRE(r.pieces[1].surface);
  CHECK(r.pieces[1].surface->params.at("radius") == Approx(25));
  CHECK(r.pieces[1].surface->params.at("angle") == Approx(120));
  CHECK(r.pieces[1].surface->params.at("length") == Approx(40));
  REQUIRE(r.pieces[2].surface);
  CHECK(r.pieces[2].surface->mm_per_unit == Approx(2000));
  REQUIRE(r.pieces[3].surface);
  CHECK(r.pieces[3].surface->mm_per_unit == Approx(10));
  // A point's bracketed vector takes a length unit after the bracket too.
  Recipe p = ok("piece e {\n  surface = hemisphere(radius = 4.6 cm)\n  source = point(at = [0.1, 0, 0.2] cm)\n"
                "  stitch = 2 mm by 1 mm\n  warp = cotton\n  weft = cotton\n}\n");
  CHECK(p.pieces[0].surface->params.at("radius") == Approx(46));
  CHECK(p.pieces[0].source.points == std::vector<Vec3>{Vec3{1, 0, 2}});
}

TEST_CASE("analyze: the common slips get the fix in the message", "[analyze][hints]") {
  // `x` or `*` for `by` in a stitch.
  for (const char* times : {"x", "X", "*"}) {
    const auto e = errors(std::string("piece p {\n  surface = hemisphere(radius = 30 mm)\n  stitch = 2 mm ") + times +
                          " 1.04 mm\n}\n");
    INFO(times);
    REQUIRE(e.size() == 1);
    CHECK_THAT(e[0], Catch::StartsWith("4:17: ") && Catch::Contains("`2 mm by 1.04 mm`"));
  }
  // A colour in a piece: where it belongs.
  auto e = errors("piece p {\n  surface = hemisphere(radius = 30 mm)\n  colour = red\n}\n");
  REQUIRE(e.size() == 1);
  CHECK_THAT(e[0], Catch::StartsWith("4:3: unknown key `colour` in a piece") && Catch::Contains("belongs to a material"));
  // A key with no near name: the keys there are listed.
  e = errors("piece p {\n  surface = hemisphere(radius = 30 mm)\n  zzzzzz = 1\n}\n");
  REQUIRE(e.size() == 1);
  CHECK_THAT(e[0], Catch::Contains("unknown key `zzzzzz` in a piece; the keys of a piece are ") &&
                       Catch::Contains("surface") && Catch::Contains("stitch"));
  // Near names still win.
  e = errors("material m : cotton { colour = \"#c0392b\" }\n");
  REQUIRE(e.size() == 1);
  CHECK_THAT(e[0], Catch::EndsWith("did you mean `color`?"));
}
