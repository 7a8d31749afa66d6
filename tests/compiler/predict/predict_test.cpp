// Tests of weave::predict: the fabric read from the W-code, the solve on the form, and what corrupts its figures.
#include <algorithm>
#include <array>
#include <cmath>
#include <latch>
#include <random>
#include <thread>

#include <catch2/catch.hpp>
#include <tbb/task_arena.h>

#include "data_path.hpp"
#include "user_error.hpp"
#include "weave/lang/front_end.hpp"
#include "weave/pipeline/job_info.hpp"
#include "weave/pipeline/prediction.hpp"
#include "weave/pipeline/shape.hpp"
#include "weave/predict/lay_fabric.hpp"
#include "weave/predict/predict.hpp"
#include "weave/wcode/make_program.hpp"
#include "weave/wcode/wcode_reader.hpp"

using namespace weave;

namespace {

wcode::Program read(const std::string& text) {
  wcode::CheckResult r = wcode::check_wcode(diag::SourceFile("t.wcode", text));
  INFO(r.diagnostics.str());
  REQUIRE(r.ok());
  return r.program;
}

lang::Recipe dome_recipe() {
  return lang::analyze_text(test::source_path("examples/predict_dome.weave"),
                            "import \"materials\"\nmachine prototype\npiece dome {\n"
                            "  surface = hemisphere(radius = 24 mm)\n"
                            "  source  = plane(normal = [1, 0, 0], point = [0, 0, 0])\n"
                            "  stitch  = 2 mm by 1.04 mm\n  warp = cotton\n  weft = cotton\n}\n");
}

// A small dome compiled as `weave compile` does: its W-code, its form and the stitch mesh's picks.
struct Dome {
  wcode::Program program;
  geom::Mesh form;
  std::vector<predict::NodeSample> samples;
};

const Dome& dome() {
  static const Dome d = [] {
    const lang::Recipe r = dome_recipe();
    const lang::Piece& p = r.pieces.front();
    diag::Diagnostics warnings;
    pipeline::Shape shape = pipeline::make_shape(p, r.machine_of(p), "", "", warnings);
    const int warps = shape.weaving.cols();
    const wcode::JobInfo job = pipeline::job_info(r, p, r.machine_of(p), shape.weaving,
                                                  std::vector<std::string>(static_cast<std::size_t>(warps), "cotton"));
    Dome out;
    out.program = wcode::make_program(shape.weaving, job);
    out.form = pipeline::target_form(p);
    out.samples = pipeline::stitch_samples(*shape.stitch_mesh);
    return out;
  }();
  return d;
}

predict::Prediction run(const wcode::Program& program, const std::vector<predict::NodeSample>& samples) {
  const predict::Fabric f = predict::fabric_of(program);
  return predict::predict(f, dome().form, predict::initial_from_samples(f, samples));
}

const predict::Prediction& baseline() {
  static const predict::Prediction p = run(dome().program, dome().samples);
  return p;
}

// The B and C instructions of every row, in order.
std::vector<std::pair<wcode::Instruction*, wcode::Instruction*>> rows(wcode::Program& p) {
  std::vector<std::pair<wcode::Instruction*, wcode::Instruction*>> out;
  wcode::Instruction* b = nullptr;
  for (auto& s : p.statements)
    if (auto* in = std::get_if<wcode::Instruction>(&s)) {
      if (in->op == wcode::Op::lift) b = in;
      if (in->op == wcode::Op::release) out.push_back({b, in});
    }
  return out;
}

// Warp j's releases cut by a fifth (every fifth release held, and lowered: a held warp is down).
wcode::Program cut_releases(wcode::Program p, int j) {
  int n = 0;
  for (auto [b, c] : rows(p))
    if (c->bits[static_cast<std::size_t>(j - 1)] && ++n % 5 == 0) {
      c->bits[static_cast<std::size_t>(j - 1)] = 0;
      b->bits[static_cast<std::size_t>(j - 1)] = 0;
    }
  return p;
}

bool warns_warp(const predict::Prediction& p, int j) {
  return std::any_of(p.warnings.begin(), p.warnings.end(), [&](const predict::Warning& w) { return w.warp == j; });
}

bool warns_row(const predict::Prediction& p, int r) {
  return std::any_of(p.warnings.begin(), p.warnings.end(),
                     [&](const predict::Warning& w) { return w.rows && w.rows->first <= r && r <= w.rows->second; });
}

double rel(double a, double b) { return std::fabs(a - b) / std::max(std::fabs(b), 1e-12); }

// Five warps, six rows, each row laying 10 mm of weft over its 4 columns (s_w = 2 mm: 8 mm a row on
// the knitting-map grid, so the fabric has to widen by a quarter), and a plane to lay them on.
wcode::Program wide_rows() {
  std::string text = "@stitch width_mm=2 height_mm=1\nA\n";
  for (int r = 1; r <= 6; ++r)
    text += "@row index=" + std::to_string(r) + " length_mm=10 first=1 last=5\n" + (r % 2 ? "B01010\n" : "B10101\n") +
            "C11111\nD" + (r % 2 ? "1" : "0") + "\n";
  return read(text + "E\n");
}

// Five warps, 36 rows, s_h 1 mm: rows 4-33 turn at warp 3, so warps 4 and 5 float over 30 rows, down
// (no weft binds them); with `c_lines` 2 those rows release them twice (a second C line, 00011).
std::string floating_warps_wcode(int c_lines = 1) {
  std::string text = "@stitch width_mm=2 height_mm=1\nA\n";
  for (int r = 1; r <= 36; ++r) {
    const bool floats = r >= 4 && r <= 33;
    std::string b = r % 2 ? "01010" : "10101";
    if (floats) b[3] = b[4] = '0';
    text += "@row index=" + std::to_string(r) + (floats ? " length_mm=4 first=1 last=3\n" : " length_mm=8 first=1 last=5\n") +
            "B" + b + "\nC11111\n" + (floats && c_lines == 2 ? "C00011\n" : "") + "D" + (r % 2 ? "1" : "0") + "\n";
  }
  return text + "E\n";
}

geom::Mesh plane_100mm() {
  geom::Mesh plane;
  plane.V = Eigen::MatrixXd(4, 3);
  plane.V << -50, -50, 0, 50, -50, 0, 50, 50, 0, -50, 50, 0;
  plane.F = Eigen::MatrixXi(2, 3);
  plane.F << 0, 1, 2, 0, 2, 3;
  return plane;
}

}  // namespace

TEST_CASE("fabric: picks, releases, held warps and row lengths become nodes and rest lengths", "[predict][fabric]") {
  // Row 1 releases warps 1-3; row 2 holds warp 2 (sewn); row 3 weaves warps 1-2 and holds warp 3;
  // row 4 weaves warps 2-3 while warp 1 is held.
  const wcode::Program p = read(
      "@stitch width_mm=2 height_mm=1\nA\n@row index=1 length_mm=4\nB010\nC111\nD1\n@row index=2 length_mm=5\nB101\nC101\nD0\n"
      "@row index=3 length_mm=3\nB010\nC110\nD1\n@row index=4 length_mm=2\nB010\nC011\nD0\nE\n");
  const predict::Fabric f = predict::fabric_of(p);
  CHECK(f.rows == 4);
  CHECK(f.warps == 3);
  CHECK(f.nodes.size() == 3 + 3 + 2 + 2);
  CHECK(f.node(3, 3) == -1);
  CHECK(f.node(4, 1) == -1);
  auto segment = [&](predict::Thread t, int warp, int row) {
    for (const auto& s : f.segments)
      if (s.thread == t && s.warp == warp && s.row == row) return s.rest_mm;
    return -1.0;
  };
  CHECK(segment(predict::Thread::weft, 1, 1) == Approx(2.0));  // 4 mm over 2 columns
  CHECK(segment(predict::Thread::weft, 2, 2) == Approx(2.5));
  CHECK(segment(predict::Thread::weft, 1, 3) == Approx(3.0));  // 3 mm over 1 column
  CHECK(segment(predict::Thread::warp, 2, 2) == Approx(0.0));  // held: sewn
  CHECK(segment(predict::Thread::warp, 1, 2) == Approx(1.0));
  CHECK(segment(predict::Thread::warp, 2, 3) == Approx(1.0));
  CHECK(segment(predict::Thread::warp, 2, 4) == Approx(1.0));
  // Warp 3 is held in row 3 (no pick there: the row's weft turns at warp 2) and released in row 4:
  // one release since its pick in row 2.
  CHECK(segment(predict::Thread::warp, 3, 4) == Approx(1.0));
  CHECK(segment(predict::Thread::warp, 3, 2) == Approx(1.0));
  CHECK(f.cells.size() == 2 + 1 + 1);
}

TEST_CASE("fabric: a release outside the row's @row first..last is a float, without them today's span",
          "[predict][fabric][floats]") {
  // Warp 4 floats in rows 2 and 3 (released, jacquard down, outside the weft's turns at warps 1 and 3).
  const std::string rows =
      "@stitch width_mm=2 height_mm=1.5\nA\n@row index=1 length_mm=6 first=1 last=4\nB0101\nC1111\nD1\n"
      "@row index=2 length_mm=4 first=1 last=3\nB1010\nC1111\nD0\n@row index=3 length_mm=4 first=1 last=3\nB0100\n"
      "C1111\nD1\n@row index=4 length_mm=6 first=1 last=4\nB1010\nC1111\nD0\nE\n";
  auto segment = [](const predict::Fabric& f, predict::Thread t, int warp, int row) {
    for (const auto& s : f.segments)
      if (s.thread == t && s.warp == warp && s.row == row) return s.rest_mm;
    return -1.0;
  };
  SECTION("with first/last: no node in the float column, the float's releases in the warp's next segment") {
    const predict::Fabric f = predict::fabric_of(read(rows));
    CHECK(f.nodes.size() == 4 + 3 + 3 + 4);
    CHECK(f.node(2, 4) == -1);
    CHECK(f.node(3, 4) == -1);
    CHECK(f.last_warp[1] == 3);
    CHECK(segment(f, predict::Thread::weft, 1, 2) == Approx(2.0));  // 4 mm over 2 columns
    CHECK(segment(f, predict::Thread::weft, 3, 2) == -1.0);         // no weft where warp 4 floats
    CHECK(segment(f, predict::Thread::warp, 4, 4) == Approx(3 * 1.5));  // rows 2, 3, 4 released
    CHECK(segment(f, predict::Thread::warp, 4, 2) == -1.0);
    CHECK(segment(f, predict::Thread::warp, 3, 2) == Approx(1.5));
    // Columns 1-2 between each pair of rows; column 3 only from row 1 to row 4.
    CHECK(f.cells.size() == 2 + 2 + 3);
  }
  SECTION("without them (older W-code): the row runs from its first to its last release") {
    std::string old = rows;
    for (const std::string key : {" first=1 last=4", " first=1 last=3"})
      for (std::size_t at = old.find(key); at != std::string::npos; at = old.find(key)) old.erase(at, key.size());
    const predict::Fabric f = predict::fabric_of(read(old));
    CHECK(f.nodes.size() == 4 * 4);
    CHECK(f.node(2, 4) >= 0);
    CHECK(f.last_warp[1] == 4);
    CHECK(segment(f, predict::Thread::weft, 1, 2) == Approx(4.0 / 3));
    CHECK(segment(f, predict::Thread::warp, 4, 4) == Approx(1.5));
    CHECK(f.cells.size() == 3 * 3);
  }
  SECTION("turns beyond the width (a program built, not checked) are refused, located at the row") {
    wcode::Program p = read(rows);
    for (auto& st : p.statements)
      if (auto* d = std::get_if<wcode::Directive>(&st); d && d->name == "row" && d->get("index", "") == "2")
        for (auto& [k, v] : d->args)
          if (k == "last") v = "99999999999";
    CHECK_THAT(test::user_error([&] { predict::fabric_of(p, "j.wcode"); }),
               Catch::StartsWith("j.wcode:7:") && Catch::Contains("row 2 turns at warps 1..99999999999, outside 1..4"));
  }
}

TEST_CASE("fabric: a W-code without @stitch or @row length_mm is refused, located", "[predict][fabric]") {
  CHECK_THAT(test::user_error([] { predict::fabric_of(read("A\n@row index=1 length_mm=2\nB01\nC11\nD0\nE\n"), "j.wcode"); }),
             Catch::StartsWith("j.wcode:1:") && Catch::Contains("@stitch width_mm=W height_mm=H"));
  CHECK_THAT(test::user_error([] {
               predict::fabric_of(read("@stitch width_mm=2 height_mm=1\nA\n@row index=1 stitches=1\nB01\nC11\nD0\nE\n"), "j.wcode");
             }),
             Catch::StartsWith("j.wcode:4:") && Catch::Contains("row 1 has no `@row length_mm=`"));
  CHECK_THAT(test::user_error([] {
               predict::fabric_of(read("@stitch width_mm=2 height_mm=1\nA\n@row index=1 length_mm=0\nB00\nC00\nD0\nE\n"),
                                  "j.wcode");
             }),
             Catch::StartsWith("j.wcode:4:") && Catch::Contains("weaves no fabric"));
}

TEST_CASE("predict: at the start every row's weft rope is its @row length_mm, turning rows too", "[predict][weft]") {
  // The dome compiled as `weave compile` writes it, each row's weft from the surface and its
  // turns: at the compiler's stitch positions (no iteration) the chain through a row's picks is its
  // length (when the lengths still counted the turn triangles beyond the turns, 71 of its rows were
  // more than 1 % off).
  const lang::Recipe r = dome_recipe();
  const lang::Piece& piece = r.pieces.front();
  diag::Diagnostics warnings;
  const pipeline::Shape shape = pipeline::make_shape(piece, r.machine_of(piece), "", "", warnings);
  const wcode::JobInfo job = pipeline::job_info(
      r, piece, r.machine_of(piece), shape.weaving,
      std::vector<std::string>(static_cast<std::size_t>(shape.weaving.cols()), "cotton"), shape.row_weft_mm, shape.row_turns);
  const predict::Fabric f = predict::fabric_of(wcode::make_program(shape.weaving, job));
  predict::PredictOptions o;
  o.lay.max_iterations = 0;
  o.free_shape = false;
  const predict::Prediction p =
      predict::predict(f, dome().form, predict::initial_from_samples(f, pipeline::stitch_samples(*shape.stitch_mesh)), o);
  REQUIRE(p.row_strain.size() == static_cast<std::size_t>(f.rows));
  int turning = 0;
  for (int row = 1; row <= f.rows; ++row) {
    INFO("row " << row << " turns at " << f.first_warp[static_cast<std::size_t>(row - 1)] << ".."
                << f.last_warp[static_cast<std::size_t>(row - 1)]);
    CHECK(p.row_strain[static_cast<std::size_t>(row - 1)] <= 1.0);
    if (row > 1 && f.first_warp[static_cast<std::size_t>(row - 1)] != f.first_warp[static_cast<std::size_t>(row - 2)]) ++turning;
  }
  CHECK(turning >= f.rows / 4);  // a dome's rows turn all the way up
}

TEST_CASE("predict: a target without a triangle of positive area is refused", "[predict][solve]") {
  const predict::Fabric f = predict::fabric_of(dome().program);
  geom::Mesh flat;
  flat.V = Eigen::MatrixXd::Zero(3, 3);
  flat.F = Eigen::MatrixXi(1, 3);
  flat.F << 0, 1, 2;
  CHECK_THAT(test::user_error([&] { predict::predict(f, flat, Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(f.nodes.size()), 3)); }),
             Catch::Contains("no triangle of positive area"));
}

TEST_CASE("predict: the dome's W-code lies on its form, the same input gives the same bits", "[predict][solve]") {
  const predict::Prediction& p = baseline();
  CHECK(p.nodes > 500);
  CHECK(p.strain_pct.p95 < 8.0);
  CHECK(p.coverage_mm.p95 < 1.0);
  CHECK(p.within_1mm > 0.95);
  CHECK(p.iterations > 1);
  const predict::Prediction again = run(dome().program, dome().samples);
  CHECK(again.laid == p.laid);
  CHECK(again.strain_pct.p95 == p.strain_pct.p95);
}

TEST_CASE("predict: one warp's releases cut by 20 % get a warning naming that warp", "[predict][warnings]") {
  const int j = static_cast<int>(predict::fabric_of(dome().program).warps) / 2 + 3;
  REQUIRE_FALSE(warns_warp(baseline(), j));
  const predict::Prediction p = run(cut_releases(dome().program, j), dome().samples);
  CHECK(warns_warp(p, j));
  CHECK(p.warp_strain[static_cast<std::size_t>(j - 1)] > 2 * baseline().warp_strain[static_cast<std::size_t>(j - 1)]);
  for (const auto& w : p.warnings)
    if (w.warp == j) CHECK_THAT(w.message, Catch::StartsWith("warp " + std::to_string(j) + " is strained"));
}

TEST_CASE("predict: 10 % of rows with shuffled C bits get warnings naming rows", "[predict][warnings]") {
  wcode::Program p = dome().program;
  auto all = rows(p);
  std::mt19937 rng(7);
  std::vector<int> picked;
  for (int k = 2; k <= static_cast<int>(all.size()); k += 10) picked.push_back(k);
  std::vector<int> changed;  // a row that releases every warp stays as it was
  for (int r : picked) {
    auto [b, c] = all[static_cast<std::size_t>(r - 1)];
    const std::vector<std::uint8_t> before = c->bits;
    std::shuffle(c->bits.begin(), c->bits.end(), rng);
    if (c->bits != before) changed.push_back(r);
    for (std::size_t j = 0; j < c->bits.size(); ++j)
      if (!c->bits[j]) b->bits[j] = 0;  // a held warp is down
  }
  const predict::Prediction q = run(p, dome().samples);
  int named = 0;
  for (int r : changed) {
    CHECK_FALSE(warns_row(baseline(), r));
    named += warns_row(q, r);
  }
  INFO(changed.size() << " rows changed");
  CHECK(named * 4 >= static_cast<int>(changed.size()) * 3);
}

TEST_CASE("predict: 0.5 mm of jitter in the initial positions moves the figures by less than 5 %", "[predict][initial]") {
  std::vector<predict::NodeSample> jittered = dome().samples;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (auto& s : jittered) {
    Eigen::Vector3d d(u(rng), u(rng), u(rng));
    s.p += 0.5 * d.normalized();
  }
  const predict::Prediction q = run(dome().program, jittered);
  const predict::Prediction& p = baseline();
  CHECK(rel(q.strain_pct.mean, p.strain_pct.mean) < 0.05);
  CHECK(rel(q.strain_pct.p95, p.strain_pct.p95) < 0.05);
  CHECK(rel(q.warp_strain_pct.mean, p.warp_strain_pct.mean) < 0.05);
  CHECK(rel(q.weft_strain_pct.mean, p.weft_strain_pct.mean) < 0.05);
  CHECK(rel(q.within_1mm, p.within_1mm) < 0.05);
  CHECK(rel(q.laid_area_mm2, p.laid_area_mm2) < 0.05);
}

TEST_CASE("predict: a warp's releases, a row's @row length_mm and @stitch move the figures", "[predict][inputs]") {
  const predict::Prediction& p = baseline();
  const predict::Fabric f = predict::fabric_of(dome().program);
  SECTION("a warp's releases") {
    const int j = f.warps / 2 - 2;
    const predict::Prediction q = run(cut_releases(dome().program, j), dome().samples);
    CHECK(q.warp_strain[static_cast<std::size_t>(j - 1)] > p.warp_strain[static_cast<std::size_t>(j - 1)] + 2.0);
  }
  SECTION("a row's @row length_mm") {
    const int r = f.rows / 2;
    wcode::Program changed = dome().program;
    for (auto& s : changed.statements)
      if (auto* d = std::get_if<wcode::Directive>(&s); d && d->name == "row" && d->get("index", "") == std::to_string(r))
        for (auto& [k, v] : d->args)
          if (k == "length_mm") v = std::to_string(1.3 * *d->number("length_mm"));
    const predict::Prediction q = run(changed, dome().samples);
    // One rope 30 % too long: the row spreads past its neighbours' ends and shears, so its own strain
    // rises by about a point (the per-column model, each segment held alone, by over 2).
    CHECK(q.row_strain[static_cast<std::size_t>(r - 1)] > p.row_strain[static_cast<std::size_t>(r - 1)] + 0.5);
  }
  SECTION("@stitch") {
    wcode::Program changed = dome().program;
    for (auto& s : changed.statements)
      if (auto* d = std::get_if<wcode::Directive>(&s); d && d->name == "stitch")
        for (auto& [k, v] : d->args)
          if (k == "height_mm") v = "1.2";
    const predict::Prediction q = run(changed, dome().samples);
    CHECK(q.warp_strain_pct.mean > p.warp_strain_pct.mean + 0.5);
  }
}

TEST_CASE("predict: the same piece woven flat is clearly worse, and the report says so", "[predict][flat]") {
  const pipeline::PiecePrediction pp =
      pipeline::predict_program(dome().program, "dome.wcode", dome().form, dome().samples, /*flat_control=*/true);
  const double shaped = pp.prediction.excess_area_mm2 / pp.prediction.target_area_mm2;
  const double flat = pp.flat.excess_area_mm2 / pp.flat.target_area_mm2;
  CHECK(flat > 3 * shaped);
  CHECK(flat > 0.2);
  CHECK(pp.json["fits_better_than_flat"] == true);
  CHECK_THAT(pp.json["verdict"].get<std::string>(), Catch::StartsWith("the 3D-woven piece fits its form better than flat weaving"));
  for (const char* key : {"strain_pct", "coverage_mm", "free_mm", "warnings"}) CHECK(pp.json.contains(key));
  CHECK(pp.json["coverage_mm"].contains("within_1mm"));
}

TEST_CASE("predict: the free shape and the flat control solved beside the fabric give the same bits on 1 or 4 threads",
          "[predict][flat][threads]") {
  // One thread runs the three solves one after another; four run them at once (the closest-point
  // batches split between them): every figure, position and histogram must be the same.
  auto on = [](int threads) {
    tbb::task_arena arena(threads);
    return arena.execute(
        [] { return pipeline::predict_program(dome().program, "dome.wcode", dome().form, dome().samples, /*flat_control=*/true); });
  };
  const pipeline::PiecePrediction one = on(1), four = on(4);
  CHECK(one.prediction.laid == four.prediction.laid);
  CHECK(one.flat.laid == four.flat.laid);
  CHECK(one.prediction.free_iterations > 0);
  CHECK(one.prediction.free_mm.p95 == four.prediction.free_mm.p95);
  CHECK(one.prediction.free_mm.max == four.prediction.free_mm.max);
  CHECK(one.prediction.target_distance_mm == four.prediction.target_distance_mm);
  nlohmann::ordered_json a = one.json, b = four.json;
  a.erase("ms");
  b.erase("ms");
  CHECK(a == b);
  const exports::PredictionView va = pipeline::page_prediction(one, dome().form, 20000),
                                vb = pipeline::page_prediction(four, dome().form, 20000);
  REQUIRE(va.coverage.size() == vb.coverage.size());
  double woven = 0;
  for (std::size_t k = 0; k < va.coverage.size(); ++k) {
    CHECK(va.coverage[k].woven_share == vb.coverage[k].woven_share);
    CHECK(va.coverage[k].flat_share == vb.coverage[k].flat_share);
    woven += va.coverage[k].woven_share;
  }
  CHECK(woven == Approx(1.0));
}

TEST_CASE("predict: shear locks at the weave's locking angle, and what it cannot shear shows as strain", "[predict][shear]") {
  const predict::Fabric f = predict::fabric_of(dome().program);
  const Eigen::MatrixXd X0 = predict::initial_from_samples(f, dome().samples);
  predict::PredictOptions free_shear;
  free_shear.free_shape = false;
  free_shear.lay.weights.lock_deg = 90;
  predict::PredictOptions locked = free_shear;
  locked.lay.weights.lock_deg = 20;
  const predict::Prediction a = predict::predict(f, dome().form, X0, free_shear);
  const predict::Prediction b = predict::predict(f, dome().form, X0, locked);
  INFO("shear p95 " << a.shear_deg.p95 << " -> " << b.shear_deg.p95 << ", strain p95 " << a.strain_pct.p95 << " -> "
                    << b.strain_pct.p95);
  CHECK(a.shear_deg.p95 > 30);  // the dome shears when free (33 deg at p95; 37 before turns8 squared its turns)
  // The lock weighs as much as stretch (a soft constraint), and the figure averages a cell's corners.
  CHECK(b.shear_deg.p95 < 20 + 6);
  CHECK(b.shear_deg.p95 < a.shear_deg.p95 - 10);
  CHECK(b.strain_pct.p95 > a.strain_pct.p95 + 0.5);
}

namespace {

// The share of the cells within `near` columns of their rows' nearer turn, at the compiler's
// stitch positions (the start), sheared beyond `lock_deg` (the shear as predict() measures it:
// the mean over the corners of |90 deg - the angle between the weft and the warp side|).
double share_sheared_near_turns(const predict::Fabric& f, const Eigen::MatrixXd& X, int near, double lock_deg, int& cells) {
  int beyond = 0;
  cells = 0;
  for (const predict::Cell& c : f.cells) {
    int from_turn = f.warps;
    for (int v : {c.v[0], c.v[3]}) {
      const int r = f.nodes[static_cast<std::size_t>(v)].row;
      from_turn = std::min({from_turn, c.column - f.first_warp[static_cast<std::size_t>(r - 1)],
                            f.last_warp[static_cast<std::size_t>(r - 1)] - (c.column + 1)});
    }
    if (from_turn > near) continue;
    const auto P = [&](int k) { return Eigen::Vector3d(X.row(c.v[k]).transpose()); };
    double sum = 0;
    for (const auto& [corner, a, b] : {std::array{0, 1, 3}, std::array{1, 0, 2}, std::array{2, 3, 1}, std::array{3, 2, 0}}) {
      const Eigen::Vector3d u = P(a) - P(corner), w = P(b) - P(corner);
      sum += std::fabs(90.0 - std::acos(std::clamp(u.dot(w) / (u.norm() * w.norm()), -1.0, 1.0)) * 180.0 / M_PI);
    }
    ++cells;
    beyond += sum / 4 > lock_deg;
  }
  return cells ? double(beyond) / cells : 0.0;
}

}  // namespace

TEST_CASE("predict: at the start the dome's stitches next to its turns are within the shear lock", "[predict][shear][turns]") {
  // The rows the compiler lays cross the warps near square up to the turns (its strip optimisation
  // prices a rung's shear beyond 40 deg): a fabric woven to the surface need not shear beyond the
  // weave's 35 deg lock there (3.8 % of them are). Before (the attraction alone), rows slanted into their turns.
  const predict::Fabric f = predict::fabric_of(dome().program);
  const Eigen::MatrixXd X0 = predict::initial_from_samples(f, dome().samples);
  int near_cells = 0, all_cells = 0;
  const double near = share_sheared_near_turns(f, X0, 4, 35.0, near_cells);
  const double all = share_sheared_near_turns(f, X0, f.warps, 35.0, all_cells);
  INFO(near_cells << " cells within 4 columns of a turn, " << 100 * near << " % beyond 35 deg; all " << all_cells
                  << " cells: " << 100 * all << " %");
  REQUIRE(near_cells > 100);
  CHECK(near < 0.06);  // before: 17.8 % (9.8 % of all cells)
  CHECK(all < 0.05);
}

TEST_CASE("predict: each row's weft is one rope, laid to its @row length_mm in total", "[predict][rope]") {
  const predict::Fabric f = predict::fabric_of(wide_rows());
  const geom::Mesh plane = plane_100mm();
  predict::PredictOptions o;
  o.free_shape = false;
  o.lay.max_iterations = 400;
  const predict::Prediction p = predict::predict(f, plane, predict::initial_on_form(f, plane), o);
  REQUIRE(p.iterations < o.lay.max_iterations);  // converged: no node moved 1e-4 mm
  for (int r = 1; r <= f.rows; ++r) {
    double laid = 0;
    for (const predict::Segment& s : f.segments)
      if (s.thread == predict::Thread::weft && s.row == r) laid += (p.laid.row(s.a) - p.laid.row(s.b)).norm();
    INFO("row " << r << " laid " << laid);
    CHECK(std::fabs(laid - 10.0) < 0.01);
    // The row's strain is its rope's.
    CHECK(p.row_strain[static_cast<std::size_t>(r - 1)] == Approx(100 * std::fabs(laid / 10.0 - 1)).margin(1e-9));
  }
}

namespace {

// wide_rows() laid on plane_100mm() with a cap of 2000 iterations and the node-moved rule at 1e-7 mm.
struct WideRowsOnPlane {
  predict::Fabric f = predict::fabric_of(wide_rows());
  geom::Mesh plane = plane_100mm();
  predict::ClosestPoints form{plane.V, plane.F};
  predict::LayOptions o = [] {
    predict::LayOptions out;
    out.max_iterations = 2000;
    out.tolerance_mm = 1e-7;
    return out;
  }();
  predict::Laid lay() const { return predict::FabricSolver(f, &form, o).solve(predict::initial_on_form(f, plane)); }
};

}  // namespace

TEST_CASE("predict: the rope's lighter matrix converges sooner to the same fabric", "[predict][rope]") {
  WideRowsOnPlane w;
  const predict::Fabric& f = w.f;
  const predict::ClosestPoints& form = w.form;
  predict::LayOptions& o = w.o;
  o.method = predict::Method::anderson;  // the plain step's speed is what the lighter matrix changes
  o.rope_matrix = 1.0;
  const predict::Laid a = w.lay();
  o.rope_matrix = 0.2;
  const predict::Laid b = w.lay();
  REQUIRE(a.iterations < o.max_iterations);
  REQUIRE(b.iterations < o.max_iterations);
  INFO("iterations: matrix 1 " << a.iterations << ", matrix 0.2 " << b.iterations);
  CHECK((a.X - b.X).rowwise().norm().maxCoeff() < 1e-3);
  CHECK(b.iterations < a.iterations);
  // The energy is the same function for both matrices.
  CHECK(predict::FabricSolver(f, &form, o).energy(a.X) == Approx(a.energy).epsilon(1e-6));
}

TEST_CASE("predict: the gradient rule stops at the minimum, sooner for a looser tolerance", "[predict][solve]") {
  WideRowsOnPlane w;
  predict::LayOptions& o = w.o;
  o.method = predict::Method::anderson;
  const predict::Laid reference = w.lay();
  REQUIRE(reference.iterations < o.max_iterations);
  o.tolerance_mm = 0;  // the node-moved rule off: only the gradient's stops
  o.gradient_tol = 1e-8;
  const predict::Laid tight = w.lay();
  o.gradient_tol = 1e-2;
  const predict::Laid loose = w.lay();
  INFO("iterations: reference " << reference.iterations << ", 1e-8 " << tight.iterations << ", 1e-2 " << loose.iterations);
  CHECK(tight.iterations < o.max_iterations);
  CHECK(loose.iterations < tight.iterations);
  CHECK((tight.X - reference.X).rowwise().norm().maxCoeff() < 1e-3);
  CHECK(tight.energy <= loose.energy);
}

TEST_CASE("predict: a lay says whether its stopping rule or its cap ended it", "[predict][solve]") {
  // The figures of a lay its cap ended are where the fabric had got to, not where it comes to rest
  // (docs/predict.md, "How far the lay at 100 iterations is from its minimum"): the report says which.
  for (predict::Method method : {predict::Method::anderson, predict::Method::lbfgs}) {
    WideRowsOnPlane w;
    w.o.method = method;
    const predict::Laid rested = w.lay();
    INFO("method " << (method == predict::Method::anderson ? "anderson" : "lbfgs") << ", " << rested.iterations
                   << " iterations to rest");
    REQUIRE(rested.iterations < w.o.max_iterations);
    CHECK(rested.settled);
    w.o.max_iterations = std::max(1, rested.iterations / 2);
    const predict::Laid capped = w.lay();
    CHECK(capped.iterations == w.o.max_iterations);
    CHECK_FALSE(capped.settled);
  }
}

TEST_CASE("predict: the fabric's ordering is a permutation for any size, an empty fabric lays to nothing", "[predict][solve][ordering]") {
  // METIS divides by zero on an empty graph (SIGFPE): FabricOrdering must not hand it one.
  for (int n : {0, 1, 2, 7}) {
    Eigen::SparseMatrix<double> A(n, n);
    for (int i = 0; i < n; ++i) A.insert(i, i) = 1.0;  // isolated nodes: no edge in the graph
    if (n == 7) A.insert(6, 0) = A.insert(0, 6) = -0.5;
    A.makeCompressed();
    predict::FabricOrdering::PermutationType perm;
    predict::FabricOrdering()(A, perm);
    INFO("n = " << n);
    REQUIRE(perm.size() == n);
    std::vector<int> seen(static_cast<std::size_t>(n), 0);
    for (int i = 0; i < n; ++i) ++seen[static_cast<std::size_t>(perm.indices()(i))];
    CHECK(std::all_of(seen.begin(), seen.end(), [](int c) { return c == 1; }));
  }
  for (predict::Method method : {predict::Method::anderson, predict::Method::lbfgs}) {
    predict::LayOptions o;
    o.method = method;
    const predict::Laid laid = predict::FabricSolver(predict::Fabric{}, nullptr, o).solve(Eigen::MatrixXd(0, 3));
    CHECK(laid.X.rows() == 0);
  }
}

TEST_CASE("predict: the fabric's ordering is the same when two solvers are built at once", "[predict][solve][ordering]") {
  // METIS draws from one process-wide random state: predict() builds the free shape's solver on another
  // core while it builds the fabric's, and unguarded the two orders (so the laid bits) varied run to run.
  const int side = 70;  // a grid beyond METIS's switch to minimum degree, so that its matching draws
  std::vector<Eigen::Triplet<double>> t;
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) {
      const int v = y * side + x;
      t.emplace_back(v, v, 4.5);
      for (const int u : {x + 1 < side ? v + 1 : -1, y + 1 < side ? v + side : -1, x + 2 < side ? v + 2 : -1})
        if (u >= 0) {
          t.emplace_back(v, u, -1.0);
          t.emplace_back(u, v, -1.0);
        }
    }
  Eigen::SparseMatrix<double> A(side * side, side * side);
  A.setFromTriplets(t.begin(), t.end());
  predict::FabricOrdering::PermutationType reference;
  predict::FabricOrdering()(A, reference);
  int differ = 0;
  for (int round = 0; round < 6; ++round) {
    std::array<predict::FabricOrdering::PermutationType, 2> perm;
    std::latch start(2);
    auto order = [&](std::size_t k) {
      start.arrive_and_wait();
      predict::FabricOrdering()(A, perm[k]);
    };
    std::thread other(order, 1);
    order(0);
    other.join();
    for (const auto& p : perm) differ += p.indices() != reference.indices();
  }
  CHECK(differ == 0);
}

TEST_CASE("predict: the L-BFGS lay reaches the plane fabric's minimum, by either stopping rule", "[predict][solve][lbfgs]") {
  WideRowsOnPlane w;
  predict::LayOptions& o = w.o;
  const predict::Laid reference = w.lay();  // Anderson
  REQUIRE(reference.iterations < o.max_iterations);
  o.method = predict::Method::lbfgs;
  o.lbfgs_tol = 0;  // the node-moved rule (full steps) only
  const predict::Laid q = w.lay();
  INFO("iterations: Anderson " << reference.iterations << ", L-BFGS " << q.iterations);
  CHECK(q.iterations < o.max_iterations);
  CHECK((q.X - reference.X).rowwise().norm().maxCoeff() < 1e-3);
  // The energy rule (relative, over the last lbfgs_window iterations) stops it near the same point.
  o.tolerance_mm = 0;
  o.lbfgs_tol = 1e-9;
  const predict::Laid r = w.lay();
  CHECK(r.iterations < o.max_iterations);
  CHECK((r.X - reference.X).rowwise().norm().maxCoeff() < 1e-2);
}

TEST_CASE("predict: the L-BFGS lay takes the dome lower than Anderson at the same cap, the same bits on 1 or 4 threads", "[predict][solve][lbfgs]") {
  const predict::Fabric f = predict::fabric_of(dome().program);
  const predict::ClosestPoints form(dome().form.V, dome().form.F);
  const Eigen::MatrixXd X0 = predict::initial_from_samples(f, dome().samples);
  predict::LayOptions o;
  o.max_iterations = 40;
  o.lbfgs_tol = 0;
  const predict::Laid a = predict::FabricSolver(f, &form, o).solve(X0);  // Anderson
  o.method = predict::Method::lbfgs;
  const predict::FabricSolver solver(f, &form, o);
  auto on = [&](int threads) { return tbb::task_arena(threads).execute([&] { return solver.solve(X0); }); };
  const predict::Laid b = on(1), again = on(4);
  INFO("energy: start " << solver.energy(X0) << ", after 40 iterations Anderson " << a.energy << ", L-BFGS " << b.energy);
  CHECK(b.energy < 0.5 * solver.energy(X0));
  CHECK(b.energy < a.energy);  // measured 3.6 % below (2.22 against 2.30); without the sides' gradient 1.4 % above
  CHECK(b.X == again.X);
  CHECK(solver.energy(b.X) == Approx(b.energy).epsilon(1e-9));
}

namespace {
// Central differences of the solver's energy at X along `directions` random directions (seeded),
// against the gradient the L-BFGS lay takes.
void check_gradient(const predict::FabricSolver& solver, const Eigen::MatrixXd& X, unsigned seed, int directions) {
  const Eigen::MatrixXd G = solver.gradient(X);
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k < directions; ++k) {
    Eigen::MatrixXd D(X.rows(), 3);
    for (Eigen::Index i = 0; i < D.size(); ++i) D.data()[i] = n(rng);
    const double h = 1e-5;
    const double numeric = (solver.energy(X + h * D) - solver.energy(X - h * D)) / (2 * h);
    const double analytic = (G.array() * D.array()).sum();
    INFO("direction " << k << ": numeric " << numeric << ", analytic " << analytic);
    CHECK(analytic == Approx(numeric).epsilon(1e-3));
  }
}
}  // namespace

TEST_CASE("predict: the lay's gradient is the energy's, the shear targets' sides included", "[predict][solve][lbfgs]") {
  // Central differences of the energy along random directions, at a half-laid dome (sheared, the
  // rope and the lock active), against the gradient the L-BFGS lay takes.
  const predict::Fabric f = predict::fabric_of(dome().program);
  const predict::ClosestPoints form(dome().form.V, dome().form.F);
  predict::LayOptions o;
  o.max_iterations = 10;
  const predict::FabricSolver solver(f, &form, o);
  check_gradient(solver, solver.solve(predict::initial_from_samples(f, dome().samples)).X, 5, 3);
}

TEST_CASE("predict: the lay's gradient is the energy's without the rope, its share spring or the lock", "[predict][solve]") {
  // The local step takes each node pair's difference once (a weft segment and its share spring, a
  // cell's weak shear and its lock share it): with each term off the pairs are others, and a spring
  // read through the wrong pair would make the right-hand side disagree with the energy.
  const predict::Fabric f = predict::fabric_of(dome().program);
  const predict::ClosestPoints form(dome().form.V, dome().form.F);
  for (int variant = 0; variant < 3; ++variant) {
    predict::LayOptions o;
    o.max_iterations = 10;
    if (variant == 0) o.weights.weft_rope = false;
    if (variant == 1) o.weights.weft_share = 0;
    if (variant == 2) o.weights.lock_deg = 90;
    const predict::FabricSolver solver(f, &form, o);
    INFO("variant " << variant);
    check_gradient(solver, solver.solve(predict::initial_from_samples(f, dome().samples)).X, 7, 2);
  }
}

TEST_CASE("predict: the coarse-to-fine start lays the dome as well, the same bits twice", "[predict][solve][coarse]") {
  const predict::Fabric f = predict::fabric_of(dome().program);
  predict::PredictOptions o;
  o.free_shape = false;
  o.coarse_iterations = 40;
  o.lay.max_iterations = 40;
  const Eigen::MatrixXd X0 = predict::initial_from_samples(f, dome().samples);
  const predict::Prediction a = predict::predict(f, dome().form, X0, o), b = predict::predict(f, dome().form, X0, o);
  CHECK(a.laid == b.laid);
  o.coarse_iterations = 0;
  const predict::Prediction plain = predict::predict(f, dome().form, X0, o);
  CHECK(a.laid != plain.laid);  // the start is the coarse solve's
  INFO("strain p95 " << a.strain_pct.p95 << " (plain " << plain.strain_pct.p95 << "), coverage p95 " << a.coverage_mm.p95);
  CHECK(a.strain_pct.p95 < 1.2 * plain.strain_pct.p95);
  CHECK(a.coverage_mm.p95 < 1.0);
}

TEST_CASE("fabric: its edge is each row's outermost turns and the first and last rows, not a short row's turns",
          "[predict][fabric][edge]") {
  // Rows 1-2 and 4-5 weave warps 1-5; row 3 is short (warps 2-4): rows on both sides reach beyond its turns.
  std::string text = "@stitch width_mm=2 height_mm=1\nA\n";
  for (int r = 1; r <= 5; ++r) {
    const bool short_row = r == 3;
    text += "@row index=" + std::to_string(r) + " length_mm=" + (short_row ? "4" : "8") + " first=" + (short_row ? "2" : "1") +
            " last=" + (short_row ? "4" : "5") + "\n" + (r % 2 ? "B01010\n" : "B10101\n") + (short_row ? "C01110\n" : "C11111\n") +
            "D" + (r % 2 ? "1" : "0") + "\n";
  }
  const predict::Fabric f = predict::fabric_of(read(text + "E\n"));
  std::vector<std::pair<int, int>> edge;
  for (const int n : predict::edge_nodes(f)) edge.emplace_back(f.nodes[static_cast<std::size_t>(n)].row, f.nodes[static_cast<std::size_t>(n)].warp);
  const std::vector<std::pair<int, int>> expected = {{1, 1}, {1, 2}, {1, 3}, {1, 4}, {1, 5}, {2, 1}, {2, 5},
                                                     {4, 1}, {4, 5}, {5, 1}, {5, 2}, {5, 3}, {5, 4}, {5, 5}};
  CHECK(edge == expected);
}

TEST_CASE("predict: fitted onto the form, a fabric too small is stretched to the form's edge instead of sliding",
          "[predict][edge]") {
  // wide_rows() lays 10 mm of weft a row over 5 mm of warp; the form is a 14 x 7 mm plane.
  const predict::Fabric f = predict::fabric_of(wide_rows());
  geom::Mesh plane;
  plane.V = Eigen::MatrixXd(4, 3);
  plane.V << -7, -3.5, 0, 7, -3.5, 0, 7, 3.5, 0, -7, 3.5, 0;
  plane.F = Eigen::MatrixXi(2, 3);
  plane.F << 0, 1, 2, 0, 2, 3;
  predict::PredictOptions loose;
  loose.free_shape = false;
  loose.lay.max_iterations = 400;
  predict::PredictOptions fitted = loose;
  fitted.lay.weights.edge = 0.1;
  const Eigen::MatrixXd X0 = predict::initial_on_form(f, plane);
  const predict::Prediction a = predict::predict(f, plane, X0, loose);
  const predict::Prediction b = predict::predict(f, plane, X0, fitted);
  // The laid fabric's extent in x and y (the form's coverage samples are its four corners, which a
  // fabric pulled to the nearest point of the edge does not reach either way).
  auto extent = [](const Eigen::MatrixXd& X) { return Eigen::RowVector2d(X.col(0).maxCoeff() - X.col(0).minCoeff(), X.col(1).maxCoeff() - X.col(1).minCoeff()); };
  const Eigen::RowVector2d ea = extent(a.laid), eb = extent(b.laid);
  INFO("strain mean " << a.strain_pct.mean << " -> " << b.strain_pct.mean << ", extent " << ea << " -> " << eb);
  // Loose, the fabric lies at its rest lengths, 10 x 5 mm, and leaves the form's margins bare.
  CHECK(a.strain_pct.mean < 1);
  CHECK(ea.maxCoeff() < 10.5);
  // Fitted, its edge is pulled out towards the form's: the shortfall shows as strain.
  CHECK(b.strain_pct.mean > a.strain_pct.mean + 5);
  CHECK(eb.maxCoeff() > ea.maxCoeff() + 0.5);
  CHECK(eb.minCoeff() > ea.minCoeff() + 0.25);
  // Off by default: the default options lay it as `loose` does.
  CHECK(predict::Weights{}.edge == 0.0);
}

TEST_CASE("predict: the worst strain is located at its segment, in the warp whose releases were cut",
          "[predict][worst]") {
  const predict::Fabric f = predict::fabric_of(dome().program);
  const int j = f.warps / 2 + 3;
  const predict::Prediction p = run(cut_releases(dome().program, j), dome().samples);
  const predict::Worst& w = p.worst;
  CHECK(w.strain_pct == p.strain_pct.max);
  // The corrupted warp: a warp segment of warp j, between two of its picks in row order.
  CHECK(w.thread == predict::Thread::warp);
  CHECK(w.from.warp == j);
  CHECK(w.to.warp == j);
  CHECK(w.from.row < w.to.row);
  // That segment is laid at that strain, and its midpoint is where the report says.
  const int a = f.node(w.from.row, w.from.warp), b = f.node(w.to.row, w.to.warp);
  REQUIRE(a >= 0);
  REQUIRE(b >= 0);
  const predict::Fabric cut = predict::fabric_of(cut_releases(dome().program, j));
  const auto s = std::find_if(cut.segments.begin(), cut.segments.end(),
                              [&](const predict::Segment& x) { return x.a == a && x.b == b && x.thread == predict::Thread::warp; });
  REQUIRE(s != cut.segments.end());
  const double laid = (p.laid.row(a) - p.laid.row(b)).norm();
  CHECK(std::fabs(100.0 * std::fabs(laid / s->rest_mm - 1.0) - w.strain_pct) < 1e-9);
  CHECK((0.5 * (p.laid.row(a) + p.laid.row(b)).transpose() - w.strain_near).norm() < 1e-9);
  // On the dome as compiled the worst strain lies elsewhere.
  CHECK_FALSE((baseline().worst.thread == predict::Thread::warp && baseline().worst.from.warp == j));
}

TEST_CASE("predict: the worst strain says whether its segment is laid slack or stretched", "[predict][worst]") {
  const predict::Fabric f = predict::fabric_of(dome().program);
  const int j = f.warps / 2 + 3;
  // Releases cut: warp j is short for the form, its worst segment stretched.
  const predict::Prediction cut = run(cut_releases(dome().program, j), dome().samples);
  CHECK(cut.worst.from.warp == j);
  CHECK(cut.worst.strain_laid_mm > cut.worst.strain_rest_mm);
  CHECK(std::fabs(100.0 * (cut.worst.strain_laid_mm / cut.worst.strain_rest_mm - 1.0) - cut.worst.strain_pct) < 1e-9);
  // Warp j given 40 % more than its releases: too long for the form, its worst segment slack.
  predict::Fabric slack = f;
  for (predict::Segment& s : slack.segments)
    if (s.thread == predict::Thread::warp && s.warp == j) s.rest_mm *= 1.4;
  const predict::Prediction p = predict::predict(slack, dome().form, predict::initial_from_samples(slack, dome().samples));
  CHECK(p.worst.thread == predict::Thread::warp);
  CHECK(p.worst.from.warp == j);
  CHECK(p.worst.strain_laid_mm < p.worst.strain_rest_mm);
  CHECK(std::fabs(100.0 * (1.0 - p.worst.strain_laid_mm / p.worst.strain_rest_mm) - p.worst.strain_pct) < 1e-9);
}

TEST_CASE("predict: the worst coverage is located at the form's sample farthest from the fabric, beside its nearest pick",
          "[predict][worst]") {
  // wide_rows() laid on a 100 mm square: the fabric (about 10 x 5 mm) covers its middle only, so the
  // worst samples are the square's corners, and the pick beside each is a corner of the fabric.
  const predict::Fabric f = predict::fabric_of(wide_rows());
  const geom::Mesh plane = plane_100mm();
  predict::PredictOptions o;
  o.free_shape = false;
  const predict::Prediction p = predict::predict(f, plane, predict::initial_on_form(f, plane), o);
  const predict::Worst& w = p.worst;
  CHECK(w.coverage_mm == p.coverage_mm.max);
  CHECK(std::fabs(std::fabs(w.coverage_at.x()) - 50) < 1e-12);
  CHECK(std::fabs(std::fabs(w.coverage_at.y()) - 50) < 1e-12);
  // The pick: the fabric's node nearest to that corner, which is one of the fabric's corners.
  Eigen::Index nearest = 0;
  (p.laid.rowwise() - w.coverage_at.transpose()).rowwise().squaredNorm().minCoeff(&nearest);
  const predict::Node& n = f.nodes[static_cast<std::size_t>(nearest)];
  CHECK(w.coverage_pick.row == n.row);
  CHECK(w.coverage_pick.warp == n.warp);
  CHECK((w.coverage_pick.row == 1 || w.coverage_pick.row == 6));
  CHECK((w.coverage_pick.warp == 1 || w.coverage_pick.warp == 5));
  CHECK(w.coverage_pick_mm >= w.coverage_mm);
  CHECK(std::fabs(w.coverage_pick_mm - (p.laid.row(nearest).transpose() - w.coverage_at).norm()) < 1e-9);
  // The JSON carries both.
  const nlohmann::ordered_json j = predict::to_json(p);
  CHECK(j["worst"]["coverage"]["pick"]["row"] == w.coverage_pick.row);
  CHECK(j["worst"]["strain"]["thread"] == (w.thread == predict::Thread::warp ? "warp" : "weft"));
}

TEST_CASE("predict: a strained warp's floats that release one stitch height in every row are named",
          "[predict][warnings][floats]") {
  // Five warps, ten rows on a plane; rows 4-7 turn at warp 4, so warp 5 floats there. `hold` holds
  // warp 5 in the listed rows (down); holding it in rows 9 and 10, where it has picks, sews them
  // together and leaves warp 5 laid longer than its rest.
  auto program = [](std::vector<int> hold) {
    std::string text = "@stitch width_mm=2 height_mm=1\nA\n";
    for (int r = 1; r <= 10; ++r) {
      const bool floats = r >= 4 && r <= 7;
      const bool held = std::find(hold.begin(), hold.end(), r) != hold.end();
      std::string b = r % 2 ? "01010" : "10101", c = "11111";
      if (held) b[4] = c[4] = '0';
      text += "@row index=" + std::to_string(r) + (floats ? " length_mm=6 first=1 last=4\n" : " length_mm=8 first=1 last=5\n") +
              "B" + b + "\nC" + c + "\nD" + (r % 2 ? "1" : "0") + "\n";
    }
    return read(text + "E\n");
  };
  predict::PredictOptions o;
  o.free_shape = false;
  o.warn_strain_pct = 1e-9;  // name every warp that is strained at all
  const geom::Mesh plane = plane_100mm();
  auto message = [&](const wcode::Program& job, int j) {
    const predict::Fabric f = predict::fabric_of(job);
    const predict::Prediction p = predict::predict(f, plane, predict::initial_on_form(f, plane), o);
    for (const predict::Warning& w : p.warnings)
      if (w.warp == j) return w.message;
    return std::string("(no warning)");
  };
  const std::string full = message(program({9, 10}), 5);
  INFO(full);
  CHECK_THAT(full, Catch::StartsWith("warp 5 is strained"));
  CHECK_THAT(full, Catch::Contains("it floats over rows 4-7 releasing one stitch height in every row"));
  // Held in one of the float's rows, the float does not release in every row: not named.
  const std::string short_of_it = message(program({5, 9, 10}), 5);
  INFO(short_of_it);
  CHECK_THAT(short_of_it, Catch::StartsWith("warp 5 is strained"));
  CHECK_THAT(short_of_it, !Catch::Contains("floats over"));
  // A warp without a float is named without it.
  const std::string plain = message(program({9, 10}), 1);
  CHECK_THAT(plain, Catch::StartsWith("warp 1 is strained"));
  CHECK_THAT(plain, !Catch::Contains("floats over"));
}

TEST_CASE("predict: a straight float is laid at its rest, however far its picks lie apart", "[predict][solve][floats]") {
  // Five warps, 36 rows on a plane; rows 4-33 turn at warp 3, so warps 4 and 5 float over 30 rows
  // (rest 31 s_h from the pick of row 3 to that of row 34), beside picks one s_h apart. The bending
  // term x_a - 2 x_b + x_c over the picks of rows 2, 3 and 34 is 29 s_h on the straight warp and
  // pulled the float short (docs/predict.md, "The darts' floats laid short").
  const predict::Fabric f = predict::fabric_of(read(floating_warps_wcode()));
  const geom::Mesh plane = plane_100mm();
  const predict::ClosestPoints form(plane.V, plane.F);
  predict::LayOptions o;
  o.max_iterations = 2000;
  o.tolerance_mm = 1e-7;
  const predict::Laid laid = predict::FabricSolver(f, &form, o).solve(predict::initial_on_form(f, plane));
  REQUIRE(laid.iterations < o.max_iterations);
  int floats = 0;
  for (const predict::Segment& s : f.segments)
    if (s.thread == predict::Thread::warp && s.rest_mm > 10) {
      ++floats;
      const double length = (laid.X.row(s.a) - laid.X.row(s.b)).norm();
      INFO("warp " << s.warp << ": float rest " << s.rest_mm << " mm, laid " << length << " mm");
      CHECK(s.rest_mm == Approx(31.0));
      CHECK(rel(length, s.rest_mm) < 0.002);
    }
  CHECK(floats == 2);
}

TEST_CASE("predict: rests from the start replace only the segments named, and the document says it is a diagnosis",
          "[predict][rests]") {
  // Five warps, 36 rows; rows 4-33 turn at warp 3, so warps 4 and 5 float over 30 rows (rest 31 s_h).
  // The start puts every pick at (2.2 (j - 1), r - 1) mm, rows 34-36 9 mm higher: the floats' picks
  // 40 mm apart, the weft 2.2 mm a column against the W-code's 2 mm.
  const predict::Fabric f = predict::fabric_of(read(floating_warps_wcode()));
  Eigen::MatrixXd X(static_cast<Eigen::Index>(f.nodes.size()), 3);
  for (std::size_t i = 0; i < f.nodes.size(); ++i)
    X.row(static_cast<Eigen::Index>(i)) << 2.2 * (f.nodes[i].warp - 1), f.nodes[i].row - 1 + (f.nodes[i].row >= 34 ? 9.0 : 0.0), 0.0;
  auto start_length = [&](const predict::Segment& s) { return (X.row(s.a) - X.row(s.b)).norm(); };
  auto is_float = [&](const predict::Segment& s) { return s.thread == predict::Thread::warp && s.rest_mm > 10; };
  for (const predict::Rests which : {predict::Rests::wcode, predict::Rests::floats, predict::Rests::warp, predict::Rests::weft,
                                     predict::Rests::all}) {
    INFO(predict::rests_name(which));
    const predict::Fabric g = predict::rests_from(f, X, which);
    REQUIRE(g.segments.size() == f.segments.size());
    const bool warp = which == predict::Rests::warp || which == predict::Rests::all;
    const bool weft = which == predict::Rests::weft || which == predict::Rests::all;
    for (std::size_t k = 0; k < f.segments.size(); ++k) {
      const predict::Segment& s = f.segments[k];
      const bool named = s.thread == predict::Thread::weft ? weft : warp || (which == predict::Rests::floats && is_float(s));
      INFO("segment " << k << (s.thread == predict::Thread::warp ? " warp " : " weft ") << s.warp << " row " << s.row);
      CHECK(g.segments[k].rest_mm == Approx(named ? start_length(s) : s.rest_mm));
    }
    // The floats' start is 40 mm, the W-code's 31; a row's length follows its weft.
    int floats = 0;
    for (const predict::Segment& s : g.segments)
      if (s.thread == predict::Thread::warp && f.segments[static_cast<std::size_t>(&s - g.segments.data())].rest_mm > 10) {
        ++floats;
        CHECK(s.rest_mm == Approx(which == predict::Rests::floats || warp ? 40.0 : 31.0));
      }
    CHECK(floats == 2);
    CHECK(g.row_length_mm.front() == Approx(weft ? 8.8 : 8.0));
    CHECK(g.row_length_mm[4] == Approx(weft ? 4.4 : 4.0));
    // The cells' rest sides follow their segments: column 3 from row 3 to row 34 has warp 3's 31 picks
    // (40 mm at the start, 9 of them between rows 33 and 34) and warp 4's float.
    int cells = 0;
    for (const predict::Cell& c : g.cells) {
      if (c.row == 1 && c.column == 1) CHECK(c.rest_width_mm == Approx(weft ? 2.2 : 2.0));
      if (c.row == 3 && c.column == 3) {
        ++cells;
        CHECK(c.rest_height_mm == Approx(warp ? 40.0 : which == predict::Rests::floats ? 35.5 : 31.0));
      }
    }
    CHECK(cells == 1);
  }
  // Laid from that start with every warp rest from it, the floats keep their 40 mm; with the W-code's
  // the top comes back to 31 mm.
  const geom::Mesh plane = plane_100mm();
  predict::PredictOptions o;
  o.free_shape = false;
  o.lay.max_iterations = 2000;
  o.lay.tolerance_mm = 1e-7;
  auto laid_float = [&](const predict::Prediction& p) {
    for (const predict::Segment& s : f.segments)
      if (is_float(s)) return (p.laid.row(s.a) - p.laid.row(s.b)).norm();
    return 0.0;
  };
  const predict::Prediction wcode = predict::predict(f, plane, X, o);
  o.rests = predict::Rests::warp;
  const predict::Prediction warp = predict::predict(f, plane, X, o);
  CHECK(laid_float(wcode) == Approx(31.0).epsilon(0.01));
  CHECK(laid_float(warp) == Approx(40.0).epsilon(0.01));
  CHECK(warp.rests == predict::Rests::warp);
  CHECK(predict::to_json(warp)["rests_from_start"] == "warp");
  CHECK_FALSE(predict::to_json(wcode).contains("rests_from_start"));
}

TEST_CASE("predict: clipped floats are left out of the fabric, and a float short of its rows no longer pulls",
          "[predict][floats][clip]") {
  // Five warps, 36 rows on a plane; rows 4-33 turn at warp 3, so warps 4 and 5 float over 30 rows,
  // releasing only in every third of them: 11 mm of warp for picks 31 rows apart, beside warps 1-3
  // woven at 1 mm a row. One more warp segment across two rows, warp 3's between rows 1 and 3 (held
  // in row 2: one release), is not a float.
  std::string text = "@stitch width_mm=2 height_mm=1\nA\n";
  for (int r = 1; r <= 36; ++r) {
    const bool floats = r >= 4 && r <= 33;
    std::string b = r % 2 ? "01010" : "10101", c = "11111";
    if (floats) b[3] = b[4] = '0';
    if (floats && r % 3 != 0) c[3] = c[4] = '0';
    if (r == 2) b[2] = c[2] = '0';
    text += "@row index=" + std::to_string(r) + (floats ? " length_mm=4 first=1 last=3\n" : " length_mm=8 first=1 last=5\n") +
            "B" + b + "\nC" + c + "\nD" + (r % 2 ? "1" : "0") + "\n";
  }
  const predict::Fabric f = predict::fabric_of(read(text + "E\n"));
  const predict::Fabric g = predict::without_floats(f);
  int floats = 0;
  for (const predict::Segment& s : f.segments)
    if (s.thread == predict::Thread::warp && f.nodes[static_cast<std::size_t>(s.b)].row - f.nodes[static_cast<std::size_t>(s.a)].row >= 2) {
      INFO("warp " << s.warp << " rows " << f.nodes[static_cast<std::size_t>(s.a)].row << "-" << f.nodes[static_cast<std::size_t>(s.b)].row);
      const bool kept = std::any_of(g.segments.begin(), g.segments.end(), [&](const predict::Segment& t) { return t.a == s.a && t.b == s.b; });
      CHECK(kept == (s.rest_mm < 1.5));
      floats += !kept;
    }
  CHECK(floats == 2);
  CHECK(g.segments.size() == f.segments.size() - 2);
  CHECK(g.cells.size() == f.cells.size());
  CHECK(g.nodes.size() == f.nodes.size());
  Eigen::MatrixXd X(static_cast<Eigen::Index>(f.nodes.size()), 3);
  for (std::size_t i = 0; i < f.nodes.size(); ++i)
    X.row(static_cast<Eigen::Index>(i)) << 2.0 * (f.nodes[i].warp - 1), f.nodes[i].row - 1, 0.0;
  predict::PredictOptions o;
  o.free_shape = false;
  const predict::Prediction held = predict::predict(f, plane_100mm(), X, o);
  o.clip_floats = true;
  const predict::Prediction clipped = predict::predict(f, plane_100mm(), X, o);
  INFO("strain max " << held.strain_pct.max << " % held by the floats, " << clipped.strain_pct.max << " % clipped");
  CHECK(held.strain_pct.max > 5);
  CHECK(clipped.strain_pct.max < 1);
  CHECK(clipped.floats_clipped == 2);
  CHECK(predict::to_json(clipped)["floats_clipped"] == 2);
  CHECK_FALSE(predict::to_json(held).contains("floats_clipped"));
  // With the warp's rests from the start too, the floats clipped are still the W-code's: warp 3's
  // segment held in row 2 (1 mm of release, 2 mm apart at the start) is not one of them.
  o.rests = predict::Rests::warp;
  const predict::Prediction both = predict::predict(f, plane_100mm(), X, o);
  CHECK(both.floats_clipped == 2);
  CHECK(both.rests == predict::Rests::warp);
}

TEST_CASE("predict: a float whose rows repeat C has their releases as its rest", "[predict][fabric][floats][releases]") {
  // Five warps, 36 rows; rows 4-33 turn at warp 3, so warps 4 and 5 float over 30 rows. With one C a
  // row the float's rest is 31 s_h; with a second C line releasing warps 4 and 5 in its rows, 61 s_h
  // (docs/wcode.md, "Rows with more than one C"). The start puts the float's picks 61 mm apart (rows
  // 34-36 30 mm higher): one C line leaves the float short (strain 97 %), two fit it (strain 0).
  for (const int c_lines : {1, 2}) {
    INFO(c_lines << " C line(s) in the float's rows");
    const predict::Fabric f = predict::fabric_of(read(floating_warps_wcode(c_lines)));
    Eigen::MatrixXd X(static_cast<Eigen::Index>(f.nodes.size()), 3);
    for (std::size_t i = 0; i < f.nodes.size(); ++i)
      X.row(static_cast<Eigen::Index>(i)) << 2.0 * (f.nodes[i].warp - 1), f.nodes[i].row - 1 + (f.nodes[i].row >= 34 ? 30.0 : 0.0), 0.0;
    int floats = 0;
    for (const predict::Segment& s : f.segments) {
      if (s.thread != predict::Thread::warp) continue;
      if (s.warp <= 3) {
        CHECK(s.rest_mm == Approx(1.0));  // the woven warps release one s_h a row either way
        continue;
      }
      if (s.rest_mm <= 10) continue;
      ++floats;
      const double strain = (X.row(s.a) - X.row(s.b)).norm() / s.rest_mm - 1;
      CHECK(s.rest_mm == Approx(c_lines == 1 ? 31.0 : 61.0));
      CHECK(strain == Approx(c_lines == 1 ? 30.0 / 31.0 : 0.0).margin(1e-9));
    }
    CHECK(floats == 2);
  }
  // The flat control keeps one C line a row: the same fabric either way.
  std::string two = "@stitch width_mm=2 height_mm=1\nA\n@row index=1 length_mm=8\nB01\nC11\nC01\nD1\n@row index=2 length_mm=8\nB10\nC11\nD0\nE\n";
  const wcode::Program flat = predict::flat_woven(read(two));
  CHECK(wcode::rows_of(flat).front().releases.size() == 1);
}

TEST_CASE("predict: the start puts a pick without a sample on its warp between its sampled picks, beside a float too",
          "[predict][initial][floats]") {
  // Warps 4 and 5 float over rows 4-33 (no picks there). The stitch samples miss warp 3 in rows
  // 10-20 and warp 4 in rows 1-2 (a knitting row's faces elsewhere): those picks start interpolated
  // along their warp (extrapolated past its first sample), on the plane where the stitches would be,
  // so each within s_w of its row neighbour (docs/predict.md, "The picks that seemed to start far
  // from their rows: they do not").
  const predict::Fabric f = predict::fabric_of(read(floating_warps_wcode()));
  auto on_plane = [](int row, int warp) { return Eigen::Vector3d(2.0 * (warp - 1), row - 1, 0.0); };
  auto unsampled = [](const predict::Node& n) { return (n.warp == 3 && n.row >= 10 && n.row <= 20) || (n.warp == 4 && n.row <= 2); };
  std::vector<predict::NodeSample> samples;
  for (const predict::Node& n : f.nodes)
    if (!unsampled(n)) samples.push_back({n.row, n.warp, on_plane(n.row, n.warp)});
  const Eigen::MatrixXd X = predict::initial_from_samples(f, samples);
  int missing = 0;
  for (const predict::Node& n : f.nodes) {
    INFO("row " << n.row << " warp " << n.warp);
    const Eigen::Vector3d x = X.row(f.node(n.row, n.warp)).transpose();
    CHECK((x - on_plane(n.row, n.warp)).norm() < 1e-9);
    if (n.warp > 1) CHECK((x - X.row(f.node(n.row, n.warp - 1)).transpose()).norm() <= f.stitch_width_mm + 1e-9);
    missing += unsampled(n);
  }
  CHECK(missing == 13);
}
