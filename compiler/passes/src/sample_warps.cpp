// Arc-length resampling of warp isocurves (pass "samples").
#include "weave/compiler/sample_warps.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "weave/diag/diagnostics.hpp"

namespace weave::compiler {
namespace {

/// Samples `count + 1` points at equal arc length along `pts` (cumulative lengths `cum`).
std::vector<Eigen::Vector3d> resample(const std::vector<Eigen::Vector3d>& pts, const std::vector<double>& cum,
                                      int count) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(static_cast<std::size_t>(count) + 1);
  const double total = cum.back();
  out.push_back(pts.front());
  std::size_t seg = 0;  // current input segment [seg, seg+1]
  for (int i = 1; i < count; ++i) {
    const double s = total * static_cast<double>(i) / static_cast<double>(count);
    while (seg + 2 < cum.size() && cum[seg + 1] < s) ++seg;
    const double len = cum[seg + 1] - cum[seg];
    const double t = len > 0 ? (s - cum[seg]) / len : 0.0;
    out.push_back(pts[seg] + std::clamp(t, 0.0, 1.0) * (pts[seg + 1] - pts[seg]));
  }
  out.push_back(pts.back());
  return out;
}

/// A share's squared error over its segments: each of a piece's 2 p segments is |L / (2 p s_h) - 1|
/// = |e / p - 1| off the one s_h it releases (e = L / 2 s_h its exact pairs), so the piece weighs
/// 2 p (e / p - 1)^2 = 2 (e - p)^2 / p: the warp's elastic energy, in units of its stiffness, were
/// every segment laid at its length.
double squared_error(const std::vector<double>& exact, const std::vector<int>& pairs) {
  double sum = 0;
  for (std::size_t p = 0; p < exact.size(); ++p) sum += 2.0 * (exact[p] - pairs[p]) * (exact[p] - pairs[p]) / pairs[p];
  return sum;
}

/// The pairs for `want` in all (at least one a piece) of least squared error, or `lr` (largest
/// remainder) where it is as good. The error is convex and separable in the pairs, so one pair at
/// a time to the piece it lowers the most, e^2 / (p (p + 1)) - 1, is optimal (Huntington-Hill's
/// rule, rounding e at sqrt(p (p + 1))); ties go to the first piece.
std::vector<int> least_squared_error(const std::vector<double>& exact, int want, const std::vector<int>& lr) {
  const std::size_t n = exact.size();
  std::vector<int> pairs(n, 1);
  for (int have = static_cast<int>(n); have < want; ++have) {
    std::size_t best = 0;
    double gain = -1e300;
    for (std::size_t p = 0; p < n; ++p)
      if (const double g = exact[p] * exact[p] / (static_cast<double>(pairs[p]) * (pairs[p] + 1)); g > gain) gain = g, best = p;
    ++pairs[best];
  }
  return squared_error(exact, lr) <= squared_error(exact, pairs) + 1e-9 ? lr : pairs;
}

/// Segment pairs per piece of lengths `len`: the warp's total is round(sum / 2 s_h) (at least one
/// per piece), so that the whole warp, not each piece on its own, is within one stitch of its
/// length; shared out by least squared error over the segments (each segment releases one s_h, so
/// a piece of 7.71 pairs given 7 is woven 10 % short across its 14 segments, given 8 3.6 % long),
/// by largest remainder where that is as good.
std::vector<int> pairs_per_piece(const std::vector<double>& len, double s_h) {
  const std::size_t n = len.size();
  double total = 0;
  for (double l : len) total += l;
  const int want = std::max(static_cast<int>(n), static_cast<int>(std::lround(total / (2.0 * s_h))));
  std::vector<int> pairs(n);
  std::vector<double> exact(n);
  std::vector<std::pair<double, std::size_t>> rest;
  int have = 0;
  for (std::size_t p = 0; p < n; ++p) {
    exact[p] = len[p] / (2.0 * s_h);
    pairs[p] = std::max(1, static_cast<int>(std::floor(exact[p])));
    have += pairs[p];
    rest.emplace_back(exact[p] - pairs[p], p);
  }
  std::sort(rest.begin(), rest.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (std::size_t k = 0; have < want; k = (k + 1) % n, ++have) ++pairs[rest[k].second];
  // Pieces shorter than one pair still get one: take the surplus back from the smallest remainders.
  for (std::size_t k = n; have > want && k-- > 0;)
    if (pairs[rest[k].second] > 1) --pairs[rest[k].second], --have;
  if (n == 1 || have != want) return pairs;
  return least_squared_error(exact, want, pairs);
}

}  // namespace

std::vector<SampledWarp> sample_warps(const std::vector<WarpPolyline>& polylines, double s_h) {
  WEAVE_ASSERT(s_h > 0, "stitch height must be positive");
  std::vector<SampledWarp> out;
  out.reserve(polylines.size());
  std::vector<double> cum;
  std::vector<Eigen::Vector3d> piece;
  for (std::size_t w = 0; w < polylines.size(); ++w) {
    const auto& pl = polylines[w];
    const auto& begins = pl.piece_begin;
    WEAVE_ASSERT(!begins.empty() && begins.front() == 0, "warp " + std::to_string(w + 1) + ": pieces must start at point 0");
    SampledWarp sw;
    sw.distance_mm = pl.distance_mm;
    auto piece_range = [&](std::size_t p) {
      const std::size_t b = static_cast<std::size_t>(begins[p]);
      const std::size_t e = p + 1 < begins.size() ? static_cast<std::size_t>(begins[p + 1]) : pl.points.size();
      WEAVE_ASSERT(e <= pl.points.size() && e >= b + 2,
                   "warp " + std::to_string(w + 1) + " has a piece with fewer than two points");
      return std::pair(b, e);
    };
    std::vector<double> piece_len;
    for (std::size_t p = 0; p < begins.size(); ++p) {
      const auto [b, e] = piece_range(p);
      double l = 0;
      for (std::size_t i = b + 1; i < e; ++i) l += (pl.points[i] - pl.points[i - 1]).norm();
      piece_len.push_back(l);
    }
    const std::vector<int> piece_pairs = pairs_per_piece(piece_len, s_h);
    for (std::size_t p = 0; p < begins.size(); ++p) {
      const auto [b, e] = piece_range(p);
      piece.assign(pl.points.begin() + static_cast<long>(b), pl.points.begin() + static_cast<long>(e));
      cum.assign(piece.size(), 0.0);
      for (std::size_t i = 1; i < piece.size(); ++i) cum[i] = cum[i - 1] + (piece[i] - piece[i - 1]).norm();
      const double length = cum.back();
      const int pairs = piece_pairs[p];
      const auto samples = resample(piece, cum, 2 * pairs);
      if (p > 0) {  // the gap: two off-surface segments through the chord's midpoint
        const Eigen::Vector3d mid = 0.5 * (sw.points.back() + samples.front());
        sw.points.push_back(mid);
        sw.gap.insert(sw.gap.end(), 2, 1);
      }
      sw.points.insert(sw.points.end(), samples.begin(), samples.end());
      sw.gap.insert(sw.gap.end(), static_cast<std::size_t>(2 * pairs), 0);
      sw.length_mm += length;
    }
    WEAVE_ASSERT(sw.segments() % 2 == 0 && sw.segments() >= 2 && sw.gap.size() == static_cast<std::size_t>(sw.segments()),
                 "sampling produced an odd segment count");
    WEAVE_ASSERT(sw.points.front() == pl.points.front() && sw.points.back() == pl.points.back(),
                 "sampling moved a warp's ends");
    out.push_back(std::move(sw));
  }
  return out;
}

}  // namespace weave::compiler
