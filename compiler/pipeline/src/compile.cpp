// `weave compile` as a list of stages per piece: shape, fit to the machine, job info, W-code, report; then the outputs, all or nothing.
#include "weave/pipeline/compile.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <system_error>
#include <thread>

#include <fmt/core.h>
#include <tbb/parallel_invoke.h>

#include "weave/compiler/length_control.hpp"
#include "weave/diag/atomic_file.hpp"
#include "weave/diag/numbers.hpp"
#include "weave/diag/suggest.hpp"
#include "weave/exports/page.hpp"
#include "weave/pipeline/fit_to_machine.hpp"
#include "piece_exports.hpp"
#include "weave/pipeline/job_info.hpp"
#include "weave/pipeline/prediction.hpp"
#include "weave/pipeline/report.hpp"
#include "weave/pipeline/shape.hpp"
#include "weave/wcode/knit_text.hpp"
#include "weave/wcode/make_program.hpp"
#include "weave/wcode/map_image.hpp"
#include "weave/wcode/wcode_writer.hpp"

namespace fs = std::filesystem;

namespace weave::pipeline {

using diag::Diagnostic;
using diag::Diagnostics;
using diag::Location;
using diag::Severity;
using diag::UserError;

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct Made {
  PieceOutput out;
  std::string wcode, knit, report, png, lengths_png, predicted_ply, strain_png;
  exports::Files exports;  // .wif, .jacquard.png, .html
  std::unique_ptr<exports::PageInput> page_input;  // what the page was made from, freed beside the flush
  std::string prediction_bug;  // the prediction's internal error ("" when none)
};

// The warp on the source for surfaces (smallest |distance|), the middle one for charts.
int center_warp(const Shape& shape, int warps) {
  int center = (warps + 1) / 2;
  if (static_cast<int>(shape.warps.size()) != warps) return center;
  double best = 1e300;
  for (int j = 1; j <= warps; ++j)
    if (std::fabs(shape.warps[static_cast<std::size_t>(j - 1)].distance_mm) < best) {
      best = std::fabs(shape.warps[static_cast<std::size_t>(j - 1)].distance_mm);
      center = j;
    }
  return center;
}

Made compile_piece(const Recipe& r, const Piece& p, const CompileOptions& o, Diagnostics& warnings) {
  const Machine& machine = r.machine_of(p);
  Shape shape = make_shape(p, machine, o.debug_dir, o.dump_after, warnings);
  std::vector<geom::PassTiming>& timings = shape.timings;

  auto t0 = Clock::now();
  wcode::WeavingMap weaving = shape.weaving.rows() > 0 ? std::move(shape.weaving) : wcode::build_weaving_map(shape.map);
  timings.push_back({"weaving_map", ms_since(t0)});
  const int warps = weaving.cols();
  const int rows = weaving.rows();
  fit_warps(p.name, warps, machine, shape.where, "", p.surface ? "" : " (the chart is too wide)");
  fit_rows(p.name, rows, machine, shape.where);

  const int center = center_warp(shape, warps);
  std::vector<std::string> warp_materials = lang::assign_warp_materials(p, warps, center);
  wcode::JobInfo job = job_info(r, p, machine, weaving, warp_materials, shape.row_weft_mm, shape.row_turns);

  t0 = Clock::now();
  // The W-code (program and text), the chart text and the pictures (the piece's, and the page's
  // when drawn at another cell size) are independent: on both cores. `wcode` times the W-code's
  // task, `outputs` the whole stage.
  wcode::Program program;
  Made made;
  double wcode_ms = 0;
  MadePictures pictures;
  pictures.weaving = &weaving;
  const bool page_redraws = !wcode::same_map_picture(rows, warps, exports::kPagePictures);
  tbb::parallel_invoke([&] {
                         const auto w0 = Clock::now();
                         program = wcode::make_program(weaving, job);
                         made.wcode = wcode::write_wcode(program);
                         wcode_ms = ms_since(w0);
                       },
                       [&] { made.png = wcode::weaving_map_png(weaving); },
                       [&] { pictures.page_knit_png = wcode::knit_map_png(shape.map, exports::kPagePictures); },
                       [&] {
                         if (page_redraws) pictures.page_weaving_png = wcode::weaving_map_png(weaving, exports::kPagePictures);
                       },
                       [&] { made.knit = wcode::write_knit(shape.map, fmt::format("piece {} from {}", p.name, r.path)); });
  pictures.weaving_png = made.png;
  made.lengths_png = std::move(shape.lengths_png);
  timings.push_back({"wcode", wcode_ms});
  timings.push_back({"outputs", ms_since(t0)});

  // The prediction: this W-code's fabric laid on the piece's own surface, from the stitch
  // mesh's positions, and the same piece woven flat as the control.
  std::optional<CompilePrediction> predicted;
  if (o.predict && p.surface && shape.stitch_mesh) {
    predicted = predict_for_compile(p, program, stitch_samples(*shape.stitch_mesh), shape.where, warnings,
                                    memory_budget_bytes());
    timings.insert(timings.end(), predicted->timings.begin(), predicted->timings.end());
    made.predicted_ply = std::move(predicted->ply);
    made.strain_png = std::move(predicted->strain_png);
  }

  // Woven stitches per warp: for surfaces what the weaving map above weaves (the pipeline's
  // length control counts it); for charts releases while the warp bounds a stitch.
  // `released` counts every C bit, the set-up row and floats included: what the beam pays out.
  std::vector<compiler::WarpResult> woven = shape.warps;
  if (static_cast<int>(woven.size()) != warps) {
    std::vector<double> distances, zero(static_cast<std::size_t>(warps), 0.0);
    for (int j = 1; j <= warps; ++j) distances.push_back((j - center) * p.stitch_width_mm);
    woven = compiler::length_control(shape.map, zero, distances, p.stitch_height_mm, shape.where).warps;
    for (auto& w : woven) w.length_mm = w.mapped_length_mm;  // a chart demands what it maps
  }
  WEAVE_ASSERT(static_cast<int>(woven.size()) == warps, "one length-control result per warp");

  PieceReport rep;
  rep.piece = p.name;
  rep.recipe = r.path;
  if (p.surface)
    rep.surface = p.surface->function;
  else
    rep.knitmap = p.knitmap;
  rep.machine = machine;
  rep.warp_threads = warps;
  rep.weft_rows = rows;
  rep.stitch_width_mm = p.stitch_width_mm;
  rep.stitch_height_mm = p.stitch_height_mm;
  for (int j = 1; j <= warps; ++j) {
    const auto k = static_cast<std::size_t>(j - 1);
    int released = 0;
    for (int i = 1; i <= rows; ++i) released += weaving.releases(i, j);  // every C line's bit
    rep.warps.push_back({woven[k], warp_materials[k], released, released * p.stitch_height_mm});
  }
  rep.center_warp = center;
  rep.weft_material = p.weft;
  rep.row_lengths_mm = job.row_weft_length_mm;
  for (const auto& in : p.inlays)
    for (int row : in.after_rows) rep.inlays.push_back({in.material, row});
  std::set<std::string> used(warp_materials.begin(), warp_materials.end());
  used.insert(p.weft);
  for (const auto& in : p.inlays) used.insert(in.material);
  for (const auto& name : used) rep.materials.emplace(name, r.material(name));
  rep.timings = timings;
  rep.stats = shape.stats;
  rep.source = std::move(shape.source);
  rep.choice = std::move(shape.choice);
  rep.darts = std::move(shape.darts);
  // The machine time as the runtime's simulator pays it: a B like the one before (the
  // solenoids start released) costs no solenoid time, a C without a bit no beam time, each
  // further C line of a row (WeavingMap::row_releases) one more s_h of beam time.
  std::vector<hal::Profile::Row> motion;
  std::vector<bool> lifted(static_cast<std::size_t>(warps), false);
  for (int i = 1; i <= rows; ++i) {
    hal::Profile::Row row{false, weaving.row_releases(i)};
    for (int j = 1; j <= warps; ++j) {
      const bool lift = weaving.at(i, j) == wcode::Weave::magenta;
      row.new_lift = row.new_lift || lift != lifted[static_cast<std::size_t>(j - 1)];
      lifted[static_cast<std::size_t>(j - 1)] = lift;
    }
    motion.push_back(row);
  }
  rep.estimated_weaving_min =
      profile_of(machine).estimate_s(motion, static_cast<int>(job.inlays.size()), p.stitch_height_mm) / 60.0;

  made.out.piece = p.name;
  made.out.warp_threads = warps;
  made.out.weft_rows = rows;
  made.out.weaving_minutes = rep.estimated_weaving_min;
  made.out.report = to_json(rep);
  if (predicted && (predicted->error.empty() || predicted->internal)) made.out.report["prediction"] = std::move(predicted->json);
  if (predicted && !predicted->error.empty() && !predicted->internal) made.out.report["prediction_error"] = predicted->error;
  if (predicted && predicted->internal) made.prediction_bug = predicted->error;
  diag::tidy_numbers(made.out.report);
  made.report = made.out.report.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
  made.exports = piece_exports(program, shape.map, std::move(shape.stitch_mesh), made.out.report,
                               p.name + ".report.json", pictures,
                               predicted ? std::move(predicted->page) : std::nullopt, &made.page_input);
  made.out.knit_map = std::move(shape.map);
  made.out.weaving_map = std::move(weaving);
  return made;
}

// The files of one piece, in PieceOutput::files order, each with its bytes in `m` (null
// when judging the paths before compiling). Charts have no lengths plot.
std::vector<std::pair<std::string, std::string*>> piece_files(const std::string& output_dir, const Piece& p, Made* m) {
  const std::string base = (fs::path(output_dir) / p.name).string();
  const exports::Paths ex = exports::paths_beside(base);
  std::vector<std::pair<std::string, std::string*>> out{
      {base + ".wcode", m ? &m->wcode : nullptr},         {base + ".knit", m ? &m->knit : nullptr},
      {base + ".report.json", m ? &m->report : nullptr},  {base + ".png", m ? &m->png : nullptr},
      {base + ".lengths.png", m ? &m->lengths_png : nullptr}, {ex.wif, m ? &m->exports.wif : nullptr},
      {ex.jacquard_png, m ? &m->exports.jacquard_png : nullptr}, {ex.html, m ? &m->exports.html : nullptr},
      {base + ".predicted.ply", m ? &m->predicted_ply : nullptr}, {base + ".strain.png", m ? &m->strain_png : nullptr}};
  if (!p.knitmap.empty()) {
    out.pop_back();
    out.pop_back();
    out.erase(out.begin() + 4);
  }
  return out;
}

}  // namespace

CompileResult compile(const Recipe& recipe, const CompileOptions& options, bool write) {
  CompileResult result;
  result.warnings = recipe.warnings;
  std::vector<const Piece*> todo;
  if (!options.piece.empty()) {
    const Piece* p = recipe.find_piece(options.piece);
    if (!p) {
      std::vector<std::string> names;
      std::string list;
      for (const auto& q : recipe.pieces) {
        names.push_back(q.name);
        list += (list.empty() ? "" : ", ") + q.name;
      }
      std::string hint = diag::did_you_mean(options.piece, names);
      throw UserError(Diagnostic::at(
          Severity::error, Location{recipe.path, 0, 0},
          fmt::format("no piece `{}` in this recipe{}{}", options.piece,
                      list.empty() ? std::string(" (it has no pieces)") : "; its pieces are " + list,
                      hint.empty() ? std::string() : fmt::format("; did you mean `{}`?", hint))));
    }
    todo.push_back(p);
  } else {
    for (const auto& p : recipe.pieces) todo.push_back(&p);
  }
  if (todo.empty())
    throw UserError(Diagnostic::at(Severity::error, Location{recipe.path, 1, 0},
                                   "this recipe has no pieces to compile: add `piece NAME { ... }`"));

  // The geometry and compiler layers locate their diagnostics (a Location into the recipe
  // or an imported file) but never hold its text: give every such diagnostic its source
  // line and caret here, in one place, from the files the front end loaded.
  // Every output path is judged before the geometry runs: a folder in the way fails now.
  if (write)
    for (const Piece* p : todo)
      for (const auto& [path, bytes] : piece_files(options.output_dir, *p, nullptr)) diag::check_output_path(path, true);

  std::vector<Made> made;
  try {
    for (const Piece* p : todo) made.push_back(compile_piece(recipe, *p, options, result.warnings));
  } catch (const UserError& e) {
    Diagnostics diags = e.diagnostics();
    diag::add_snippets(diags, recipe.sources);
    throw UserError(std::move(diags));
  }
  diag::add_snippets(result.warnings, recipe.sources);

  // All or nothing: every file of every piece is staged beside its target (creating the
  // output folder when missing), and only then renamed into place.
  diag::OutputFiles files(/*create_folders=*/true);
  std::string bugs;  // the predictions' internal errors, reported once every output is written
  for (std::size_t k = 0; k < made.size(); ++k) {
    Made& m = made[k];
    if (!m.prediction_bug.empty())
      bugs += fmt::format("{}piece {}: the shape prediction failed: {}", bugs.empty() ? "" : "; ", todo[k]->name, m.prediction_bug);
    for (const auto& [path, bytes] : piece_files(options.output_dir, *todo[k], &m)) {
      if (bytes->empty()) continue;
      if (write) files.stage(path, *bytes);
      m.out.files.push_back(path);
      m.out.contents.push_back(std::move(*bytes));  // staged already: the result keeps the bytes, no copy
    }
    result.pieces.push_back(std::move(m.out));
  }
  // While the disk flushes, the pages' inputs are freed and the caller's own work done, on a
  // thread of their own (bench/notes.md, issue 23 stops 29 and 34).
  std::vector<std::unique_ptr<exports::PageInput>> page_inputs;
  for (Made& m : made) page_inputs.push_back(std::move(m.page_input));
  std::thread beside;
  if (write) try {
      beside = std::thread([&page_inputs, &options] {
        page_inputs.clear();
        if (options.while_flushing) options.while_flushing();
      });
    } catch (const std::system_error&) {
      // No thread to be had: the pages' inputs are freed on return, the caller's work beside
      // the flush left undone (it is never needed).
    }
  try {
    if (write) files.commit();
  } catch (...) {
    if (beside.joinable()) beside.join();
    throw;
  }
  if (beside.joinable()) beside.join();
  if (!bugs.empty())
    throw PredictionInternalError(
        bugs + "; the W-code and the other outputs are written; `--no-predict` skips the prediction", std::move(result));
  return result;
}

}  // namespace weave::pipeline
