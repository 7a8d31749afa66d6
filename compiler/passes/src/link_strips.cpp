// Strip optimisation between neighbouring warps (pass "strips"); idea after Liu et al. 2021, own formulation.
#include "weave/compiler/link_strips.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "weave/diag/diagnostics.hpp"

namespace weave::compiler {

std::vector<int> StitchMesh::face_vertices(int f) const {
  const StitchFace& face = faces[static_cast<std::size_t>(f)];
  const int a = offset[static_cast<std::size_t>(face.column)];
  const int b = offset[static_cast<std::size_t>(face.column) + 1];
  switch (face.kind) {
    case FaceKind::quad:
      return {a + face.left_seg, b + face.right_seg, b + face.right_seg + 1, a + face.left_seg + 1};
    case FaceKind::tri_left: return {a + face.left_seg, b + face.apex, a + face.left_seg + 1};
    case FaceKind::tri_right: return {a + face.apex, b + face.right_seg, b + face.right_seg + 1};
  }
  return {};
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The steps of the strip graph in coarse units (di on the left warp, dk on the right).
enum Step : unsigned char { s11, s21, s31, s12, s13, start };
constexpr int kStepDi[] = {1, 2, 3, 1, 1};
constexpr int kStepDk[] = {1, 1, 1, 2, 3};

/// Unit tangents of a warp's samples (central differences, one-sided at the ends).
std::vector<Eigen::Vector3d> sample_tangents(const std::vector<Eigen::Vector3d>& P) {
  std::vector<Eigen::Vector3d> t(P.size(), Eigen::Vector3d::Zero());
  const std::size_t n = P.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d d = P[std::min(i + 1, n - 1)] - P[i > 0 ? i - 1 : 0];
    const double len = d.norm();
    if (len > 0) t[i] = d / len;
  }
  return t;
}

struct Strip {
  const std::vector<Eigen::Vector3d>& A;  // left warp samples
  const std::vector<Eigen::Vector3d>& B;  // right warp samples
  std::vector<Eigen::Vector3d> tA, tB;    // their unit tangents
  double shear_cost;                      // shear_weight * s_w per unit of sin(shear) beyond the lock
  double sin_lock;                        // sin(shear_lock_deg)
  /// A rung's length, plus its shear beyond the weave's lock: the rung is the row's weft
  /// between the two warps, so its angle to their tangent is the stitch's shear.
  double rung(int a, int b) const {
    const Eigen::Vector3d r = B[static_cast<std::size_t>(b)] - A[static_cast<std::size_t>(a)];
    const double len = r.norm();
    if (shear_cost <= 0 || len <= 0) return len;
    const Eigen::Vector3d t = tA[static_cast<std::size_t>(a)] + tB[static_cast<std::size_t>(b)];
    const double tn = t.norm();
    if (tn <= 0) return len;
    const double sin_shear = std::abs(r.dot(t)) / (len * tn);
    return len + shear_cost * std::max(0.0, sin_shear - sin_lock);
  }
};

/// Attraction term for a turn whose apex is at p, towards the same-side apices of the previous strip.
/// Beyond a few s_h the Gaussian is flat (exactly apex_weight s_w in doubles from d = 6.12 x 2 s_h: 12.2 mm at s_h = 1 mm), so
/// turns that cannot line up would all cost the same wherever they go, and which of two equally
/// good places a strip takes would be left to the order the path search meets them in; the tail
/// (apex_tail per mm of d, up to apex_tail_reach s_w) makes the one nearer the previous turn win.
double apex_term(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& previous, const LinkOptions& o) {
  if (previous.empty() || o.apex_weight <= 0) return 0.0;
  double best = kInf;
  for (const auto& q : previous) best = std::min(best, (p - q).squaredNorm());
  const double sw2 = o.stitch_width_mm * o.stitch_width_mm;
  const double d2 = std::max(0.0, best - sw2);
  const double sigma = 2.0 * o.stitch_height_mm;
  const double tail = std::max(0.0, o.apex_tail) * std::min(std::sqrt(d2), o.apex_tail_reach * o.stitch_width_mm);
  return o.apex_weight * o.stitch_width_mm * (1.0 - std::exp(-d2 / (sigma * sigma))) + tail;
}

struct StripResult {
  std::vector<StitchFace> faces;
  std::vector<Eigen::Vector3d> apex_left;   // apices of right-ending turns (on the right warp)
  std::vector<Eigen::Vector3d> apex_right;  // apices of left-ending turns (on the left warp)
  int uncovered = 0;
  bool linked = false;
};

/// Per coarse sample of warp w (sample 2c): 1 when a sample of warp `other` lies within `tol` (so a stitch
/// of the strip on w's other side could link it); all 0 without such a warp. The other warp is walked by
/// jumps, as link_one walks a row: the samples beyond q are no nearer to p than |p - q| less the length of
/// the polyline between them, so while that stays above tol they are skipped unread (the same answer as
/// testing every sample, in about O(samples within reach) a coarse sample instead of O(all)).
std::vector<char> coarse_reach(const SampledWarp& w, const SampledWarp* other, double tol) {
  std::vector<char> r(static_cast<std::size_t>(w.segments() / 2 + 1), 0);
  if (!other || other->points.empty()) return r;
  const std::vector<Eigen::Vector3d>& Q = other->points;
  std::vector<double> along(Q.size(), 0.0);  // the other warp's polyline length to each sample
  for (std::size_t m = 1; m < Q.size(); ++m) along[m] = along[m - 1] + (Q[m] - Q[m - 1]).norm();
  const double margin = 1e-9 * (along.back() + tol) + 1e-12;
  for (std::size_t c = 0; c < r.size(); ++c) {
    const Eigen::Vector3d& p = w.points[2 * c];
    for (std::size_t m = 0; m < Q.size();) {
      const double d2 = (p - Q[m]).squaredNorm();
      if (d2 < tol * tol) {
        r[c] = 1;
        break;
      }
      const double slack = std::sqrt(d2) - tol - margin;
      if (!(slack > 0)) {
        ++m;
        continue;
      }
      m = static_cast<std::size_t>(std::lower_bound(along.begin() + static_cast<std::ptrdiff_t>(m) + 1, along.end(), along[m] + slack) -
                                   along.begin());
    }
  }
  return r;
}

StripResult link_one(int column, const SampledWarp& left, const SampledWarp& right,
                     const std::vector<Eigen::Vector3d>& prev_apex_left,
                     const std::vector<Eigen::Vector3d>& prev_apex_right, const std::vector<char>& left_outer,
                     const std::vector<char>& right_outer, const LinkOptions& o) {
  const bool shear = o.shear_weight > 0;
  const double sin_lock = std::sin(o.shear_lock_deg * std::numbers::pi / 180.0);
  const Strip st{left.points,
                 right.points,
                 shear ? sample_tangents(left.points) : std::vector<Eigen::Vector3d>{},
                 shear ? sample_tangents(right.points) : std::vector<Eigen::Vector3d>{},
                 o.shear_weight * o.stitch_width_mm,
                 sin_lock};
  const int nA = left.segments(), nB = right.segments();
  const int mA = nA / 2, mB = nB / 2;
  const double tol = o.stitch_width_mm + 2.0 * o.stitch_height_mm;
  const double tol2 = tol * tol;
  // Leaving a coarse step unlinked must cost more than the dearest turn (rungs + full apex term with
  // its tail + its four rungs' full shear term), or strips far from earlier turns, or whose rows
  // slant, would rather drop stitches than turn.
  const double shear_max = std::max(0.0, o.shear_weight) * (1.0 - sin_lock);
  const double tail_max = std::max(0.0, o.apex_tail) * o.apex_tail_reach;
  const double skip =
      (o.skip_weight + std::max(0.0, o.apex_weight) + tail_max + 4.0 * shear_max) * o.stitch_width_mm;
  const double gap_skip = std::max(0.0, o.gap_skip_weight) * o.stitch_width_mm;
  const double end_skip = std::min(skip, std::max(0.0, o.end_skip_weight) * o.stitch_width_mm);
  const int W = mB + 1;
  // What a strip leaves unlinked before its start or after its end (di and dk coarse steps, from
  // i0 and k0 on): as many steps on both warps as the fewer of the two could have been linked (a skip
  // each); the rest of the longer warp lies beside the other's end, off the surface's edge, and
  // costs end_skip a step when every sample the longer warp leaves unlinked there (from the strip's
  // end to the bridge, the shared steps too) is within reach of the warp on its other side (the
  // strip there can weave them), else a skip (docs/knitmap.md, "Beside a gap").
  // Unreached coarse samples as prefix counts, so that "all of from..to reached" is O(1) per bridge.
  auto unreached_before = [](const std::vector<char>& outer) {
    std::vector<int> z(outer.size() + 1, 0);
    for (std::size_t c = 0; c < outer.size(); ++c) z[c + 1] = z[c] + (outer[c] ? 0 : 1);
    return z;
  };
  const std::vector<int> left_unreached = unreached_before(left_outer), right_unreached = unreached_before(right_outer);
  auto reached = [](const std::vector<int>& z, int from, int to) {
    return z[static_cast<std::size_t>(to) + 1] == z[static_cast<std::size_t>(from)];
  };
  auto ends_cost = [&](int i0, int di, int k0, int dk) {
    const bool cheap = di > dk ? reached(left_unreached, i0, i0 + di) : reached(right_unreached, k0, k0 + dk);
    return skip * 2.0 * std::min(di, dk) + (cheap ? end_skip : skip) * std::abs(di - dk);
  };

  auto coarse_dir = [](const std::vector<Eigen::Vector3d>& P, int i, int m) {
    const auto k = static_cast<std::size_t>(2 * i);
    return i < m ? Eigen::Vector3d(P[k + 2] - P[k]) : Eigen::Vector3d(P[k] - P[k - 2]);
  };

  // Candidate bridges, in lexicographic (i, k) order. A row i's bridges lie in a short band of k:
  // each row keeps the window [lo, hi] of its k and the bridges' ids in it (-1: no bridge), not a
  // whole (mA + 1) x (mB + 1) grid. Far from the band the row is walked by jumps: B's coarse
  // samples beyond k are no nearer to pa than |pa - pb_k| less the length of B between them, so
  // while that stays above tol (with a margin far above the rounding of the sums) they are skipped
  // unread; every sample that could be a bridge is tested as before.
  std::vector<double> along(static_cast<std::size_t>(mB + 1), 0.0);  // B's coarse polyline length to k
  for (int k = 1; k <= mB; ++k)
    along[static_cast<std::size_t>(k)] =
        along[static_cast<std::size_t>(k - 1)] + (st.B[static_cast<std::size_t>(2 * k)] - st.B[static_cast<std::size_t>(2 * k - 2)]).norm();
  const double margin = 1e-9 * (along.back() + tol) + 1e-12;
  struct Window {
    int lo = 1, hi = 0;  // k of the row's first and last bridge (lo > hi: none)
    std::size_t base = 0;
  };
  std::vector<Window> window(static_cast<std::size_t>(mA + 1));
  std::vector<int> window_ids;
  std::vector<std::pair<int, int>> nodes;
  std::vector<int> row_ks;
  for (int i = 0; i <= mA; ++i) {
    const Eigen::Vector3d& pa = st.A[static_cast<std::size_t>(2 * i)];
    const Eigen::Vector3d da = coarse_dir(st.A, i, mA);
    row_ks.clear();
    for (int k = 0; k <= mB;) {
      const Eigen::Vector3d& pb = st.B[static_cast<std::size_t>(2 * k)];
      const double d2 = (pa - pb).squaredNorm();
      if (d2 < tol2) {
        if (da.dot(coarse_dir(st.B, k, mB)) >= 0) row_ks.push_back(k);
        ++k;
        continue;
      }
      const double slack = std::sqrt(d2) - tol - margin;
      if (!(slack > 0)) {
        ++k;
        continue;
      }
      // The first sample beyond k whose distance along B reaches the slack: the ones before it are farther than tol.
      const auto next = std::lower_bound(along.begin() + k + 1, along.end(), along[static_cast<std::size_t>(k)] + slack);
      k = static_cast<int>(next - along.begin());
    }
    if (row_ks.empty()) continue;
    Window& w = window[static_cast<std::size_t>(i)];
    w.lo = row_ks.front();
    w.hi = row_ks.back();
    w.base = window_ids.size();
    window_ids.resize(window_ids.size() + static_cast<std::size_t>(w.hi - w.lo + 1), -1);
    for (int k : row_ks) {
      window_ids[w.base + static_cast<std::size_t>(k - w.lo)] = static_cast<int>(nodes.size());
      nodes.emplace_back(i, k);
    }
  }
  // The bridge at (i, k), or -1.
  auto node_at = [&](int i, int k) {
    const Window& w = window[static_cast<std::size_t>(i)];
    return k < w.lo || k > w.hi ? -1 : window_ids[w.base + static_cast<std::size_t>(k - w.lo)];
  };
  StripResult res;
  if (nodes.empty()) {
    res.uncovered = nA + nB;
    return res;
  }

  // Turn costs depend only on the apex sample: precompute per sample.
  std::vector<double> term_left(static_cast<std::size_t>(nB + 1), 0.0), term_right(static_cast<std::size_t>(nA + 1), 0.0);
  if (!prev_apex_left.empty())
    for (int b = 0; b <= nB; ++b) term_left[static_cast<std::size_t>(b)] = apex_term(st.B[static_cast<std::size_t>(b)], prev_apex_left, o);
  if (!prev_apex_right.empty())
    for (int a = 0; a <= nA; ++a) term_right[static_cast<std::size_t>(a)] = apex_term(st.A[static_cast<std::size_t>(a)], prev_apex_right, o);

  // A step from bridge u = (i, k) adds rungs between the fine samples a = 2i + x and b = 2k + y;
  // over the five steps they are twelve (x, y), most of them shared, each computed once per bridge
  // (the first time a step asks for it) and summed in the steps' own order: the same bits.
  constexpr int kRungs = 12;
  constexpr int kRungX[kRungs] = {1, 2, 3, 4, 5, 6, 1, 1, 1, 1, 2, 2};
  constexpr int kRungY[kRungs] = {1, 2, 2, 2, 2, 2, 2, 3, 4, 5, 4, 6};
  enum : int { r11, r22, r32, r42, r52, r62, r12, r13, r14, r15, r24, r26 };
  std::vector<double> rungs;  // per bridge, kRungs of them: NaN until computed
  auto step_cost = [&](int u, int i, int k, int s) -> double {
    double* memo = rungs.data() + static_cast<std::size_t>(u) * kRungs;
    auto r = [&](int j) {
      if (std::isnan(memo[j])) memo[j] = st.rung(2 * i + kRungX[j], 2 * k + kRungY[j]);
      return memo[j];
    };
    const int a = 2 * i, b = 2 * k;
    switch (s) {
      case s11: return r(r11) + r(r22);
      case s21: return r(r11) + r(r22) + r(r32) + r(r42) + term_left[static_cast<std::size_t>(b + 2)];
      case s31: {
        double c = r(r11);
        for (int x = r22; x <= r62; ++x) c += r(x);
        return o.steep_penalty * (c + term_left[static_cast<std::size_t>(b + 2)]);
      }
      case s12: return r(r11) + r(r12) + r(r13) + r(r24) + term_right[static_cast<std::size_t>(a + 1)];
      case s13: {
        double c = r(r26);
        c += r(r11);
        for (int y = r12; y <= r15; ++y) c += r(y);
        return o.steep_penalty * (c + term_right[static_cast<std::size_t>(a + 1)]);
      }
      default: return kInf;
    }
  };

  // Coarse steps of a warp that are gaps between pieces: only a skip may cross them.
  auto gap_in = [](const SampledWarp& w, int from, int count) {
    for (int c = from; c < from + count; ++c)
      if (w.gap[static_cast<std::size_t>(2 * c)]) return true;
    return false;
  };
  const bool any_gap = std::find(left.gap.begin(), left.gap.end(), 1) != left.gap.end() ||
                       std::find(right.gap.begin(), right.gap.end(), 1) != right.gap.end();
  // For a gap at coarse step g of one warp (lips P[2g], P[2g + 2]), the other warp's steps priced
  // when left unlinked beside it, as prefix sums over its coarse steps: gap_skip for a step whose
  // two ends lie between the lips (along the chord between them) and neither of which is a lip of
  // the other warp's own gap, else a skip. Computed once a gap, when first asked for.
  std::vector<std::vector<double>> left_prices(static_cast<std::size_t>(mA)), right_prices(static_cast<std::size_t>(mB));
  auto facing_prices = [&](std::vector<std::vector<double>>& memo, int g, const std::vector<Eigen::Vector3d>& P,
                           const SampledWarp& other, const std::vector<Eigen::Vector3d>& Q) -> const std::vector<double>& {
    auto& pre = memo[static_cast<std::size_t>(g)];
    if (!pre.empty()) return pre;
    const Eigen::Vector3d& a = P[static_cast<std::size_t>(2 * g)];
    const Eigen::Vector3d d = P[static_cast<std::size_t>(2 * g + 2)] - a;
    const double dd = std::max(d.squaredNorm(), 1e-12);
    auto between = [&](int q) {
      const double t = (Q[static_cast<std::size_t>(q)] - a).dot(d) / dd;
      return t > 0.0 && t < 1.0;
    };
    const int m = other.segments() / 2;
    auto is_gap = [&](int c) { return c >= 0 && c < m && other.gap[static_cast<std::size_t>(2 * c)]; };
    pre.assign(static_cast<std::size_t>(m + 1), 0.0);
    for (int c = 0; c < m; ++c) {
      const bool cheap = !is_gap(c) && !is_gap(c - 1) && !is_gap(c + 1) && between(2 * c) && between(2 * c + 2);
      pre[static_cast<std::size_t>(c + 1)] = pre[static_cast<std::size_t>(c)] + (cheap ? gap_skip : skip);
    }
    return pre;
  };

  // Shortest path in (i, k) order. Besides the stitch steps, a "jump" from any earlier
  // bridge (i2 <= i, k2 <= k) leaves the coarse steps in between unlinked at `skip` each;
  // its best origin is a running 2D prefix minimum of cost - skip (i + k), so a jump costs
  // O(1). The virtual origin (0, 0) with cost 0 makes any bridge a start.
  const std::size_t n = nodes.size();
  std::vector<double> cost(n, kInf);
  std::vector<int> pred(n, -1);
  std::vector<unsigned char> how(n, start);
  rungs.assign(n * kRungs, std::numeric_limits<double>::quiet_NaN());
  struct Best {
    double v = 0;  // min of cost - skip (i + k) over the dominated region; origin: 0
    int node = -1;
  };
  // The running minimum as one row, updated in place: before row i, cur[k] is row i - 1's minimum
  // over k2 <= k (non-increasing in k); row i's is min(that, its left neighbour's, row i's bridge),
  // ties to the row above. A row without bridges is the row above; one with bridges in [lo, hi] is
  // the row above up to lo - 1, the band recomputed, and beyond hi the band's last minimum F wherever
  // it is below the row above (strictly). Those tails are kept lazily: from `tail_from` on, a row is
  // merge(tail, cur[k]), written only where a later band reads it, and a newer tail replaces an
  // older one exactly when it is strictly below it (merge(F, merge(F', s)) is merge(F, s) when
  // F < F', merge(F', s) when F' <= F). The same minima and the same nodes, bit for bit, as the
  // full grid's recurrence, in O(band) a row.
  std::vector<Best> cur(static_cast<std::size_t>(W));
  auto merge = [](const Best& f, const Best& s) { return f.v < s.v ? f : s; };
  int tail_from = W;
  Best tail{kInf, -1};  // no tail yet: merge(tail, s) is s
  for (int i = 0; i <= mA; ++i) {
    const Window& win = window[static_cast<std::size_t>(i)];
    if (win.lo > win.hi) continue;
    if (tail_from <= win.hi) {  // the band reads the row above there
      for (int k = tail_from; k <= win.hi; ++k) cur[static_cast<std::size_t>(k)] = merge(tail, cur[static_cast<std::size_t>(k)]);
      tail_from = win.hi + 1;
    }
    for (int k = win.lo; k <= win.hi; ++k) {
      Best dom = cur[static_cast<std::size_t>(k)];  // i2 < i, k2 <= k
      if (k > 0 && cur[static_cast<std::size_t>(k) - 1].v < dom.v) dom = cur[static_cast<std::size_t>(k) - 1];
      const int v = node_at(i, k);
      if (v >= 0) {
        const std::size_t uv = static_cast<std::size_t>(v);
        cost[uv] = dom.v + skip * (i + k);
        pred[uv] = dom.node;
        how[uv] = start;
        if (const double c0 = ends_cost(0, i, 0, k); c0 < cost[uv]) {  // a start: below it, one warp's steps beside the other's end
          cost[uv] = c0;
          pred[uv] = -1;
        }
        for (int st_ = s11; st_ <= s13; ++st_) {
          const int pi = i - kStepDi[st_], pk = k - kStepDk[st_];
          if (pi < 0 || pk < 0) continue;
          const int u = node_at(pi, pk);
          if (u < 0 || cost[static_cast<std::size_t>(u)] == kInf) continue;
          if (any_gap && (gap_in(left, pi, kStepDi[st_]) || gap_in(right, pk, kStepDk[st_]))) continue;
          const double c = cost[static_cast<std::size_t>(u)] + step_cost(u, pi, pk, st_);
          if (c < cost[uv]) {
            cost[uv] = c;
            pred[uv] = u;
            how[uv] = static_cast<unsigned char>(st_);
          }
        }
        // Across a gap (one coarse step) of one warp, the other warp's steps beside it face the hole:
        // leaving them unlinked costs only `gap_skip` each, so the lips' last rungs need not slant
        // as far as a bridge reaches to save a full skip (docs/knitmap.md, "Beside a gap"). Where
        // the other warp has a gap of its own there, only its steps between the first warp's lips
        // are cheap, not the steps at its own lips nor its gap: a strip still turns at a lip.
        if (any_gap) {
          // From u, a bridge on the gap's near lip, leaving `beside` of the other warp's steps
          // unlinked: `beside` x gap_skip, or their prices (pre, prefix sums) when a gap is among them.
          auto across = [&](int u, const SampledWarp& other, const std::vector<double>& pre, int from, int to) {
            if (u < 0 || cost[static_cast<std::size_t>(u)] == kInf) return;
            const bool gaps = gap_in(other, from, to - from);
            const double beside = gaps ? pre[static_cast<std::size_t>(to)] - pre[static_cast<std::size_t>(from)]
                                       : gap_skip * (to - from);
            // None of them cheap: the plain jump (a skip a step) already priced it.
            if (gaps && beside > skip * (to - from) - 0.5 * (skip - gap_skip)) return;
            if (const double c = cost[static_cast<std::size_t>(u)] + skip + beside; c < cost[uv]) {
              cost[uv] = c;
              pred[uv] = u;
              how[uv] = start;
            }
          };
          if (i > 0 && left.gap[static_cast<std::size_t>(2 * (i - 1))]) {
            const auto& pre = facing_prices(left_prices, i - 1, st.A, right, st.B);
            const Window& above = window[static_cast<std::size_t>(i - 1)];  // row i - 1's bridges only
            for (int k2 = above.lo; k2 <= std::min(k, above.hi); ++k2) across(node_at(i - 1, k2), right, pre, k2, k);
          }
          if (k > 0 && right.gap[static_cast<std::size_t>(2 * (k - 1))]) {
            const auto& pre = facing_prices(right_prices, k - 1, st.B, left, st.A);
            for (int i2 = 0; i2 <= i; ++i2) across(node_at(i2, k - 1), left, pre, i2, i);
          }
        }
        const double val = cost[uv] - skip * (i + k);
        if (val < dom.v) dom = {val, v};
      }
      cur[static_cast<std::size_t>(k)] = dom;
    }
    // Beyond the band: F where it is below the row above. Below the lazy tail, F is the new tail
    // from hi + 1 on; else it is written out up to the tail, until it is not below (nothing after
    // that changes: the row above does not increase), and the tail stays.
    const Best f = cur[static_cast<std::size_t>(win.hi)];
    if (f.v < tail.v) {
      tail = f;
      tail_from = win.hi + 1;
    } else {
      for (int k = win.hi + 1; k < tail_from && f.v < cur[static_cast<std::size_t>(k)].v; ++k) cur[static_cast<std::size_t>(k)] = f;
    }
  }
  int best = -1;
  double best_cost = kInf;
  for (std::size_t v = 0; v < n; ++v) {
    const auto [i, k] = nodes[v];
    const double c = cost[v] + ends_cost(i, mA - i, k, mB - k);
    if (c < best_cost) {
      best_cost = c;
      best = static_cast<int>(v);
    }
  }
  WEAVE_ASSERT(best >= 0, "strip graph has no end node although it has nodes");

  std::vector<int> path;
  for (int v = best; v >= 0; v = pred[static_cast<std::size_t>(v)]) path.push_back(v);
  const auto [i0, k0] = nodes[static_cast<std::size_t>(path.back())];
  const auto [i1, k1] = nodes[static_cast<std::size_t>(path.front())];
  res.uncovered = 2 * (i0 + k0) + 2 * ((mA - i1) + (mB - k1));
  res.linked = true;

  auto quad = [&](int ls, int rs) { res.faces.push_back({column, FaceKind::quad, ls, rs, -1}); };
  auto tri_l = [&](int ls, int apex) { res.faces.push_back({column, FaceKind::tri_left, ls, -1, apex}); };
  auto tri_r = [&](int rs, int apex) { res.faces.push_back({column, FaceKind::tri_right, -1, rs, apex}); };
  for (std::size_t p = path.size() - 1; p-- > 0;) {
    const int v = path[p];
    const auto [pi, pk] = nodes[static_cast<std::size_t>(pred[static_cast<std::size_t>(v)])];
    const int a = 2 * pi, b = 2 * pk;
    const auto [ci, ck] = nodes[static_cast<std::size_t>(v)];
    switch (how[static_cast<std::size_t>(v)]) {
      case s11: quad(a, b); quad(a + 1, b + 1); break;
      case s21:
      case s31: {
        const int turns = how[static_cast<std::size_t>(v)] == s21 ? 2 : 4;
        quad(a, b);
        quad(a + 1, b + 1);
        for (int x = 0; x < turns; ++x) tri_l(a + 2 + x, b + 2);
        res.apex_left.push_back(st.B[static_cast<std::size_t>(b + 2)]);
        break;
      }
      case s12:
      case s13: {
        const int turns = how[static_cast<std::size_t>(v)] == s12 ? 2 : 4;
        quad(a, b);
        for (int y = 0; y < turns; ++y) tri_r(b + 1 + y, a + 1);
        quad(a + 1, b + 1 + turns);
        res.apex_right.push_back(st.A[static_cast<std::size_t>(a + 1)]);
        break;
      }
      default: res.uncovered += 2 * ((ci - pi) + (ck - pk)); break;  // a jump
    }
  }
  return res;
}

}  // namespace

StitchMesh link_strips(std::vector<SampledWarp> warps, const LinkOptions& options) {
  WEAVE_ASSERT(warps.size() >= 2, "linking needs at least two warps");
  StitchMesh mesh;
  mesh.offset.assign(warps.size() + 1, 0);
  for (std::size_t j = 0; j < warps.size(); ++j) {
    WEAVE_ASSERT(warps[j].segments() >= 2 && warps[j].segments() % 2 == 0, "warp samples must come in pairs");
    mesh.offset[j + 1] = mesh.offset[j] + static_cast<int>(warps[j].points.size());
  }
  const int M = static_cast<int>(warps.size()) - 1;
  mesh.columns.resize(static_cast<std::size_t>(M));
  mesh.uncovered.assign(static_cast<std::size_t>(M), 0);
  std::vector<Eigen::Vector3d> prev_left, prev_right;
  for (int j = 0; j < M; ++j) {
    const auto& L = warps[static_cast<std::size_t>(j)];
    const auto& R = warps[static_cast<std::size_t>(j) + 1];
    const double tol = options.stitch_width_mm + 2.0 * options.stitch_height_mm;
    const auto left_outer = coarse_reach(L, j > 0 ? &warps[static_cast<std::size_t>(j) - 1] : nullptr, tol);
    const auto right_outer = coarse_reach(R, j + 2 <= M ? &warps[static_cast<std::size_t>(j) + 2] : nullptr, tol);
    StripResult r = link_one(j, L, R, prev_left, prev_right, left_outer, right_outer, options);
    if (!r.linked)
      throw diag::UserError("warps " + std::to_string(j + 1) + " and " + std::to_string(j + 2) +
                            " never come within one stitch width plus two stitch heights of each other, so no "
                            "stitch can join them; check the surface and the source (isocurves must be one stitch "
                            "width apart)");
    // Postconditions: each side's segments used at most once, increasing bottom to top.
    int last_l = -1, last_r = -1;
    for (const StitchFace& f : r.faces) {
      if (f.left_seg >= 0) {
        WEAVE_ASSERT(f.left_seg > last_l && f.left_seg < L.segments(), "left segments out of order in strip");
        last_l = f.left_seg;
      }
      if (f.right_seg >= 0) {
        WEAVE_ASSERT(f.right_seg > last_r && f.right_seg < R.segments(), "right segments out of order in strip");
        last_r = f.right_seg;
      }
      WEAVE_ASSERT((f.left_seg < 0 || !L.gap[static_cast<std::size_t>(f.left_seg)]) &&
                       (f.right_seg < 0 || !R.gap[static_cast<std::size_t>(f.right_seg)]),
                   "a stitch lies on a gap between warp pieces");
      if (f.kind == FaceKind::tri_left) WEAVE_ASSERT(f.apex >= 0 && f.apex <= R.segments(), "apex off the right warp");
      if (f.kind == FaceKind::tri_right) WEAVE_ASSERT(f.apex >= 0 && f.apex <= L.segments(), "apex off the left warp");
      mesh.columns[static_cast<std::size_t>(j)].push_back(static_cast<int>(mesh.faces.size()));
      mesh.faces.push_back(f);
    }
    mesh.uncovered[static_cast<std::size_t>(j)] = r.uncovered;
    prev_left = std::move(r.apex_left);
    prev_right = std::move(r.apex_right);
  }
  mesh.warps = std::move(warps);
  return mesh;
}

}  // namespace weave::compiler
