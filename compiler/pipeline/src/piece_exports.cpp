// A compiled piece's exports: the stitch mesh as the page shows it (knitting row i = pick i + 1) and the three files.
#include "piece_exports.hpp"

#include <tbb/parallel_invoke.h>

#include "weave/exports/draft.hpp"
#include "weave/wcode/map_image.hpp"

namespace weave::pipeline {

exports::Files piece_exports(const wcode::Program& program, const wcode::KnitMap& knit,
                             std::optional<compiler::KnittedMesh> mesh, const nlohmann::ordered_json& report,
                             const std::string& report_path, const MadePictures& made,
                             std::optional<exports::PredictionView> prediction,
                             std::unique_ptr<exports::PageInput>* page_input) {
  auto owned = std::make_unique<exports::PageInput>();
  exports::PageInput& in = *owned;
  in.prediction = std::move(prediction);
  if (!in.prediction && mesh) {
    const nlohmann::ordered_json* error = nullptr;
    if (const auto e = report.find("prediction_error"); e != report.end()) error = &*e;
    if (const auto p = report.find("prediction"); p != report.end() && p->is_object() && p->contains("error"))
      error = &p->at("error");  // an internal error's
    in.no_prediction = error && error->is_string()
                           ? "None: the prediction could not be made (" + error->get<std::string>() + ")."
                           : "Not run for this compile (weave compile --no-predict, weave watch without --predict, or the "
                             "library without it): weave compile predicts by default (docs/predict.md).";
  }
  // The page's mesh and the draft with its pictures are independent: one core each.
  tbb::parallel_invoke(
      [&] {
        if (mesh) {
          in.mesh.positions.reserve(3 * mesh->vertices.size());
          for (const auto& v : mesh->vertices) in.mesh.positions.insert(in.mesh.positions.end(), {v.x(), v.y(), v.z()});
          in.mesh.faces.reserve(mesh->faces.size());
          for (auto& f : mesh->faces) in.mesh.faces.push_back({std::move(f.v), f.row + 1});
          in.mesh.warp_lines.reserve(mesh->warps.size());
          in.mesh.vertex_warp.assign(mesh->vertices.size(), 0);
          for (const auto& w : mesh->warps)
            for (int v : w.v) in.mesh.vertex_warp[static_cast<std::size_t>(v)] = w.warp;
          for (auto& w : mesh->warps) in.mesh.warp_lines.push_back({w.warp, std::move(w.v)});
          in.mesh.on_surface = true;
          in.mesh = exports::thin_for_page(std::move(in.mesh));
        }
      },
      [&] {
        in.draft = exports::draft_of(program);
        in.knit_map_png = made.page_knit_png.empty() ? wcode::knit_map_png(knit, exports::kPagePictures) : made.page_knit_png;
        // The page's weaving map is usually the compile's: its picture is then made already.
        const wcode::WeavingMap page = in.draft.weaving_map();
        const bool compiled = made.weaving && page == *made.weaving;
        if (compiled && !made.weaving_png.empty() && wcode::same_map_picture(page.rows(), page.cols(), exports::kPagePictures))
          in.weaving_map_png = made.weaving_png;
        else if (compiled && !made.page_weaving_png.empty())
          in.weaving_map_png = made.page_weaving_png;
        else
          in.weaving_map_png = wcode::weaving_map_png(page, exports::kPagePictures);
        in.provenance = "Written by weave compile.";
        exports::add_report(in, report, report_path);
      });
  if (!mesh) in.mesh = exports::woven_layout(in.draft, &knit);
  exports::Files files = exports::make_files(in);
  if (page_input) *page_input = std::move(owned);
  return files;
}

}  // namespace weave::pipeline
