// A compiled piece's exports: the stitch mesh as the page shows it (knitting row i = pick i + 1) and the three files.
#include "piece_exports.hpp"

#include "weave/exports/draft.hpp"
#include "weave/wcode/map_image.hpp"

namespace weave::pipeline {

exports::Files piece_exports(const wcode::Program& program, const wcode::KnitMap& knit,
                             const compiler::KnittedMesh* mesh, const nlohmann::ordered_json& report,
                             const std::string& report_path, const MadePictures& made) {
  exports::PageInput in;
  in.draft = exports::draft_of(program);
  if (mesh) {
    for (const auto& v : mesh->vertices) in.mesh.positions.insert(in.mesh.positions.end(), {v.x(), v.y(), v.z()});
    for (const auto& f : mesh->faces) in.mesh.faces.push_back({f.v, f.row + 1});
    for (const auto& w : mesh->warps) in.mesh.warp_lines.push_back({w.warp, w.v});
    in.mesh.on_surface = true;
  } else {
    in.mesh = exports::woven_layout(in.draft, &knit);
  }
  in.knit_map_png = made.page_knit_png.empty() ? wcode::knit_map_png(knit, exports::kPagePictures) : made.page_knit_png;
  // The page's weaving map is usually the compile's, drawn at the same cell size.
  const wcode::WeavingMap page = in.draft.weaving_map();
  const bool same = made.weaving && !made.weaving_png.empty() && page == *made.weaving &&
                    wcode::same_map_picture(page.rows(), page.cols(), exports::kPagePictures);
  in.weaving_map_png = same ? made.weaving_png : wcode::weaving_map_png(page, exports::kPagePictures);
  in.provenance = "Written by weave compile.";
  exports::add_report(in, report, report_path);
  return exports::make_files(in);
}

}  // namespace weave::pipeline
