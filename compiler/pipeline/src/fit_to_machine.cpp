// The warps and rows limits of the machine, checked in one place for surfaces and charts alike.
#include "weave/pipeline/fit_to_machine.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>

#include <fmt/core.h>

#include "weave/diag/numbers.hpp"

namespace weave::pipeline {

// The memory model of estimate_job, fitted to the peak RSS of hemisphere compiles from 34k to
// 493k field triangles (bench/results.md, "compile memory"): about 650 bytes a triangle and a
// little per knitting-map cell, rounded up so that the estimate stays above the measure.
constexpr double kBytesPerFieldFace = 700;
constexpr double kBytesPerCell = 100;
constexpr double kBytesBase = 30e6;

void fit_warps(const std::string& piece, int warps, const lang::Machine& machine, const diag::Location& where,
               const std::string& detail, const std::string& hint) {
  if (warps <= machine.warps) return;
  throw diag::UserError(diag::Diagnostic::at(
      diag::Severity::error, where,
      fmt::format("piece `{}` needs {} warp threads{} but machine `{}` has {}{}", piece, warps, detail, machine.name,
                  machine.warps, hint)));
}

void fit_isocurves(const geom::SurfaceJob& job, const geom::WarpCurves& curves, const lang::Machine& machine) {
  const int warps = static_cast<int>(curves.curves.size());
  if (warps == 0) return;  // "narrower than one stitch width" is the geometry's own error
  fit_warps(job.piece, warps, machine, job.surface.where,
            fmt::format(" (distance {} to {} at {} stitch width)", diag::number(curves.curves.front().distance_mm, 1),
                        diag::mm(curves.curves.back().distance_mm), diag::mm(job.stitch_width_mm)),
            // The reed fixes the stitch width: suggest only what the recipe can change.
            fmt::format("; the reed fixes the stitch width at {}, so make the surface smaller (about {} % of its "
                        "size{}), turn the source so that the warps run along the surface's longer side, or use a "
                        "machine with more warps (e.g. `machine wide : {} {{ warps = {} }}`)",
                        diag::mm(machine.reed_pitch_mm),
                        diag::number(std::floor(100.0 * machine.warps / warps), 0),
                        job.surface.kind == geom::SurfaceKind::mesh_file
                            ? fmt::format(": multiply the mesh's `scale` by {}",
                                          diag::number(std::floor(100.0 * machine.warps / warps) / 100, 2))
                            : "",
                        machine.name, warps));
}

void fit_rows(const std::string& piece, int rows, const lang::Machine& machine, const diag::Location& where) {
  if (rows <= machine.max_rows) return;
  throw diag::UserError(diag::Diagnostic::at(
      diag::Severity::error, where,
      fmt::format("piece `{}` needs {} weft rows but machine `{}` weaves at most {}", piece, rows, machine.name,
                  machine.max_rows)));
}

namespace {

double largest_side(const geom::SurfaceMeasure& m) { return std::max({m.size_mm[0], m.size_mm[1], m.size_mm[2]}); }

std::string box(const geom::SurfaceMeasure& m, double factor) {
  return fmt::format("{} x {} x {} mm", diag::number(m.size_mm[0] * factor, 1), diag::number(m.size_mm[1] * factor, 1),
                     diag::number(m.size_mm[2] * factor, 1));
}

std::string units_as_written(const lang::Surface& s) {
  return s.scale == 1 ? fmt::format("`units = {}`", s.units) : fmt::format("`units = {}, scale = {}`", s.units, diag::number(s.scale));
}

// The mesh's size, and what to write when it is implausible for `machine` (a mesh modelled in
// cm, m or inches read as mm, or the other way round).
void size_notes(const lang::Piece& piece, const geom::SurfaceMeasure& m, const lang::Machine& machine,
                std::vector<diag::Diagnostic>& notes) {
  const lang::Surface& s = *piece.surface;
  const double side = largest_side(m);
  const double wide_mm = machine.warps * machine.reed_pitch_mm;
  const double long_mm = machine.max_rows * piece.stitch_height_mm;
  const double across = side / machine.reed_pitch_mm;
  const bool small = across < 16;
  const bool large = side > 2 * std::max(wide_mm, long_mm);
  const std::string size = fmt::format("mesh `{}` is {} at {}", s.path, box(m, 1), units_as_written(s));
  if (!small && !large) {
    notes.push_back(diag::Diagnostic::at(diag::Severity::note, s.where, size));
    return;
  }
  // The unit it was probably modelled in: the first whose size fits the machine.
  struct Unit {
    const char* name;
    double mm;
  };
  static const Unit units[] = {{"mm", 1}, {"cm", 10}, {"in", 25.4}, {"m", 1000}};
  double now = 1;
  for (const Unit& u : units)
    if (s.units == u.name) now = u.mm;
  std::string hint;
  for (const Unit& u : units) {
    const double f = u.mm / now;
    if (f == 1 || (small && f < 1) || (large && f > 1)) continue;
    const double side2 = side * f;
    if (side2 / machine.reed_pitch_mm < 16 || side2 > 2 * std::max(wide_mm, long_mm)) continue;
    const std::string write = std::string(u.name) == "in"
                                  ? fmt::format("`units = mm, scale = {}`", diag::number(25.4 * s.scale))
                                  : fmt::format("`units = {}`", u.name);
    hint = fmt::format("; if it was modelled in {}, write {} ({})",
                       std::string(u.name) == "in" ? "inches" : u.name, write, box(m, f));
    break;
  }
  notes.push_back(diag::Diagnostic::at(
      diag::Severity::warning, s.where,
      small ? fmt::format("{}: about {} across, small for machine `{}` ({} at {}){}", size,
                          diag::count(std::llround(across), "warp"), machine.name, diag::count(machine.warps, "warp"),
                          diag::mm(machine.reed_pitch_mm), hint)
            : fmt::format("{}: larger than machine `{}` weaves ({} wide, at most {} long){}", size, machine.name,
                          diag::mm(wide_mm), diag::mm(long_mm), hint)));
}

}  // namespace

JobEstimate estimate_job(const lang::Piece& piece, const geom::SurfaceMeasure& m) {
  JobEstimate e;
  // A geodesic across the piece is taken as 1.5 times its bounding box's largest side (the
  // analyzer's estimate for a parametric surface uses the catalogue's longest path).
  e.rows = largest_side(m) * 1.5 / piece.stitch_height_mm;
  e.cells = m.area_mm2 / (piece.stitch_width_mm * piece.stitch_height_mm);
  e.warps = e.rows > 0 ? e.cells / e.rows : 0;
  e.field_faces = m.field_faces;
  e.bytes = kBytesPerFieldFace * e.field_faces + kBytesPerCell * e.cells + kBytesBase;
  return e;
}

double memory_budget_bytes() {
  double budget = 8.0 * (1ull << 30);
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && page > 0) budget = std::min(budget, 0.5 * static_cast<double>(pages) * static_cast<double>(page));
  struct rlimit lim {};
  if (::getrlimit(RLIMIT_AS, &lim) == 0 && lim.rlim_cur != RLIM_INFINITY)
    budget = std::min(budget, 0.5 * static_cast<double>(lim.rlim_cur));
  return budget;
}

void fit_surface(const lang::Piece& piece, const geom::SurfaceMeasure& m, const lang::Machine& machine,
                 std::vector<diag::Diagnostic>& notes) {
  std::vector<diag::Diagnostic> size;
  if (m.mesh_file) size_notes(piece, m, machine, size);
  // A refusal carries the size notes: a mesh read in the wrong unit is the likely cause.
  const auto refuse = [&](std::string message) {
    diag::Diagnostics d;
    d.add(diag::Diagnostic::at(diag::Severity::error, piece.stitch_height_where, std::move(message)));
    for (diag::Diagnostic& n : size) {
      n.severity = diag::Severity::note;
      d.add(std::move(n));
    }
    throw diag::UserError(std::move(d));
  };
  const JobEstimate e = estimate_job(piece, m);
  const double budget = memory_budget_bytes();
  if (e.bytes > budget) {
    const double shrink = std::sqrt(budget / e.bytes);  // memory goes with the area over the stitch
    refuse(
        fmt::format("this piece is too large to compile in memory: at {} by {} its {} mm2 make about {} warps x {} "
                    "rows ({} stitches) and a geodesic field on {} triangles, about {} MB, more than the {} MB "
                    "weave may use here; use a larger stitch (both sides about {} times larger) or a smaller "
                    "surface (about {} % of its size)",
                    diag::mm(piece.stitch_width_mm), diag::mm(piece.stitch_height_mm), diag::number(m.area_mm2, 0),
                    diag::number(std::round(e.warps), 0), diag::number(std::round(e.rows), 0),
                    diag::number(std::round(e.cells), 0), diag::number(std::round(e.field_faces), 0),
                    diag::number(std::round(e.bytes / 1e6), 0), diag::number(std::round(budget / 1e6), 0),
                    diag::number(std::ceil(10 / shrink) / 10, 1), diag::number(std::floor(100 * shrink), 0)));
  }
  if (m.mesh_file && e.rows > machine.max_rows)
    refuse(fmt::format("stitch height {} would need about {} for this surface; machine `{}` weaves at most {} "
                       "(use a larger stitch height)",
                       diag::mm(piece.stitch_height_mm), diag::count(std::llround(e.rows), "row"), machine.name,
                       machine.max_rows));
  for (diag::Diagnostic& n : size) notes.push_back(std::move(n));
}

}  // namespace weave::pipeline
