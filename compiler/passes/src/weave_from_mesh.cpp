// The weaving map from the stitch mesh's warp usage (pass "weaving").
#include "weave/compiler/weave_from_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "weave/diag/diagnostics.hpp"

namespace weave::compiler {
namespace {

/// The floats' total for a warp woven `woven` stitch heights over pieces `length_mm` long with gaps
/// `gap_mm` long, all together: the warp's whole release (woven + floats) is rounded once, so
/// the floats take up what the woven pairs' rounding left (up to one s_h each way, as a kept short
/// piece's pair can), round((length + gaps) / s_h) - woven, but stay within one s_h of the gaps
/// (never short, never long by more than one). Without a gap of s_h / 2 or more (lips that meet:
/// a sewn dart), or with the woven count far from the pieces (a piece nobody uses), it is
/// round(gaps / s_h), the gaps on their own.
int float_total(double length_mm, double gap_mm, int woven, double s_h, bool lips_apart) {
  const double gaps = gap_mm / s_h;
  const int own = static_cast<int>(std::lround(gaps));
  if (!lips_apart || std::abs(length_mm / s_h - woven) > 1.0 + 1e-9) return own;
  const int lo = std::max(0, static_cast<int>(std::ceil(gaps - 1.0 - 1e-9)));
  const int hi = static_cast<int>(std::floor(gaps + 1.0 + 1e-9));
  return std::clamp(static_cast<int>(std::lround((length_mm + gap_mm) / s_h)) - woven, lo, hi);
}

/// The floats of warp j (0-based): its gaps between used pieces, each with the rows between its
/// lips and its share (largest remainder) of the warp's float total (float_total, from the
/// `woven` stitch heights its rows release on the surface). A gap across a dart's cut is one too:
/// its lips lie where the form has them, so a dart whose lips meet (gap near 0: the smallest
/// remainder) gets no release and stays sewn, one whose lips lie apart floats (a gap under s_h / 2
/// still gets one when the other gaps' remainders round the warp's total up).
std::vector<GapFloat> warp_floats(const SampledWarp& w, const std::vector<int>& seg_row, int j, int woven, double s_h) {
  std::vector<GapFloat> out;
  const int S = w.segments();
  for (int s = 0; s < S;) {
    if (!w.gap[static_cast<std::size_t>(s)]) {
      ++s;
      continue;
    }
    int e = s;
    while (e + 1 < S && w.gap[static_cast<std::size_t>(e + 1)]) ++e;
    GapFloat g;
    g.warp = j + 1;
    for (int t = 0; t < s; ++t) g.below = std::max(g.below, seg_row[static_cast<std::size_t>(t)]);
    for (int t = e + 1; t < S; ++t)
      if (const int r = seg_row[static_cast<std::size_t>(t)]; r > 0 && (g.above == 0 || r < g.above)) g.above = r;
    const Eigen::Vector3d& lip_below = w.points[static_cast<std::size_t>(s)];
    const Eigen::Vector3d& lip_above = w.points[static_cast<std::size_t>(e) + 1];
    g.gap_mm = (lip_above - lip_below).norm();
    if (g.below > 0 && g.above > g.below) {
      g.rows_free = g.above - g.below - 1;
      out.push_back(g);
    }
    s = e + 1;
  }
  double gap_mm = 0;
  bool lips_apart = false;
  for (const auto& g : out) gap_mm += g.gap_mm, lips_apart = lips_apart || g.gap_mm >= 0.5 * s_h;
  int left = float_total(w.length_mm, gap_mm, woven, s_h, lips_apart);
  std::vector<double> rest;
  for (auto& g : out) {
    g.releases = static_cast<int>(std::floor(g.gap_mm / s_h));
    left -= g.releases;
    rest.push_back(g.gap_mm / s_h - g.releases);
  }
  std::vector<std::size_t> order(out.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return rest[a] > rest[b]; });
  // Up to one more each from the largest remainders; one fewer from the smallest that has one.
  for (std::size_t k = 0; k < order.size() && left > 0; ++k, --left) ++out[order[k]].releases;
  for (std::size_t k = order.size(); k-- > 0 && left < 0;)
    if (out[order[k]].releases > 0) --out[order[k]].releases, ++left;
  return out;
}

}  // namespace

int float_releases_per_row(double s_h, std::optional<double> stitch_height_max_mm) {
  WEAVE_ASSERT(s_h > 0, "stitch height must be positive");
  if (!stitch_height_max_mm) return 1;
  // The W-code check's and the runtime's own limit (wcode::releases_fitting), so a whole number of
  // s_h (4 mm at s_h = 0.8 mm) allows that many and no cap is one the check refuses.
  return std::max(1, wcode::releases_fitting(s_h, *stitch_height_max_mm));
}

MeshWeaving weave_from_mesh(const StitchMesh& mesh, const KnitMapBuild& build, double s_h, int per_row) {
  WEAVE_ASSERT(per_row >= 1 && per_row <= wcode::kMaxReleasesPerRow, "a float releases 1 to kMaxReleasesPerRow a row");
  const int N = build.map.rows(), M = build.map.cols();
  WEAVE_ASSERT(M == mesh.columns_count() && build.face_row.size() == mesh.faces.size(),
               "the knitting map does not belong to this stitch mesh");
  MeshWeaving out;
  out.usage = wcode::WarpUsage(N, M + 1);
  // The segment row i uses on warp j, -1 for none: a row crosses each warp once.
  std::vector<int> seg(static_cast<std::size_t>(N) * static_cast<std::size_t>(M + 1), -1);
  std::vector<std::vector<char>> used(static_cast<std::size_t>(M + 1));
  for (int j = 0; j <= M; ++j) used[static_cast<std::size_t>(j)].assign(mesh.warps[static_cast<std::size_t>(j)].gap.size(), 0);
  auto use = [&](int row, int warp, int s) {  // 1-based row, 0-based warp
    const auto& gap = mesh.warps[static_cast<std::size_t>(warp)].gap;
    WEAVE_ASSERT(s >= 0 && s < static_cast<int>(gap.size()) && !gap[static_cast<std::size_t>(s)],
                 "a kept stitch uses a warp segment off the surface");
    int& at = seg[static_cast<std::size_t>(row - 1) * static_cast<std::size_t>(M + 1) + static_cast<std::size_t>(warp)];
    WEAVE_ASSERT(at < 0 || at == s, "knitting row " + std::to_string(row) + " uses two segments of warp " +
                                        std::to_string(warp + 1));
    at = s;
    out.usage.set(row, warp + 1);
    used[static_cast<std::size_t>(warp)][static_cast<std::size_t>(s)] = 1;
  };
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const int row = build.face_row[f];
    if (row == 0) continue;  // dropped by a repair
    const StitchFace& face = mesh.faces[f];
    if (face.left_seg >= 0) use(row, face.column, face.left_seg);
    if (face.right_seg >= 0) use(row, face.column + 1, face.right_seg);
  }
  out.unused_segments.resize(static_cast<std::size_t>(M + 1));
  for (int j = 0; j <= M; ++j) {
    const auto& gap = mesh.warps[static_cast<std::size_t>(j)].gap;
    int count = 0;
    for (std::size_t s = 0; s < gap.size(); ++s) {
      if (used[static_cast<std::size_t>(j)][s]) ++count;
      else if (!gap[s]) out.unused_segments[static_cast<std::size_t>(j)].push_back(static_cast<int>(s));
    }
    WEAVE_ASSERT(count == out.usage.count(j + 1), "warp " + std::to_string(j + 1) +
                                                      ": its used segments and the rows using it disagree");
  }
  out.weaving = wcode::build_weaving_map(build.map, out.usage);
  out.row_turns = wcode::released_span(out.weaving);

  out.float_mm.assign(static_cast<std::size_t>(M + 1), 0.0);
  out.float_stitches.assign(static_cast<std::size_t>(M + 1), 0);
  RowsBetween rows_between(build);
  for (int j = 0; j <= M; ++j) {
    std::vector<int> seg_row(mesh.warps[static_cast<std::size_t>(j)].gap.size(), 0);
    for (int i = 1; i <= N; ++i)
      if (const int s = seg[static_cast<std::size_t>(i - 1) * static_cast<std::size_t>(M + 1) + static_cast<std::size_t>(j)]; s >= 0)
        seg_row[static_cast<std::size_t>(s)] = i;
    for (GapFloat g : warp_floats(mesh.warps[static_cast<std::size_t>(j)], seg_row, j, out.usage.count(j + 1), s_h)) {
      out.float_mm[static_cast<std::size_t>(j)] += g.gap_mm;
      g.rows_most = rows_between.at_most(g.below, g.above);
      g.wanted = g.releases;
      g.per_row = per_row;
      g.releases = std::min(g.releases, g.rows_free * per_row);
      out.float_stitches[static_cast<std::size_t>(j)] += g.releases;
      // Evenly over the free rows: each floor(n / free), and the n mod free extra ones, t of them,
      // in row below + 1 + floor((t + 1/2) free / extra) (with n <= free: one in each such row).
      const int base = g.rows_free > 0 ? g.releases / g.rows_free : 0;
      const int extra = g.rows_free > 0 ? g.releases % g.rows_free : 0;
      std::vector<int> count(static_cast<std::size_t>(g.rows_free), base);
      for (int t = 0; t < extra; ++t)
        ++count[static_cast<std::size_t>(std::floor((t + 0.5) * g.rows_free / extra))];
      for (int r = 0; r < g.rows_free; ++r) {
        const int n = count[static_cast<std::size_t>(r)], row = g.below + 1 + r;
        if (n == 0) continue;
        WEAVE_ASSERT(!out.usage.used(row, j + 1), "a row between a gap's lips weaves the warp");
        WEAVE_ASSERT(n <= per_row, "a float row releases at most per_row");
        out.weaving.set(row + 1, j + 1, wcode::Weave::green);
        if (n > 1) out.weaving.set_releases(row + 1, j + 1, n);
      }
      out.floats.push_back(g);
    }
  }
  // Postcondition: only a float's cells release more than one stitch height a row.
  for (int i = 1; i <= N; ++i)
    for (int j = 1; j <= M + 1; ++j)
      WEAVE_ASSERT(out.weaving.releases(i + 1, j) <= 1 || !out.usage.used(i, j),
                   "a woven cell releases one stitch height a row");
  return out;
}

}  // namespace weave::compiler
