// The shape stage: recipe surface -> geom::SurfaceJob -> surface pipeline, or .knit chart -> checked map.
#include "weave/pipeline/shape.hpp"

#include <chrono>

#include <fmt/core.h>

#include "weave/compiler/surface.hpp"
#include "weave/pipeline/fit_to_machine.hpp"
#include "weave/wcode/knit_rules.hpp"
#include "weave/wcode/knit_text.hpp"

namespace weave::pipeline {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

geom::SourceKind to_geom(lang::SourceKind k) {
  switch (k) {
    case lang::SourceKind::plane: return geom::SourceKind::plane;
    case lang::SourceKind::polyline: return geom::SourceKind::polyline;
    case lang::SourceKind::boundary: return geom::SourceKind::boundary;
    case lang::SourceKind::point: return geom::SourceKind::point;
    case lang::SourceKind::automatic: return geom::SourceKind::automatic;
  }
  return geom::SourceKind::plane;
}

}  // namespace

geom::SurfaceJob surface_job(const lang::Piece& p, const std::string& debug_dir, const std::string& dump_after,
                             const lang::Machine* machine) {
  WEAVE_ASSERT(p.surface.has_value(), "surface_job is for surface pieces");
  geom::SurfaceJob job;
  job.piece = p.name;
  const lang::Surface& s = *p.surface;
  job.surface.kind = s.kind;  // one catalogue kind for both
  job.surface.path = s.path;
  job.surface.mm_per_unit = s.mm_per_unit;
  job.surface.params = s.params;
  job.surface.where = s.where;
  job.source.kind = to_geom(p.source.kind);
  job.source.normal = p.source.normal;
  job.source.point = p.source.point;
  job.source.points = p.source.points;
  job.source.where = p.source.where;
  if (p.source.kind == lang::SourceKind::automatic) {
    job.source.families = 0;
    for (const auto& f : p.source.families)
      job.source.families |= f == "planes" ? geom::family_planes : f == "boundary" ? geom::family_boundary : geom::family_points;
    if (machine) job.source.bounds = {machine->warps, machine->max_rows};
  }
  job.auto_darts = p.auto_darts;
  for (const auto& d : p.darts) job.darts.push_back(geom::DartSpec{d.from, d.to, d.to_boundary, d.where});
  job.stitch_width_mm = p.stitch_width_mm;
  job.stitch_height_mm = p.stitch_height_mm;
  if (machine) job.stitch_height_max_mm = machine->stitch_height_max_mm;
  job.debug_dir = debug_dir;
  job.dump_after = dump_after;
  return job;
}

Shape make_shape(const lang::Piece& p, const lang::Machine& machine, const std::string& debug_dir,
                 const std::string& dump_after, diag::Diagnostics& warnings) {
  Shape shape;
  if (!p.surface) {
    shape.where = p.knitmap_where;
    auto t0 = Clock::now();
    wcode::KnitFile knit = wcode::load_knit(p.knitmap);
    shape.timings.push_back({"read_chart", ms_since(t0)});
    t0 = Clock::now();
    wcode::require_valid(knit);
    shape.timings.push_back({"check_chart", ms_since(t0)});
    shape.map = std::move(knit.map);
    return shape;
  }
  shape.where = p.surface->where;
  const auto t0 = Clock::now();
  geom::SurfaceJob job = surface_job(p, debug_dir, dump_after, &machine);
  job.before_geometry = [&](const geom::SurfaceMeasure& m, std::vector<diag::Diagnostic>& notes) {
    fit_surface(p, m, machine, notes);
  };
  compiler::SurfaceResult res =
      compiler::compile_surface(job, [&](const geom::WarpCurves& curves) { fit_isocurves(job, curves, machine); });
  for (const auto& w : res.warnings) warnings.add(w);
  shape.map = std::move(res.map);
  shape.weaving = std::move(res.weaving);
  shape.lengths_png = std::move(res.lengths_png);
  shape.warps = std::move(res.warps);
  shape.stats = std::move(res.stats);
  shape.stitch_mesh = std::move(res.stitch_mesh);
  shape.row_weft_mm = std::move(res.row_weft_mm);
  shape.row_turns = std::move(res.row_turns);
  shape.timings = std::move(res.timings);
  shape.source = std::move(res.source);
  shape.choice = std::move(res.choice);
  shape.darts = std::move(res.darts);
  shape.timings.push_back({"surface_total", ms_since(t0)});
  const wcode::KnitCheck check = wcode::check_knit(shape.map);
  WEAVE_ASSERT(check.ok(), fmt::format("the surface pipeline made a knitting map that breaks {}",
                                       check.violations.empty() ? std::string("its rules")
                                                                : wcode::describe(check.violations.front())));
  return shape;
}

}  // namespace weave::pipeline
