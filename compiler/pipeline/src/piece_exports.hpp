// The compile driver's exports of one piece: WIF, jacquard image and page from what compiling it made.
#pragma once

#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "weave/compiler/stitch_output.hpp"
#include "weave/exports/exports.hpp"
#include "weave/exports/page.hpp"
#include "weave/wcode/knit_map.hpp"
#include "weave/wcode/program.hpp"
#include "weave/wcode/weaving_map.hpp"

namespace weave::pipeline {

/// The exports of a compiled piece: its program, knitting map, the stitch mesh as knitted
/// (none for a chart: the page then lays the W-code out flat; moved into the page's mesh) and
/// its report (materials, warp lengths, time). The report's name `report_path` locates its
/// errors (none expected). `made` holds the pictures the compile has already encoded, reused
/// by the page when they are the ones it shows (not encoded twice). `prediction`: what the page
/// shows of the shape prediction, when the compile ran it; a surface without one gets a line
/// saying why (the report's `prediction_error` or `prediction.error`, or not run). With
/// `page_input`, what the page was made from is handed back there, for the caller to free when it
/// suits it (one array per face of the page's mesh: milliseconds on a large piece), else freed here.
struct MadePictures {
  const wcode::WeavingMap* weaving = nullptr;  ///< the compile's weaving map
  std::string weaving_png;                     ///< weaving_map_png(*weaving) (default options)
  std::string page_knit_png;                   ///< knit_map_png(knit, exports::kPagePictures), or empty
  std::string page_weaving_png;                ///< weaving_map_png(*weaving, exports::kPagePictures), or empty
};
exports::Files piece_exports(const wcode::Program& program, const wcode::KnitMap& knit,
                             std::optional<compiler::KnittedMesh> mesh, const nlohmann::ordered_json& report,
                             const std::string& report_path, const MadePictures& made = {},
                             std::optional<exports::PredictionView> prediction = std::nullopt,
                             std::unique_ptr<exports::PageInput>* page_input = nullptr);

}  // namespace weave::pipeline
