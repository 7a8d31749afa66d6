// Length control: column stitch counts and per-warp mapped lengths from the knitting map (pass "lengths").
#include "weave/compiler/length_control.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "weave/diag/numbers.hpp"
#include "weave/wcode/weaving_map.hpp"

namespace weave::compiler {

std::vector<ColumnBound> column_bounds(const std::vector<double>& L, double s_h) {
  std::vector<ColumnBound> out;
  for (std::size_t j = 0; j + 1 < L.size(); ++j) {
    ColumnBound b;
    b.lo = std::min(L[j], L[j + 1]) / s_h;
    b.hi = std::max(L[j], L[j + 1]) / s_h;
    b.slack = std::max(2.0, 0.03 * b.hi);
    out.push_back(b);
  }
  return out;
}

std::vector<int> chart_woven_stitches(const wcode::KnitMap& K) {
  const int N = K.rows(), M = K.cols();
  std::vector<int> warp_count(static_cast<std::size_t>(M) + 1, 0);
  for (int i = 1; i <= N; ++i) {
    int last = 0;
    for (int j = 1; j <= M; ++j) {
      const wcode::Cell c = K.at(i, j);
      if (c != wcode::Cell::white) last = j;
      if (wcode::is_stitch(c)) ++warp_count[static_cast<std::size_t>(j) - 1];
    }
    // Step 3: the warp right of the row's last non-white cell copies it; it releases if that is a stitch.
    if (last >= 1 && wcode::is_stitch(K.at(i, last)) && (last == M || K.at(i, last + 1) == wcode::Cell::white))
      ++warp_count[static_cast<std::size_t>(last)];
  }
  return warp_count;
}

LengthReport length_control(const wcode::KnitMap& K, const std::vector<double>& L, const std::vector<double>& D,
                            double s_h, const diag::Location& where) {
  return length_control(K, chart_woven_stitches(K), L, D, s_h, where, {});
}

LengthReport length_control(const wcode::KnitMap& K, const std::vector<int>& woven, const std::vector<double>& L,
                            const std::vector<double>& D, double s_h, const diag::Location& where,
                            const std::vector<std::string>& places, const std::vector<int>& held,
                            const std::vector<double>& float_mm, const std::vector<int>& float_stitches,
                            const std::vector<FloatRows>& float_rows, const FloatLimit& limit) {
  const int N = K.rows(), M = K.cols();
  WEAVE_ASSERT(static_cast<int>(L.size()) == M + 1 && D.size() == L.size() && woven.size() == L.size(),
               "one length and one stitch count per warp");
  WEAVE_ASSERT(places.empty() || places.size() == L.size(), "one place per warp, or none");
  WEAVE_ASSERT(held.empty() || static_cast<int>(held.size()) == M, "one held count per column, or none");
  WEAVE_ASSERT(float_mm.size() == float_stitches.size() && (float_mm.empty() || float_mm.size() == L.size()),
               "one float length and count per warp, or none");
  WEAVE_ASSERT(float_rows.empty() || float_rows.size() == L.size(), "one float row count per warp, or none");
  LengthReport rep;
  rep.column_stitches.assign(static_cast<std::size_t>(M), 0);
  for (int i = 1; i <= N; ++i)
    for (int j = 1; j <= M; ++j)
      if (wcode::is_stitch(K.at(i, j))) ++rep.column_stitches[static_cast<std::size_t>(j) - 1];
  const auto bounds = column_bounds(L, s_h);
  for (int j = 0; j < M; ++j) {
    const auto& b = bounds[static_cast<std::size_t>(j)];
    const int h = held.empty() ? 0 : held[static_cast<std::size_t>(j)];
    const double n = rep.column_stitches[static_cast<std::size_t>(j)] - h;
    const double excess = std::max({0.0, b.lo - n, n - b.hi}) - b.slack;
    if (excess > 0) {
      rep.warnings.push_back(diag::Diagnostic::at(
          diag::Severity::warning, where,
          fmt::format("column {} has {} stitches{} but its warps need {:.1f} to {:.1f} (+-{:.1f}): the short rows "
                      "could not follow the surface there; a finer mesh or a different source may help",
                      j + 1, static_cast<int>(n),
                      h > 0 ? fmt::format(" (and {} half-row stitches that hold their warps)", h) : std::string(),
                      b.lo, b.hi, b.slack)));
      if (excess > rep.worst_column_excess) {
        rep.worst_column_excess = excess;
        rep.worst_column = j + 1;
      }
    }
  }
  constexpr double kLongWarpMm = 20.0;
  std::vector<std::string> short_floats;
  std::vector<std::string> roomy;  // short floats that some row order could give more rows
  for (int j = 1; j <= M + 1; ++j) {
    const auto k = static_cast<std::size_t>(j) - 1;
    WarpResult w;
    w.index = j;
    w.distance_mm = D[k];
    w.length_mm = L[k];
    w.float_mm = float_mm.empty() ? 0.0 : float_mm[k];
    w.float_stitches = float_stitches.empty() ? 0 : float_stitches[k];
    w.stitches = woven[k];
    w.mapped_length_mm = w.stitches * s_h;
    const double on_surface = (w.stitches - w.float_stitches) * s_h;
    const double err = std::abs(on_surface - w.length_mm);
    if (w.float_stitches * s_h < w.float_mm - s_h * (1 + 1e-9)) {
      ++rep.floats_short;
      if (float_rows.empty()) {
        short_floats.push_back(fmt::format("{} ({:.1f} of {:.1f} mm)", j, w.float_stitches * s_h, w.float_mm));
      } else {
        const FloatRows& fr = float_rows[k];
        short_floats.push_back(fmt::format("{} ({:.1f} of {:.1f} mm; {} for {}, at most {} in any row order)",
                                           j, w.float_stitches * s_h, w.float_mm, diag::count(fr.between, "row"),
                                           diag::count(fr.wanted, "release"), fr.most));
        if (fr.most > fr.between) roomy.push_back(fmt::format("{} (up to {} rows)", j, fr.most));
      }
    }
    const bool within = err <= s_h * (1 + 1e-9);
    rep.warps_within_one_stitch += within;
    if (w.length_mm >= kLongWarpMm) {
      ++rep.warps_20mm;
      rep.warps_20mm_within_one_stitch += within;
    }
    if (w.length_mm >= kLongWarpMm) {
      // Every release, floats included, against the warp's length with its gaps bridged.
      const double released = std::abs(w.mapped_length_mm - (w.length_mm + w.float_mm)) / s_h;
      rep.warps_20mm_released_within_one_stitch += released <= 1 + 1e-9;
      if (rep.worst_released_warp == 0 || released > rep.worst_released_error_stitches) {
        rep.worst_released_error_stitches = released;
        rep.worst_released_warp = j;
      }
    }
    if (err > rep.worst_warp_error_mm) {
      rep.worst_warp_error_mm = err;
      rep.worst_warp_error_stitches = err / s_h;
      rep.worst_warp = j;
    }
    // A warp shorter than two stitch heights still gets one segment pair (two stitches): say so.
    const std::string place = !places.empty() && places[k].empty() && w.length_mm < 2 * s_h
                                  ? "every warp is woven at least two stitches, as one segment pair"
                                  : places.empty() ? std::string() : places[k];
    if (!within && !places.empty())
      rep.warnings.push_back(diag::Diagnostic::at(
          diag::Severity::warning, where,
          fmt::format("warp {} of {} ({:+.1f} mm from the source) is woven {} stitches = {:.1f} mm{} but its isocurve is "
                      "{:.1f} mm long ({:.1f} stitches {}){}{}",
                      j, M + 1, w.distance_mm, w.stitches - w.float_stitches, on_surface,
                      w.float_stitches > 0 ? fmt::format(" on the surface (and {} float releases across its gaps)", w.float_stitches)
                                           : std::string(),
                      w.length_mm, err / s_h, on_surface < w.length_mm ? "short" : "too long", place.empty() ? "" : ": ",
                      place)));
    rep.warps.push_back(w);
  }
  if (!short_floats.empty()) {
    // The rows beside a gap, the releases it needs and (below kMaxReleasesPerRow) the releases a row
    // may carry all scale with 1 / s_h: a smaller stitch height helps only through the last. What
    // else helps depends on whether the row order or the stitch mesh set the rows.
    const std::string rows_said =
        float_rows.empty()
            ? std::string("the rows woven beside the gap decide its length")
        : roomy.empty()
            ? std::string("no row order has more rows there (the stitch mesh puts every other row below a lower lip or "
                          "above an upper one)")
            : fmt::format("a row order the stitch mesh allows has more rows there for warp {}, but the knitting map's "
                          "order (rule 4's turns first) did not take it",
                          fmt::join(roomy, ", "));
    const std::string per_row_said =
        limit.per_row >= wcode::kMaxReleasesPerRow
            ? fmt::format("{} releases a row is the most the W-code has (C lines a row)", limit.per_row)
        : limit.stitch_height_max_mm
            ? std::string("a smaller stitch height, or a machine with a larger `stitch_height_max` (the profile's "
                          "`stitch_height_max_mm`), releases more a row")
            : std::string("with a machine, a float releases up to its `stitch_height_max` a row");
    const std::string cap =
        limit.stitch_height_max_mm
            ? fmt::format("at most {} a row: the machine's stitch_height_max, {}, over s_h, {}, and at most {} C lines",
                          diag::count(limit.per_row, "stitch height"), diag::mm(*limit.stitch_height_max_mm), diag::mm(s_h),
                          wcode::kMaxReleasesPerRow)
            : fmt::format("at most {} a row: no machine given", diag::count(limit.per_row, "stitch height"));
    rep.warnings.push_back(diag::Diagnostic::at(
        diag::Severity::warning, where,
        fmt::format("{} float shorter than the gap it crosses by more than one stitch height (warp: float of gap): {}; "
                    "fewer rows lie between the gap's lips than the gap needs, even releasing in every one of them as "
                    "much as a row may ({}), so the fabric is held short across it; {}; {}; moving the gap (another "
                    "source, or at a dart a `dart from P to boundary` line in place of `darts = auto`) lengthens the float",
                    short_floats.size() == 1 ? "a warp's" : fmt::format("{} warps'", short_floats.size()),
                    fmt::format("{}", fmt::join(short_floats, ", ")), cap, rows_said, per_row_said)));
  }
  return rep;
}

}  // namespace weave::compiler
