// The surface pipeline as a list of passes, each timed, with --dump-after support.
#include "weave/compiler/surface.hpp"

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <functional>
#include <future>
#include <iterator>
#include <memory>
#include <mutex>
#include <numbers>
#include <optional>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <utility>

#include <fmt/format.h>
#include <tbb/parallel_invoke.h>

#include "weave/diag/atomic_file.hpp"
#include "weave/compiler/build_knit_map.hpp"
#include "weave/compiler/length_control.hpp"
#include "weave/compiler/link_strips.hpp"
#include "weave/compiler/stitch_output.hpp"
#include "weave/compiler/weave_from_mesh.hpp"
#include "weave/geom/pass_runner.hpp"
#include "weave/geom/warp_curves.hpp"
#include "weave/wcode/knit_text.hpp"
#include "weave/wcode/lengths_plot.hpp"
#include "weave/wcode/map_image.hpp"

namespace weave::compiler {
namespace {

// Debug dumps go through diag's atomic writer like every output (a device written in place, a
// link followed, a folder refused).
void write_out(const std::string& path, const fmt::memory_buffer& text) {
  diag::write_file_atomic(path, std::string_view(text.data(), text.size()));
}

void dump_samples(const std::vector<SampledWarp>& warps, const std::string& path) {
  fmt::memory_buffer text;
  const auto f = std::back_inserter(text);
  fmt::format_to(f, "# weave: warp samples, one polyline per warp, left to right\n");
  std::size_t base = 1;
  for (const auto& w : warps) {
    for (const auto& p : w.points) fmt::format_to(f, "v {:.4f} {:.4f} {:.4f}\n", p.x(), p.y(), p.z());
    fmt::format_to(f, "l");
    for (std::size_t i = 0; i < w.points.size(); ++i) fmt::format_to(f, " {}", base + i);
    fmt::format_to(f, "\n");
    base += w.points.size();
  }
  write_out(path, text);
}

void dump_strips(const StitchMesh& mesh, const std::string& path) {
  fmt::memory_buffer text;
  const auto f = std::back_inserter(text);
  std::size_t nv = 0;
  for (const auto& w : mesh.warps) nv += w.points.size();
  fmt::format_to(f,
             "ply\nformat ascii 1.0\ncomment weave: raw strips (quads grey, right-ending turns red, left-ending blue)\n"
             "element vertex {}\nproperty float x\nproperty float y\nproperty float z\nelement face {}\n"
             "property list uchar int vertex_indices\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
             "end_header\n",
             nv, mesh.faces.size());
  for (const auto& w : mesh.warps)
    for (const auto& p : w.points) fmt::format_to(f, "{:.4f} {:.4f} {:.4f}\n", p.x(), p.y(), p.z());
  for (std::size_t i = 0; i < mesh.faces.size(); ++i) {
    const auto v = mesh.face_vertices(static_cast<int>(i));
    fmt::format_to(f, "{}", v.size());
    for (int x : v) fmt::format_to(f, " {}", x);
    const FaceKind k = mesh.faces[i].kind;
    fmt::format_to(f, "{}\n", k == FaceKind::quad ? " 200 200 200" : k == FaceKind::tri_left ? " 220 60 60" : " 60 60 220");
  }
  write_out(path, text);
}

void dump_knit(const wcode::KnitMap& K, const std::string& piece, const std::string& path) {
  diag::write_file_atomic(
      path, wcode::write_knit(K, fmt::format("weave: knitting map of piece {} ({} rows x {} columns)", piece, K.rows(), K.cols())));
}

void dump_lengths(const LengthReport& r, const std::string& path) {
  fmt::memory_buffer text;
  const auto f = std::back_inserter(text);
  fmt::format_to(f, "warp,distance_mm,length_mm,mapped_length_mm,stitches\n");
  for (const auto& w : r.warps)
    fmt::format_to(f, "{},{:.4f},{:.4f},{:.4f},{}\n", w.index, w.distance_mm, w.length_mm, w.mapped_length_mm,
               w.stitches);
  write_out(path, text);
}

void dump_bytes(const std::string& bytes, const std::string& path) {
  diag::write_file_atomic(path, bytes);
}

/// Where on warp j its length went missing: the segments no kept stitch uses.
std::string missing_place(const SampledWarp& w, const std::vector<int>& unused) {
  if (unused.empty()) return "";
  std::size_t best = 0, best_len = 0;
  for (std::size_t a = 0; a < unused.size();) {
    std::size_t b = a + 1;
    while (b < unused.size() && unused[b] == unused[b - 1] + 1) ++b;
    if (b - a > best_len) best = a, best_len = b - a;
    a = b;
  }
  const Eigen::Vector3d& p = w.points[static_cast<std::size_t>(unused[best])];
  const Eigen::Vector3d& q = w.points[static_cast<std::size_t>(unused[best + best_len - 1]) + 1];
  return fmt::format("{} of its segments carry no stitch, the longest run ({}) from ({:.1f}, {:.1f}, {:.1f}) to "
                     "({:.1f}, {:.1f}, {:.1f}) mm",
                     unused.size(), best_len, p.x(), p.y(), p.z(), q.x(), q.y(), q.z());
}

/// The lengths plot (`<piece>.lengths.png`) of a compiled surface's warps.
std::string lengths_picture(const std::vector<WarpResult>& warps, double s_h) {
  std::vector<wcode::WarpLength> plot;
  for (const auto& w : warps) plot.push_back({w.length_mm, w.mapped_length_mm});
  return wcode::lengths_png(plot, s_h);
}

/// compile_warps; without `picture` the lengths plot is left empty (a `source = auto` finalist
/// needs only its score: the chosen one draws its plot afterwards, from the same warps).
SurfaceResult compile_warps_as(const SurfaceJob& job, std::vector<WarpPolyline> warps, std::vector<PassTiming> timings,
                               bool picture) {
  const double s_w = job.stitch_width_mm, s_h = job.stitch_height_mm;
  WEAVE_ASSERT(s_w > 0 && s_h > 0, "stitch size must be positive (the front end checks it)");
  if (warps.size() < 2)
    throw diag::UserError(diag::Diagnostic::at(
        diag::Severity::error, job.surface.where,
        fmt::format("piece `{}` is only {} warp wide: a knitting map needs at least two warps (the surface must be "
                    "wider than one stitch width, {} mm, across the source)",
                    job.piece, warps.size(), s_w)));
  std::vector<double> lengths, distances;
  SurfaceResult out;
  geom::check_dump_request(job);
  geom::PassRunner run(job, timings);

  auto sampled = run.run(
      "samples", [&] { return sample_warps(warps, s_h); },
      [](const auto& r, const std::string& p) { dump_samples(r, p); });
  for (const auto& w : sampled) {
    lengths.push_back(w.length_mm);
    distances.push_back(w.distance_mm);
  }
  LinkOptions link;
  link.stitch_width_mm = s_w;
  link.stitch_height_mm = s_h;
  const StitchMesh mesh = run.run(
      "strips", [&] { return link_strips(std::move(sampled), link); },
      [](const auto& r, const std::string& p) { dump_strips(r, p); });
  const auto bounds = column_bounds(lengths, s_h);
  std::vector<std::pair<double, double>> target;
  for (const auto& b : bounds) target.emplace_back(b.lo, b.hi);
  KnitMapBuild build = run.run(
      "knitmap", [&] { return build_knit_map(mesh, target); },
      [&](const auto& r, const std::string& p) { dump_knit(r.map, job.piece, p); });
  const int per_row = float_releases_per_row(s_h, job.stitch_height_max_mm);
  MeshWeaving woven = run.run(
      "weaving",
      [&] { return weave_from_mesh(mesh, build, s_h, per_row); },
      [](const auto& r, const std::string& p) { dump_bytes(wcode::weaving_map_png(r.weaving), p); });
  std::vector<std::string> places;
  for (std::size_t j = 0; j < mesh.warps.size(); ++j) places.push_back(missing_place(mesh.warps[j], woven.unused_segments[j]));
  const LengthReport lens = run.run(
      "lengths",
      [&] {
        std::vector<int> held(static_cast<std::size_t>(build.map.cols()), 0);
        for (const AddedStitch& a : build.added) ++held[static_cast<std::size_t>(a.col) - 1];
        std::vector<FloatRows> float_rows(woven.float_mm.size());
        for (const GapFloat& g : woven.floats)
          if (g.rows_free * g.per_row < g.wanted) {
            FloatRows& fr = float_rows[static_cast<std::size_t>(g.warp - 1)];
            fr.between += g.rows_free;
            fr.wanted += g.wanted;
            fr.most += g.rows_most;
          }
        return length_control(build.map, wcode::woven_stitches(woven.weaving), lengths, distances, s_h,
                              job.surface.where, places, held, woven.float_mm, woven.float_stitches, float_rows,
                              FloatLimit{per_row, job.stitch_height_max_mm});
      },
      [](const auto& r, const std::string& p) { dump_lengths(r, p); });
  // The stitch mesh PLY is this pass's own output: written whenever there is a debug folder or a dump.
  const bool ply = !job.debug_dir.empty();
  // The lengths plot needs only the lengths: drawn on the other core while the stitches are measured.
  StitchOutput stitched;
  tbb::parallel_invoke(
      [&] {
        stitched = run.run("stitches", [&] {
          return stitch_output(mesh, build, s_w, s_h, woven.row_turns, ply ? run.path("stitches") : std::string());
        });
      },
      [&] {
        if (picture) out.lengths_png = lengths_picture(lens.warps, s_h);
      });
  out.stats = std::move(stitched.stats);
  out.stitch_mesh = std::move(stitched.mesh);
  out.row_weft_mm = std::move(stitched.row_weft_mm);

  out.stats["warps"] = static_cast<double>(warps.size());
  out.stats["columns"] = build.map.cols();
  out.stats["map_rows"] = build.map.rows();
  out.stats["worst_warp_error_mm"] = lens.worst_warp_error_mm;
  out.stats["worst_warp"] = lens.worst_warp;
  out.stats["worst_warp_error_stitches"] = lens.worst_warp_error_stitches;
  out.stats["warps_within_one_stitch"] = lens.warps_within_one_stitch;
  out.stats["warps_20mm"] = lens.warps_20mm;
  out.stats["warps_20mm_within_one_stitch"] = lens.warps_20mm_within_one_stitch;
  out.stats["worst_column_excess"] = lens.worst_column_excess;
  out.stats["worst_column"] = lens.worst_column;
  int float_releases = 0;
  for (const GapFloat& g : woven.floats) float_releases += g.releases;
  out.stats["gap_floats"] = static_cast<double>(woven.floats.size());
  out.stats["gap_float_releases"] = float_releases;
  out.stats["gap_floats_short"] = lens.floats_short;
  out.stats["gap_float_releases_per_row_max"] = per_row;
  out.stats["warps_20mm_released_within_one_stitch"] = lens.warps_20mm_released_within_one_stitch;
  out.stats["worst_released_warp"] = lens.worst_released_warp;
  out.stats["worst_released_error_stitches"] = lens.worst_released_error_stitches;
  out.map = std::move(build.map);
  out.weaving = std::move(woven.weaving);
  out.row_turns = std::move(woven.row_turns);
  out.warps = lens.warps;
  out.warnings = lens.warnings;
  out.timings = std::move(timings);
  return out;
}

}  // namespace

SurfaceResult compile_warps(const SurfaceJob& job, std::vector<WarpPolyline> warps, std::vector<PassTiming> timings) {
  return compile_warps_as(job, std::move(warps), std::move(timings), true);
}

namespace {

using FitHook = std::function<void(const geom::WarpCurves&)>;

/// The passes from the source on, on a prepared surface; `geometry` keeps the field and curves' pieces.
/// `picture`: draw the lengths plot (compile_warps_as).
SurfaceResult finish(const SurfaceJob& job, const geom::PreparedSurface& prepared, const FitHook& fit,
                     geom::WarpCurves& geometry, bool picture = true) {
  // The geometry passes (source -> ... -> isocurves) time and dump themselves.
  geometry = geom::warp_curves(job, prepared);
  if (fit) fit(geometry);
  std::vector<WarpPolyline> warps;
  warps.reserve(geometry.curves.size());
  for (const auto& c : geometry.curves) warps.push_back({c.distance_mm, c.points, c.piece_begin});
  SurfaceResult out = compile_warps_as(job, std::move(warps), geometry.timings, picture);
  out.warnings.insert(out.warnings.begin(), geometry.warnings.begin(), geometry.warnings.end());
  out.stats["mesh_vertices"] = static_cast<double>(geometry.V.rows());
  out.stats["mesh_faces"] = static_cast<double>(geometry.F.rows());
  out.source = job.source;
  out.darts = geometry.darts;
  return out;
}

std::string first_message(const diag::UserError& e) {
  const auto& items = e.diagnostics().items();
  return items.empty() ? std::string(e.what()) : items.front().message;
}

/// The exact score of a finished candidate; `bounds` are the machine's (job.source.bounds of the `source = auto` job).
/// `partners`: the prepared surface's mirror partners (geom::mirror_partners), empty without a mirror plane.
geom::SourceScore score_of(const geom::MachineBounds& bounds, const SurfaceResult& r, const geom::WarpCurves& g,
                           const std::vector<int>& partners) {
  geom::SourceScore s;
  s.exact = true;
  auto stat = [&](const char* k) { auto it = r.stats.find(k); return it == r.stats.end() ? 0.0 : it->second; };
  s.warps = static_cast<int>(stat("warps"));
  s.rows = static_cast<int>(stat("map_rows"));
  for (const auto& d : r.darts) s.darts += d.automatic;
  s.distortion = stat("stitch_distortion");
  for (const auto& c : g.curves) s.splits += static_cast<int>(c.piece_begin.size()) - 1;
  s.short_rows = stat("stitch_triangles");
  s.fidelity = stat("worst_warp_error_stitches");
  if (!partners.empty() && g.D.size() >= static_cast<Eigen::Index>(partners.size()))
    s.asymmetry = geom::field_asymmetry(g.D, partners);
  if (bounds.warps && s.warps > bounds.warps) s.fits = false, s.why_not = fmt::format("{} warps > {}", s.warps, bounds.warps);
  else if (bounds.rows && s.rows > bounds.rows) s.fits = false, s.why_not = fmt::format("{} rows > {}", s.rows, bounds.rows);
  geom::total_score(s);
  return s;
}

constexpr std::size_t finalists = 2;
/// The screening's totals closer than this (relative to the best's) do not separate two candidates:
/// screened against exact totals, the vests' candidates move by 0.15-0.6 of about 2.8.
constexpr double unseparated = 0.10;

/// Two planes whose normals are within 20 degrees through the same point: finishing both says little more.
bool near_repeat(const geom::SourceCandidate& a, const geom::SourceCandidate& b) {
  if (a.spec.kind != geom::SourceKind::plane || b.spec.kind != geom::SourceKind::plane || a.spec.point != b.spec.point) return false;
  const Eigen::Vector3d na(a.spec.normal[0], a.spec.normal[1], a.spec.normal[2]), nb(b.spec.normal[0], b.spec.normal[1], b.spec.normal[2]);
  return std::abs(na.normalized().dot(nb.normalized())) > std::cos(20.0 * 3.14159265358979 / 180);
}

/// `choose_source`'s dump: every screened candidate, ranked, with its score terms (CSV; `rough` 1: screened
/// only on the rough copy, ranked after those screened on the screening mesh).
void dump_candidates(const geom::Screening& screen, const std::string& path) {
  std::string text = "rank,family,source,fits,why_not,total,warps,rows,darts,stitch_distortion,split_warps,short_rows,asymmetry,rough\n";
  auto quoted = [](const std::string& v) {
    std::string q = "\"";
    for (char c : v) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  int rank = 0;
  for (const auto& c : screen.ranked) {
    const geom::SourceScore& sc = c.score;
    text += fmt::format("{},{},{},{},{},{:.4f},{},{},{},{:.4f},{},{:.2f},{:.4f},{}\n", ++rank, c.family,
                        quoted(geom::recipe_text(c.spec)), sc.fits ? 1 : 0, quoted(sc.why_not), sc.total, sc.warps,
                        sc.rows, sc.darts, sc.distortion, sc.splits, sc.short_rows, sc.asymmetry, sc.rough ? 1 : 0);
  }
  dump_bytes(text, path);
}

/// `f()` on a thread of its own, or, when no thread can be started (std::system_error: a resource
/// limit), on this thread now: the same value either way, never a failed compile.
template <class F>
std::shared_future<std::invoke_result_t<F>> beside(F f) {
  try {
    return std::async(std::launch::async, f).share();
  } catch (const std::system_error&) {
    std::promise<std::invoke_result_t<F>> now;
    now.set_value(f());
    return now.get_future().share();
  }
}

/// `v`, as a future that holds it already.
template <class T>
std::shared_future<T> ready(T v) {
  std::promise<T> now;
  now.set_value(std::move(v));
  return now.get_future().share();
}

/// Thrown by FinalistRace::after_darts: the finalist cannot win.
struct Outclassed {};

/// The exact early exit of `source = auto`'s finalists on parallel threads. A finalist's automatic
/// darts bound its exact total from below (4 a dart; every other term is at least 0). After each dart
/// round (before the field is solved again) a finalist waits for every other one still running whose
/// bound is below its own, then stops when one of them finished, fitting, with a total below 0.98 of
/// its bound: it could not win, not even by the axis rule's 2 % tie. Which finalists stop does not
/// depend on the threads: one that could stop another has a total, so a bound, below the other's
/// bound, and the other waits for it.
class FinalistRace {
 public:
  explicit FinalistRace(std::size_t n) : bound_(n, 0.0), total_(n), done_(n, 0) {}
  /// Finalist i has cut `darts` automatic darts; throws Outclassed when it cannot win.
  void after_darts(std::size_t i, int darts) {
    std::unique_lock<std::mutex> hold(lock_);
    bound_[i] = 4.0 * darts;
    changed_.notify_all();
    changed_.wait(hold, [&] {
      for (std::size_t j = 0; j < done_.size(); ++j)
        if (j != i && !done_[j] && bound_[j] < bound_[i]) return false;
      return true;
    });
    for (std::size_t j = 0; j < done_.size(); ++j)
      if (j != i && total_[j] && *total_[j] < 0.98 * bound_[i]) throw Outclassed{};
  }
  /// Finalist i is done: `total` is its exact total when it finished and fits (else none).
  void done(std::size_t i, std::optional<double> total) {
    const std::lock_guard<std::mutex> hold(lock_);
    done_[i] = 1;
    total_[i] = total;
    changed_.notify_all();
  }

 private:
  std::mutex lock_;
  std::condition_variable changed_;
  std::vector<double> bound_;
  std::vector<std::optional<double>> total_;
  std::vector<char> done_;
};

SurfaceResult choose_and_compile(const SurfaceJob& job, const FitHook& fit) {
  // The screening mesh (a serial decimation, the screening's longest step) is made on the other core
  // while the surface is checked, when the checked mesh is the prepared one.
  std::optional<geom::Mesh> coarse;
  const geom::PreparedSurface prepared = geom::prepare_surface(job, [&](const geom::Mesh& m) { coarse = geom::screening_mesh(m); });
  std::vector<PassTiming> timings = prepared.timings;
  geom::PassRunner run(job, timings);
  const geom::Screening screen = run.run(
      "choose_source", [&] { return coarse ? geom::screen_sources(prepared.mesh, job, *coarse) : geom::screen_sources(prepared.mesh, job); },
      [](const auto& r, const std::string& p) { dump_candidates(r, p); });
  std::optional<SurfaceResult> best;
  std::optional<geom::SourceCandidate> best_cand;
  std::vector<geom::SourceCandidate> finished;
  std::string failures;
  // A plane's alignment with the nearest coordinate axis (1: an axis plane; 0 for other kinds).
  const auto axis_alignment = [](const geom::SourceCandidate& c) {
    if (c.spec.kind != geom::SourceKind::plane) return 0.0;
    const Eigen::Vector3d n = Eigen::Vector3d(c.spec.normal[0], c.spec.normal[1], c.spec.normal[2]).normalized();
    return n.cwiseAbs().maxCoeff();
  };
  const auto normal_of = [](const geom::SourceCandidate& c) {
    return Eigen::Vector3d(c.spec.normal[0], c.spec.normal[1], c.spec.normal[2]).normalized();
  };
  // Finish at most two candidates with the exact pipeline (two threads on two cores cost one compile
  // of wall): the lead, then, in this order while a place is left,
  //  - the coordinate-axis plane within 30 degrees of the lead (the principal axes are candidates), when
  //    the lead is a plane off the axes: when both make the same job, the round normal is chosen;
  //  - the mirror plane (the one source whose map is mirror-symmetric warp for warp), since the coarse
  //    screening can miss low extrema and so under-count darts;
  //  - the next best that fits, when the screening cannot separate it from the best (its total within
  //    `unseparated` of the best's; rough scores do not count) and it is no near-repeat (a plane within
  //    20 degrees, the same point).
  // The lead is the best that fits, or the mirror plane when the screening cannot separate it from the
  // best (within `unseparated`): it then goes without the best and the unseparated ones. Its map is
  // mirror-symmetric warp for warp (exact asymmetry about 0), which the coarse field's levels under-rate
  // (their distortion); finished beside the best screened it won on every vest, turned or not (exact
  // 1.76-1.77 against 1.86-2.13; bench/notes.md, stop 32, auto9).
  const geom::SourceCandidate *first = nullptr, *mirror_plane = nullptr;
  for (const auto& c : screen.ranked)
    if (c.score.fits) {
      first = &c;
      break;
    }
  if (screen.mirror)
    for (const auto& c : screen.ranked)
      if (c.score.fits && c.spec.kind == geom::SourceKind::plane && c.score.asymmetry < 0.05 &&
          std::abs(normal_of(c).dot(screen.mirror->normal)) > 0.999) {
        mirror_plane = &c;
        break;
      }
  const bool mirror_leads = first && mirror_plane && !mirror_plane->score.rough &&
                            mirror_plane->score.total <= first->score.total + unseparated * std::abs(first->score.total);
  // The finalists, the mirror plane leading or not; `failed` (a lead the exact pipeline refused) is left out.
  const auto make_queue = [&](bool lead_mirror, const geom::SourceCandidate* failed) {
    std::vector<const geom::SourceCandidate*> queue;
    const auto take = [&](const geom::SourceCandidate& c) {
      if (&c == failed) return;
      for (const auto* q : queue)
        if (q == &c) return;
      if (queue.size() < finalists) queue.push_back(&c);
    };
    if (!first) return queue;
    const geom::SourceCandidate& lead = lead_mirror ? *mirror_plane : *first;
    take(lead);
    if (lead.spec.kind == geom::SourceKind::plane && axis_alignment(lead) <= 1 - 1e-9)
      for (const auto& c : screen.ranked)
        if (c.score.fits && axis_alignment(c) >= 1 - 1e-9 && std::abs(normal_of(c).dot(normal_of(lead))) >= std::cos(30 * std::numbers::pi / 180)) {
          take(c);
          break;
        }
    if (mirror_plane) take(*mirror_plane);
    for (const auto& c : screen.ranked) {
      if (lead_mirror || queue.size() >= finalists || c.score.rough || !c.score.fits || c.score.total > first->score.total + unseparated * std::abs(first->score.total)) break;
      bool repeat = false;
      for (const auto* q : queue) repeat = repeat || near_repeat(*q, c);
      if (!repeat) take(c);
    }
    return queue;
  };
  // Of two finished candidates that make the same job (warps and rows equal, totals within 2 %),
  // the one whose normal is nearer a coordinate axis.
  const auto preferred = [&](const geom::SourceCandidate& a, const geom::SourceCandidate& b) {
    const geom::SourceScore &x = a.score, &y = b.score;
    if (x.fits && y.fits && x.warps == y.warps && x.rows == y.rows &&
        std::abs(x.total - y.total) <= 0.02 * std::max(std::abs(x.total), std::abs(y.total)) &&
        std::abs(axis_alignment(a) - axis_alignment(b)) > 1e-6)
      return axis_alignment(a) > axis_alignment(b);
    return geom::better(x, y);
  };
  // The finalists are independent: each runs on its own thread (the machine's cores), and the results
  // are taken in queue order, so the choice does not depend on which finishes first.
  struct Finished {
    geom::SourceCandidate cand;
    std::optional<SurfaceResult> result;
    bool stopped = false;  ///< outclassed by another finalist after a dart round (FinalistRace)
  };
  // The surface's mirror partners, once for all finalists (the cut only appends vertices), made on a
  // thread of their own beside the finalists: a finalist reads them only for its score, at its end,
  // and its serial passes (isocurves to the knitting map) leave a core to them. None without a
  // mirror plane (no thread either); made here, first, when no thread can be started.
  const std::shared_future<std::vector<int>> partners =
      screen.mirror ? beside([&] { return geom::mirror_partners(prepared.mesh, *screen.mirror); }) : ready(std::vector<int>{});
  auto run_one = [&](geom::SourceCandidate cand, std::size_t i, FinalistRace& race) {
    SurfaceJob one = job;
    one.source = cand.spec;
    one.dump_after.clear();
    one.debug_dir.clear();
    one.after_dart_round = [&race, i](int darts) { race.after_darts(i, darts); };
    geom::WarpCurves g;
    Finished f;
    std::optional<double> total;
    try {
      SurfaceResult r = finish(one, prepared, fit, g, false);
      cand.score = score_of(job.source.bounds, r, g, partners.get());
      if (cand.score.fits) total = cand.score.total;
      f.result = std::move(r);
    } catch (const diag::UserError& e) {
      cand.score.fits = false;
      cand.score.why_not = first_message(e);
      cand.score.exact = true;
    } catch (const Outclassed&) {
      f.stopped = true;
    } catch (...) {
      race.done(i, std::nullopt);  // no other finalist waits for this one forever
      throw;
    }
    race.done(i, total);
    f.cand = std::move(cand);
    return f;
  };
  int stopped = 0;
  const auto finish_all = [&](const std::vector<const geom::SourceCandidate*>& queue) {
    if (queue.empty()) return;
    FinalistRace race(queue.size());
    // The first finalist runs on this thread, the others on threads of their own: this thread's
    // oneTBB arena holds the worker that shared the screening, and a finalist alone on a new
    // thread had its own arena, which the worker did not join: its field's two sides ran on one core.
    std::vector<std::future<Finished>> running;
    std::size_t started = queue.size();  // finalists 1 .. started - 1 run on threads of their own
    for (std::size_t i = 1; i < started; ++i) {
      try {
        running.push_back(std::async(std::launch::async, run_one, *queue[i], i, std::ref(race)));
      } catch (const std::system_error&) {
        // No thread to be had (a resource limit): this finalist and the ones after run on this
        // thread once the others are done. Until then they count as done, or one already running
        // would wait for them in after_darts while this thread waits for it (a hang).
        for (std::size_t j = i; j < queue.size(); ++j) race.done(j, std::nullopt);
        started = i;
      } catch (...) {
        for (std::size_t j = i; j < queue.size(); ++j) race.done(j, std::nullopt);
        race.done(0, std::nullopt);
        throw;
      }
    }
    std::vector<Finished> results;
    results.push_back(run_one(*queue[0], 0, race));
    for (std::size_t i = 1; i < started; ++i) results.push_back(running[i - 1].get());
    for (std::size_t i = started; i < queue.size(); ++i) {
      // Alone: the finished ones' totals can still stop it (it could not win against them).
      FinalistRace alone(queue.size());
      for (std::size_t j = 0; j < queue.size(); ++j)
        if (j != i)
          alone.done(j, j < results.size() && results[j].result && results[j].cand.score.fits
                            ? std::optional<double>(results[j].cand.score.total)
                            : std::nullopt);
      results.push_back(run_one(*queue[i], i, alone));
    }
    for (std::size_t i = 0; i < queue.size(); ++i) {
      Finished f = std::move(results[i]);
      if (f.stopped) {
        ++stopped;
        continue;
      }
      if (!f.result) {
        failures += fmt::format(" {}: {};", geom::recipe_text(f.cand.spec), f.cand.score.why_not);
        continue;
      }
      finished.push_back(f.cand);
      if (!best_cand || preferred(f.cand, *best_cand)) {
        best_cand = f.cand;
        best = std::move(f.result);
      }
    }
  };
  run.run("finish_candidates", [&] {
    finish_all(make_queue(mirror_leads, nullptr));
    // A leading mirror plane that the exact pipeline refused or that does not fit once exact (more
    // warps or rows than the machine's): the finalists it went without.
    if (mirror_leads && (!best_cand || !best_cand->score.fits)) finish_all(make_queue(false, mirror_plane));
    return 0;
  });
  if (!best_cand) {
    // Say the cause that holds for every candidate (too wide or too long for the machine in
    // every direction) rather than the first one's; suggest darts only when they would help.
    const geom::MachineBounds& bounds = job.source.bounds;
    // The fewest warps and rows from the screening mesh's scores: a rough copy's are cruder (on a
    // 300 x 300 mm plate a boundary arc screened rough counts 150 warps, the screening mesh 151 for
    // every candidate); the rough ones count only when no other has a field.
    int fewest_warps = 0, fewest_rows = 0;
    for (const bool rough : {false, true}) {
      for (const geom::SourceCandidate& c : screen.ranked) {
        if (c.score.rough != rough || c.score.warps < 2) continue;
        if (!fewest_warps || c.score.warps < fewest_warps) fewest_warps = c.score.warps;
        if (!fewest_rows || c.score.rows < fewest_rows) fewest_rows = c.score.rows;
      }
      if (fewest_warps) break;
    }
    bool darts_help = false;
    for (const geom::SourceCandidate& c : screen.ranked) {
      darts_help = darts_help || (c.score.darts > 0 && !job.auto_darts && (!bounds.warps || c.score.warps <= bounds.warps * 1.03) &&
                                  (!bounds.rows || c.score.rows <= bounds.rows));
    }
    std::string why, fix = "; give the source by hand, e.g. `source = plane(normal = [1, 0, 0])`";
    if (darts_help) fix += ", or allow darts with `darts = auto`";
    if (screen.ranked.empty()) {
      why = "no candidate meets the surface";
    } else if (bounds.warps && fewest_warps > bounds.warps * 1.03) {
      why = fmt::format("every candidate needs at least {} warps across, in every direction, and the machine has {}: "
                        "make the surface smaller or use a machine with more warps",
                        fewest_warps, bounds.warps);
      fix.clear();
    } else if (bounds.rows && fewest_rows > bounds.rows) {
      why = fmt::format("every candidate needs at least {} rows and the machine weaves at most {}: use a larger "
                        "stitch height or a smaller surface",
                        fewest_rows, bounds.rows);
      fix.clear();
    } else {
      why = failures.empty() ? fmt::format("the best screened candidate breaks a hard constraint: {}",
                                           screen.ranked.front().score.why_not)
                             : std::string("every finished candidate failed:") + failures;
    }
    throw diag::UserError(diag::Diagnostic::at(diag::Severity::error, job.source.where,
        fmt::format("source = auto: no candidate source makes a weavable piece ({}){}", why, fix)));
  }
  // With debug files or a dump asked for, the chosen one runs again with them (its files are the ones written).
  SurfaceResult out = std::move(*best);
  if (!job.debug_dir.empty() || !job.dump_after.empty()) {
    SurfaceJob chosen = job;
    chosen.source = best_cand->spec;
    geom::WarpCurves g;
    out = finish(chosen, prepared, fit, g);
  } else {
    out.lengths_png = lengths_picture(out.warps, job.stitch_height_mm);
  }
  SourceChoice choice;
  choice.chosen = *best_cand;
  choice.recipe = geom::recipe_text(best_cand->spec);
  choice.mirror = screen.mirror;
  choice.candidates = screen.candidates;
  choice.screened = screen.ranked;
  choice.coarse_faces = screen.coarse_faces;
  choice.rough_faces = screen.rough_faces;
  choice.fine = screen.fine;
  choice.finished = static_cast<int>(finished.size());
  choice.stopped = stopped;
  std::vector<geom::SourceCandidate> pool = finished;
  for (const auto& c : screen.ranked) {
    if (pool.size() >= 5 + finished.size()) break;
    bool seen = false;
    for (const auto& f : finished) seen = seen || geom::recipe_text(f.spec) == geom::recipe_text(c.spec);
    if (!seen) pool.push_back(c);
  }
  std::stable_sort(pool.begin(), pool.end(), [](const auto& a, const auto& b) {
    if (a.score.exact != b.score.exact) return a.score.exact;  // finished ones first: their scores are exact
    return geom::better(a.score, b.score);
  });
  pool.resize(std::min<std::size_t>(pool.size(), 5));
  choice.best = std::move(pool);
  // The report's timings: the prepared surface's, choose_source, finish_candidates, then the chosen candidate's own passes.
  timings.insert(timings.end(), out.timings.begin() + static_cast<std::ptrdiff_t>(prepared.timings.size()), out.timings.end());
  out.timings = std::move(timings);
  out.warnings.insert(out.warnings.begin(), diag::Diagnostic::at(diag::Severity::note, job.source.where,
      fmt::format("source = auto chose {} (score {:.3f}: {} warps, {} darts, stitch distortion {:.3f}, {} split warps, "
                  "asymmetry {:.2f}; {} candidates screened{} on {} faces, {} finished{}); pin it with `source = {}`",
                  choice.recipe, best_cand->score.total, best_cand->score.warps, best_cand->score.darts,
                  best_cand->score.distortion, best_cand->score.splits, best_cand->score.asymmetry, choice.candidates,
                  choice.rough_faces ? fmt::format(" on {} faces, the best {}", choice.rough_faces, choice.fine) : std::string(),
                  choice.coarse_faces, choice.finished,
                  stopped ? fmt::format(", {} stopped by its darts", stopped) : std::string(), choice.recipe)));
  out.choice = std::move(choice);
  return out;
}

}  // namespace

geom::SourceScore exact_score(const SurfaceJob& job, const geom::PreparedSurface& prepared, const geom::SourceSpec& spec,
                              const std::optional<geom::MirrorPlane>& mirror) {
  SurfaceJob one = job;
  one.source = spec;
  one.dump_after.clear();
  one.debug_dir.clear();
  geom::WarpCurves g;
  try {
    SurfaceResult r = finish(one, prepared, {}, g, false);
    return score_of(job.source.bounds, r, g, mirror ? geom::mirror_partners(prepared.mesh, *mirror) : std::vector<int>{});
  } catch (const diag::UserError& e) {
    geom::SourceScore s;
    s.exact = true;
    s.fits = false;
    s.why_not = first_message(e);
    return s;
  }
}

SurfaceResult compile_surface(const SurfaceJob& job, const FitHook& fit) {
  if (job.source.kind == SourceKind::automatic) return choose_and_compile(job, fit);
  geom::WarpCurves geometry;
  return finish(job, geom::prepare_surface(job), fit, geometry);
}

}  // namespace weave::compiler
