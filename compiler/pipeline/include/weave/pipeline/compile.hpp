// `weave compile` as a library: typed recipe -> surface pipeline or chart -> W-code, chart, report, picture.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "weave/diag/diagnostics.hpp"

#include "weave/pipeline/shape.hpp"
#include "weave/lang/recipe.hpp"
#include "weave/wcode/knit_map.hpp"
#include "weave/wcode/weaving_map.hpp"

namespace weave::pipeline {

using lang::Machine;
using lang::Piece;
using lang::Recipe;

struct CompileOptions {
  std::string output_dir = ".";  ///< created when missing
  std::string piece;             ///< compile only this piece ("" = every piece)
  std::string debug_dir;         ///< handed to the surface pipeline (SurfaceJob::debug_dir)
  std::string dump_after;        ///< SurfaceJob::dump_after
  bool predict = false;          ///< surfaces: predict the fabric on its form (report `prediction`, <piece>.predicted.ply,
                                 ///< .strain.png). Off here, for programs that compile often (watch, the Python module);
                                 ///< `weave compile` turns it on (docs/predict.md, "On by default")
  /// When set (and writing), run on a thread of its own while the outputs are flushed to disk
  /// (a wait on the disk, not on a core), after the pages' inputs are freed on that thread;
  /// compile() returns after both. The CLI hands the freed memory back here, so that the
  /// process's exit has less to unmap.
  std::function<void()> while_flushing;
};

/// What was made for one piece.
struct PieceOutput {
  std::string piece;
  std::vector<std::string> files;  ///< .wcode, .knit, .report.json, .png, [.lengths.png], .wif, .jacquard.png, .html, [.predicted.ply, .strain.png] (in that order)
  std::vector<std::string> contents;  ///< the bytes of each of `files`, same order: what was (write = false: would be) written
  wcode::KnitMap knit_map;        ///< K, N rows x M columns: what .knit holds
  wcode::WeavingMap weaving_map;  ///< W, N + 1 rows x M + 1 warps: what the W-code weaves
  int warp_threads = 0;            ///< M + 1
  int weft_rows = 0;               ///< N + 1
  double weaving_minutes = 0;      ///< the machine's estimate
  nlohmann::ordered_json report;
};

struct CompileResult {
  diag::Diagnostics warnings;  ///< front end and pipeline warnings
  std::vector<PieceOutput> pieces;
};

/// What compile() throws when a piece's shape prediction met an internal error (a bug), after
/// writing every output (the report's `prediction` is `{"error": ...}` there): what() names the
/// piece and the error and says "the W-code and the other outputs are written; `--no-predict`
/// skips the prediction"; `result` is what compile() would have returned. Exit code 3.
class PredictionInternalError : public diag::InternalError {
 public:
  PredictionInternalError(const std::string& what, CompileResult made) : diag::InternalError(what), result(std::move(made)) {}
  CompileResult result;
};

/// Compiles every piece of an analysed recipe (the front end, lang::load_recipe, made it; the
/// CLI loads it) or only `options.piece`. When `write` is set, writes DIR/<piece>.wcode (extended
/// W-code), DIR/<piece>.knit, DIR/<piece>.report.json, DIR/<piece>.png (the weaving map),
/// DIR/<piece>.lengths.png (surfaces) and the exports DIR/<piece>.wif (WIF 1.1),
/// DIR/<piece>.jacquard.png, DIR/<piece>.html (the piece's page, docs/exports.md) and, for a surface
/// with options.predict, DIR/<piece>.predicted.ply and .strain.png (docs/predict.md; the report's
/// `prediction`; a fabric too large to lay is a warning and the report's `prediction_error`; an
/// internal error in it, PredictionInternalError once the outputs are written), all or
/// nothing (diag::OutputFiles): only once every piece compiled, and a failed write leaves DIR as it
/// was. Throws UserError for bad input: a chart (located in the .knit), a mesh, an unknown `--piece`.
/// With `write` unset nothing is written; each piece's `contents` still holds the files' bytes
/// (a program embedding the compiler reads the W-code from there).
CompileResult compile(const Recipe& recipe, const CompileOptions& options, bool write = true);

}  // namespace weave::pipeline
