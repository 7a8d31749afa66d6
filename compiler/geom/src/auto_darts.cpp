// Automatic darts: from every interior extremum of the field to the boundary on its side, until none is left.
#include "weave/geom/auto_darts.hpp"

#include <numeric>
#include <string>

#include <fmt/core.h>

#include "format_mm.hpp"
#include "topology.hpp"
#include "weave/geom/cut_dart.hpp"
#include "weave/geom/geodesic_distance.hpp"
#include "weave/geom/interior_extrema.hpp"

namespace weave::geom {
namespace {

constexpr int max_dart_rounds = 16;

}  // namespace

bool cut_auto_darts(Mesh& m, SourceCut& src, GeodesicField& field, const SurfaceJob& job,
                    std::vector<diag::Diagnostic>& notes, std::vector<DartRecord>& cut) {
  using diag::Diagnostic;
  using diag::Severity;
  using diag::UserError;
  const auto& where = job.surface.where;
  bool darted = false;
  const double tol = 0.02 * job.stitch_width_mm;
  // Without darts = auto the error names the final field's extremum.
  if (!job.auto_darts) field.finish();
  for (int round = 0;; ++round) {
    auto ext = interior_extrema(m, field.values(), tol);
    if (ext.empty()) {
      if (field.complete()) break;
      field.finish();
      continue;
    }
    if (!job.auto_darts) {
      const auto& e = ext.front();
      std::string more = ext.size() > 1 ? fmt::format(" (and {} more)", ext.size() - 1) : "";
      throw UserError(Diagnostic::at(Severity::error, where,
          fmt::format("the geodesic distance has an interior {} of {:.1f} mm at {}{}: the warps there would be "
                      "closed loops; add `darts = auto` to cut darts from each extremum to the boundary, or "
                      "`dart from {} to boundary`",
                      e.maximum ? "maximum" : "minimum", e.distance_mm, detail::at(e.position), more, detail::at(e.position))));
    }
    if (round >= max_dart_rounds)
      throw UserError(Diagnostic::at(Severity::error, where,
          fmt::format("darts = auto: still {} interior extrema after {} rounds of darts (one at {}); cut darts by hand",
                      ext.size(), max_dart_rounds, detail::at(ext.front().position))));
    int cuts = 0;
    darted = true;
    // Each vertex's vertex before this round's darts, for the field's re-solve.
    std::vector<int> original(static_cast<std::size_t>(m.vertices()));
    std::iota(original.begin(), original.end(), 0);
    for (const auto& e : ext) {
      // Shared with cut_dart below and, for the first dart, with the field: one build per cut.
      const auto shared = detail::shared_topology(m);
      const detail::Topology& t = *shared;
      auto on_boundary = detail::boundary_vertices(m, t);
      if (on_boundary[static_cast<std::size_t>(e.vertex)]) continue;  // an earlier dart of this round reached it
      const int s = src.side[static_cast<std::size_t>(e.vertex)];
      std::vector<char> allowed(on_boundary.size()), target(on_boundary.size());
      for (std::size_t v = 0; v < allowed.size(); ++v) {
        allowed[v] = src.side[v] == s;
        target[v] = allowed[v] && on_boundary[v];
      }
      // The geodesic (shortest over edges) to the nearest boundary point on the extremum's side.
      auto path = detail::shortest_edge_path(m, t, e.vertex, target, allowed);
      if (path.size() < 2)
        throw UserError(Diagnostic::at(Severity::error, where,
            fmt::format("darts = auto: no path from the interior {} at {} to the boundary on its side of the source",
                        e.maximum ? "maximum" : "minimum", detail::at(e.position))));
      DartRecord record = dart_record(m, path, true);
      record.from = e.position;
      cut.push_back(record);
      const std::vector<int> copied = apply_dart(m, &src.side, path);
      for (std::size_t v = original.size(); v < copied.size(); ++v)
        original.push_back(original[static_cast<std::size_t>(copied[v])]);
      ++cuts;
      notes.push_back(Diagnostic::at(Severity::note, where,
          fmt::format("darts = auto: cut a dart from the interior {} at {} ({:.1f} mm) to the boundary at {}",
                      e.maximum ? "maximum" : "minimum", detail::at(e.position), e.distance_mm, detail::at(m.vertex(path.back())))));
    }
    if (job.after_dart_round) {
      int automatic = 0;
      for (const auto& d : cut) automatic += d.automatic;
      job.after_dart_round(automatic);
    }
    // The field is re-solved only where the cuts change it; when the last field needed h/4, that
    // decision stands.
    field = GeodesicField(m, src.source, src.side, std::move(field), original);
    field.finish();
  }
  return darted;
}

}  // namespace weave::geom
