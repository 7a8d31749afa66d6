// The geometry pipeline: surface -> checks -> remesh -> darts (prepare_surface), then source -> field -> auto darts -> isocurves.
#include "weave/geom/warp_curves.hpp"

#include <cmath>
#include <exception>
#include <optional>
#include <vector>

#include <Eigen/Geometry>
#include <fmt/core.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include "format_mm.hpp"
#include "topology.hpp"
#include "weave/geom/auto_darts.hpp"
#include "weave/geom/check_surface.hpp"
#include "weave/geom/cut_source.hpp"
#include "weave/geom/explicit_darts.hpp"
#include "weave/geom/geodesic_distance.hpp"
#include "weave/geom/isocurves.hpp"
#include "weave/geom/pass_runner.hpp"
#include "weave/geom/parametric_surface.hpp"
#include "weave/geom/read_mesh_file.hpp"
#include "weave/geom/remesh_surface.hpp"
#include "weave/geom/repair_mesh.hpp"
#include "weave/geom/write_debug.hpp"

namespace weave::geom {
namespace {

using diag::Diagnostic;
using diag::Severity;
using diag::UserError;

void dump(const PassRunner& runner, const char* pass, const Mesh& m, const Eigen::VectorXd* D,
          const std::vector<Isocurve>* curves) {
  if (!runner.dumps(pass)) return;
  const std::string base = runner.base(pass);
  write_field_ply(base + ".ply", m.V, m.F, D ? *D : Eigen::VectorXd::Zero(m.vertices()));
  if (curves) write_isocurves_obj(base + ".obj", *curves);
}

// The bounding box and area of `m`, and the triangles of its own mean edge it holds (see with_field_edge).
SurfaceMeasure measure(const Mesh& m, bool mesh_file) {
  SurfaceMeasure s;
  s.mesh_file = mesh_file;
  const Eigen::RowVector3d size = m.V.colwise().maxCoeff() - m.V.colwise().minCoeff();
  s.size_mm = {size.x(), size.y(), size.z()};
  // Each face's area and edge lengths on both cores, then summed in face order (the order fixes the sums' bits).
  const auto nf = static_cast<std::size_t>(m.faces());
  std::vector<double> area(nf), edges(nf);
  tbb::parallel_for(tbb::blocked_range<int>(0, m.faces(), 16384), [&](const tbb::blocked_range<int>& r) {
    for (int f = r.begin(); f < r.end(); ++f) {
      const Eigen::Vector3d a = m.vertex(m.F(f, 0)), b = m.vertex(m.F(f, 1)), c = m.vertex(m.F(f, 2));
      area[static_cast<std::size_t>(f)] = 0.5 * (b - a).cross(c - a).norm();
      edges[static_cast<std::size_t>(f)] = (b - a).norm() + (c - b).norm() + (a - c).norm();
    }
  });
  double edge_sum = 0;
  for (std::size_t f = 0; f < nf; ++f) {
    s.area_mm2 += area[f];
    edge_sum += edges[f];
  }
  s.edge_mm = edge_sum / (3.0 * std::max(1, m.faces()));
  s.field_faces = m.faces();
  return s;
}

// `s` for a field meshed at edge `field_edge` (0: the mesh's own edges, s as measured).
SurfaceMeasure with_field_edge(SurfaceMeasure s, double field_edge) {
  if (field_edge > 0) {
    s.edge_mm = field_edge;
    s.field_faces = s.area_mm2 / (std::sqrt(3.0) / 4 * s.edge_mm * s.edge_mm);
  }
  return s;
}

// A parametric surface meshed coarsely (about 64 edges along its longest path, the catalogue's
// extent), to measure it before it is meshed at the stitch scale: a few thousand triangles
// whatever the stitch.
Mesh coarse_parametric_surface(const SurfaceSpec& spec) {
  const auto& info = lang::surface_info(spec.kind);
  const double extent = info.extent ? info.extent(spec.params) : 0.0;
  return parametric_surface(spec, std::max(extent, 1e-3) / 64);
}

}  // namespace

PreparedSurface prepare_surface(const SurfaceJob& job) { return prepare_surface(job, {}); }

PreparedSurface prepare_surface(const SurfaceJob& job, const std::function<void(const Mesh&)>& beside_check) {
  if (!(job.stitch_width_mm > 0) || !(job.stitch_height_mm > 0))
    throw UserError(Diagnostic::at(Severity::error, job.surface.where,
        fmt::format("stitch width and height must be positive (got {} mm x {} mm)", detail::mm(job.stitch_width_mm), detail::mm(job.stitch_height_mm))));
  PreparedSurface out;
  check_dump_request(job);
  PassRunner timer(job, out.timings);
  const double edge = std::min(job.stitch_width_mm, job.stitch_height_mm);
  const auto& where = job.surface.where;

  std::optional<MeshFile> file;
  std::optional<bool> remesh;  // needs_remesh of the mesh read, when the surface pass asked it (the remesh pass's question)
  Mesh m = timer.run("surface", [&] {
    if (job.surface.kind == SurfaceKind::mesh_file) {
      RepairedMesh read = repair_mesh(read_mesh_file(job.surface.path, job.surface.mm_per_unit, where));
      if (read.repairs.any())
        out.warnings.push_back(Diagnostic::at(Severity::note, where,
            fmt::format("mesh `{}` repaired as it was read: {}", job.surface.path, read.repairs.describe())));
      file = std::move(read.file);
      if (job.before_geometry && file->mesh.faces() > 0) {
        // Two serial scans of the faces, one core each (the measure's sums keep their order, so their bits).
        SurfaceMeasure measured;
        tbb::parallel_invoke([&] { remesh = needs_remesh(file->mesh, job.stitch_width_mm); },
                             [&] { measured = measure(file->mesh, true); });
        job.before_geometry(with_field_edge(measured, *remesh ? std::max(edge, job.stitch_width_mm / 2) : 0), out.warnings);
      }
      // A copy, not a move: moved, the 957k-face row's peak rose by 20-25 MB (the later passes no
      // longer reused the file mesh's freed pages), for a copy of about 3 ms.
      return file->mesh;
    }
    const double field_edge = stdlib_edge_mm(job.surface, job.stitch_width_mm, job.stitch_height_mm);
    if (job.before_geometry)
      job.before_geometry(with_field_edge(measure(coarse_parametric_surface(job.surface), false), field_edge), out.warnings);
    return parametric_surface(job.surface, field_edge);
  });
  dump(timer, "surface", m, nullptr, nullptr);

  // A stdlib ring or grid is manifold, oriented and a disk by construction: only its degenerate faces are looked for;
  // a mesh file's repair dropped its degenerate faces: everything else is looked for.
  const Scans scans = file ? Scans::after_repair
                           : combinatorics_by_construction(job.surface.kind) ? Scans::by_construction : Scans::all;
  timer.run("check", [&] {
    const auto check = [&] { return check_surface(m, where, file ? &*file : nullptr, job.darts.empty(), scans); };
    if (!beside_check || !job.darts.empty()) return check();
    // The remesh pass's question asked now (its answer kept for it): a surface that will be
    // remeshed is not the one prepared.
    if (!remesh) remesh = needs_remesh(m, job.stitch_width_mm);
    if (*remesh) return check();
    detail::shared_topology(m);  // kept: the check and the task find it
    // Neither side throws into parallel_invoke: a throw there cancels the other side if it has not
    // started, and the first throw wins. Caught, both always run and a bad surface is the check's
    // error whatever the task does (it reads an unchecked mesh); the task's own error only without one.
    SurfaceStats stats;
    std::exception_ptr bad_surface, task_error;
    tbb::parallel_invoke(
        [&] {
          try {
            stats = check();
          } catch (...) {
            bad_surface = std::current_exception();
          }
        },
        [&] {
          try {
            beside_check(m);
          } catch (...) {
            task_error = std::current_exception();
          }
        });
    if (bad_surface) std::rethrow_exception(bad_surface);
    if (task_error) std::rethrow_exception(task_error);
    return stats;
  });

  timer.run("remesh", [&] {
    if (!(remesh ? *remesh : needs_remesh(m, job.stitch_width_mm))) return 0;
    const int before = m.faces();
    const double target = std::max(edge, job.stitch_width_mm / 2);
    m = remesh_surface(m, target);
    check_surface(m, where, nullptr, job.darts.empty());
    out.warnings.push_back(Diagnostic::at(Severity::note, where,
        fmt::format("surface remeshed from {} to {} triangles: its edges were long against the {} mm stitch width "
                    "(now about {} mm)", before, m.faces(), detail::mm(job.stitch_width_mm), detail::mm(target))));
    return 0;
  });
  dump(timer, "remesh", m, nullptr, nullptr);

  if (!job.darts.empty()) {
    timer.run("darts", [&] {
      out.darts = cut_explicit_darts(m, job.darts);
      check_surface(m, where, nullptr, true);
      return 0;
    });
  }

  out.mesh = std::move(m);
  return out;
}

WarpCurves warp_curves(const SurfaceJob& job) { return warp_curves(job, prepare_surface(job)); }

WarpCurves warp_curves(const SurfaceJob& job, const PreparedSurface& prepared) {
  WEAVE_ASSERT(job.source.kind != SourceKind::automatic, "source = auto is resolved before warp_curves (choose_source)");
  WarpCurves out;
  out.timings = prepared.timings;
  out.warnings = prepared.warnings;
  out.darts = prepared.darts;
  check_dump_request(job);
  PassRunner timer(job, out.timings);
  const auto& where = job.surface.where;
  bool darted = !job.darts.empty();

  // Cut from the prepared mesh itself (a copy of it was held, and kept by the move, to the end).
  SourceCut src = timer.run("source", [&] { return cut_source(prepared.mesh, job.source); });
  Mesh m = std::move(src.mesh);
  dump(timer, "source", m, nullptr, nullptr);

  // With darts = auto, a field that asks for h/4 first finds its extrema on the h/2 estimate: the
  // darts they give are cut before the h/4 level is solved (on the cut surface only).
  GeodesicField field = timer.run("field", [&] {
    GeodesicField f(m, src.source, src.side, job.auto_darts);
    if (!job.auto_darts) f.finish();
    return f;
  });
  if (timer.dumps("field")) field.finish();
  dump(timer, "field", m, &field.values(), nullptr);

  timer.run("auto_darts", [&] {
    darted = cut_auto_darts(m, src, field, job, out.warnings, out.darts) || darted;
    return 0;
  });
  Eigen::VectorXd D = field.values();
  dump(timer, "darts", m, &D, nullptr);

  out.curves = timer.run("isocurves", [&] { return isocurves(m, D, job.stitch_width_mm, where, &out.warnings, darted); });
  dump(timer, "isocurves", m, &D, &out.curves);
  if (out.curves.empty())
    throw UserError(Diagnostic::at(Severity::error, where,
        fmt::format("the surface is narrower than one stitch width ({} mm): no warp fits", detail::mm(job.stitch_width_mm))));

  if (!job.debug_dir.empty()) {
    const std::string base = job.debug_dir + "/" + (job.piece.empty() ? std::string("piece") : job.piece);
    write_field_ply(base + ".field.ply", m.V, m.F, D);
    write_isocurves_obj(base + ".isocurves.obj", out.curves);
  }
  out.V = std::move(m.V);
  out.F = std::move(m.F);
  out.D = std::move(D);
  return out;
}

}  // namespace weave::geom
