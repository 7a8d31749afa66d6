// Row tracing, row ordering and rule-4 repair into the knitting map (pass "knitmap").
#include "weave/compiler/build_knit_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <tuple>

#include "weave/diag/diagnostics.hpp"
#include "weave/wcode/knit_rules.hpp"

namespace weave::compiler {
namespace {

using wcode::Cell;
constexpr double kInf = std::numeric_limits<double>::infinity();
// What a repair pays for each warp segment it leaves without a stitch (a warp a stitch short), in the
// units of the column terms: more than a half row outside a column's span plus a stitch of band excess.
constexpr double kWarpStitchCost = 2.0;

struct Row {
  int first = 0, last = 0;  // 0-based columns
  std::vector<int> faces;   // faces[c - first]
};

struct Traced {
  std::vector<Row> rows;
  std::vector<int> row_of;                  // per face
  std::vector<std::vector<int>> succ;       // row -> rows directly above it in some column
  std::vector<int> level;                   // longest path from a bottom row
};

Traced trace(const StitchMesh& mesh) {
  const int M = mesh.columns_count();
  const std::size_t V = static_cast<std::size_t>(mesh.offset.back());
  // On warp w, segment s: the face of column w-1 using it as its right side, and of column w as its left side.
  std::vector<int> from_left(V, -1), from_right(V, -1);
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const StitchFace& face = mesh.faces[f];
    if (face.left_seg >= 0)
      from_right[static_cast<std::size_t>(mesh.offset[static_cast<std::size_t>(face.column)] + face.left_seg)] =
          static_cast<int>(f);
    if (face.right_seg >= 0)
      from_left[static_cast<std::size_t>(mesh.offset[static_cast<std::size_t>(face.column) + 1] + face.right_seg)] =
          static_cast<int>(f);
  }
  Traced t;
  t.row_of.assign(mesh.faces.size(), -1);
  for (int j = 0; j < M; ++j) {
    for (int f : mesh.columns[static_cast<std::size_t>(j)]) {
      const StitchFace& face = mesh.faces[static_cast<std::size_t>(f)];
      if (face.left_seg >= 0 &&
          from_left[static_cast<std::size_t>(mesh.offset[static_cast<std::size_t>(j)] + face.left_seg)] >= 0)
        continue;  // reached from its left neighbour
      Row row;
      row.first = j;
      int cur = f;
      const int r = static_cast<int>(t.rows.size());
      while (true) {
        WEAVE_ASSERT(t.row_of[static_cast<std::size_t>(cur)] < 0, "a face was traced into two rows");
        t.row_of[static_cast<std::size_t>(cur)] = r;
        row.faces.push_back(cur);
        const StitchFace& cf = mesh.faces[static_cast<std::size_t>(cur)];
        row.last = cf.column;
        if (cf.right_seg < 0 || cf.column + 1 >= M) break;
        const int next = from_right[static_cast<std::size_t>(mesh.offset[static_cast<std::size_t>(cf.column) + 1] +
                                                             cf.right_seg)];
        if (next < 0) break;
        cur = next;
      }
      t.rows.push_back(std::move(row));
    }
  }
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    WEAVE_ASSERT(t.row_of[f] >= 0, "face " + std::to_string(f) + " belongs to no row");

  const std::size_t R = t.rows.size();
  t.succ.assign(R, {});
  std::vector<int> indeg(R, 0);
  for (const auto& col : mesh.columns)
    for (std::size_t k = 1; k < col.size(); ++k) {
      const int a = t.row_of[static_cast<std::size_t>(col[k - 1])], b = t.row_of[static_cast<std::size_t>(col[k])];
      t.succ[static_cast<std::size_t>(a)].push_back(b);
      ++indeg[static_cast<std::size_t>(b)];
    }
  // Longest-path levels (Kahn); all rows must be reached, or the below/above relation has a cycle.
  t.level.assign(R, 0);
  std::vector<int> queue;
  for (std::size_t r = 0; r < R; ++r)
    if (indeg[r] == 0) queue.push_back(static_cast<int>(r));
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const int r = queue[q];
    for (int s : t.succ[static_cast<std::size_t>(r)]) {
      t.level[static_cast<std::size_t>(s)] = std::max(t.level[static_cast<std::size_t>(s)], t.level[static_cast<std::size_t>(r)] + 1);
      if (--indeg[static_cast<std::size_t>(s)] == 0) queue.push_back(s);
    }
  }
  WEAVE_ASSERT(queue.size() == R, "the rows' below/above relation has a cycle");
  return t;
}

/// One candidate layout: the row order, the (repaired) row extents, and what the repairs cost.
struct Layout {
  std::vector<int> order;              // position -> row
  std::vector<int> first, last;        // per position, after repairs (0-based columns)
  double cost = 0;
  int repairs = 0;
  int changed = 0;
};

bool is_ltr(std::size_t pos, bool start_rtl) { return ((pos % 2) == 0) != start_rtl; }

Layout order_rows(const Traced& t, bool start_rtl) {
  const std::size_t R = t.rows.size();
  std::vector<int> indeg(R, 0);
  for (const auto& s : t.succ)
    for (int b : s) ++indeg[static_cast<std::size_t>(b)];
  std::vector<int> ready;
  for (std::size_t r = 0; r < R; ++r)
    if (indeg[r] == 0) ready.push_back(static_cast<int>(r));
  Layout lay;
  lay.order.reserve(R);
  while (!ready.empty()) {
    std::size_t best = 0;
    long best_key = std::numeric_limits<long>::max();
    for (std::size_t c = 0; c < ready.size(); ++c) {
      const Row& cand = t.rows[static_cast<std::size_t>(ready[c])];
      long gap = 0;
      if (!lay.order.empty()) {
        const std::size_t p = lay.order.size() - 1;
        const Row& prev = t.rows[static_cast<std::size_t>(lay.order.back())];
        gap = is_ltr(p, start_rtl) ? std::abs(prev.last - cand.last) : std::abs(prev.first - cand.first);
        gap = std::max(0L, gap - 1);
      }
      const long key = gap * (1L << 32) + static_cast<long>(t.level[static_cast<std::size_t>(ready[c])]) * (1L << 20) +
                       ready[c];
      if (key < best_key) {
        best_key = key;
        best = c;
      }
    }
    const int r = ready[best];
    ready.erase(ready.begin() + static_cast<long>(best));
    lay.order.push_back(r);
    for (int s : t.succ[static_cast<std::size_t>(r)])
      if (--indeg[static_cast<std::size_t>(s)] == 0) ready.push_back(s);
  }
  WEAVE_ASSERT(lay.order.size() == R, "row ordering lost rows");
  return lay;
}

/// Stitch-count deviation of a column from its target interval, in stitches.
double deviation(int count, const std::pair<double, double>& tgt) {
  return std::max({0.0, tgt.first - count, count - tgt.second});
}

/// Per traced row, prefix sums over its columns of the warps its faces use (a face's left warp when
/// it has a left segment, its right warp when it has a right one), `uses`, and of those two
/// neighbouring faces share (the right warp of one is the left of the next), `shared`: the warps a
/// row's faces in a range of columns use, each once, in O(1).
struct WarpUse {
  std::vector<std::vector<int>> uses, shared;
  WarpUse(const StitchMesh& mesh, const Traced& t) : uses(t.rows.size()), shared(t.rows.size()) {
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      const std::vector<int>& faces = t.rows[r].faces;
      std::vector<int>& u = uses[r];
      std::vector<int>& sh = shared[r];
      u.assign(faces.size() + 1, 0);
      sh.assign(faces.size() + 1, 0);
      for (std::size_t j = 0; j < faces.size(); ++j) {
        const StitchFace& f = mesh.faces[static_cast<std::size_t>(faces[j])];
        u[j + 1] = u[j] + (f.left_seg >= 0) + (f.right_seg >= 0);
        sh[j + 1] = sh[j] + (j + 1 < faces.size() && f.right_seg >= 0 &&
                             mesh.faces[static_cast<std::size_t>(faces[j + 1])].left_seg >= 0);
      }
    }
  }
  /// The warps that row r's faces in columns [lo, hi] use (`first`: the row's first column).
  int count(std::size_t r, int first, int last, int lo, int hi) const {
    const int a = std::max(lo, first) - first, b = std::min(hi, last) - first;
    if (a > b) return 0;
    const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
    return uses[r][ub + 1] - uses[r][ua] - (shared[r][ub] - shared[r][ua]);
  }
};

void repair(const StitchMesh& mesh, const Traced& t, const WarpUse& use, const std::vector<std::pair<double, double>>& target,
            bool start_rtl, Layout& lay) {
  const int M = mesh.columns_count();
  const std::size_t R = lay.order.size();
  lay.first.resize(R);
  lay.last.resize(R);
  std::vector<int> count(static_cast<std::size_t>(M), 0);
  std::vector<int> span_lo(static_cast<std::size_t>(M), static_cast<int>(R)), span_hi(static_cast<std::size_t>(M), -1);
  for (std::size_t p = 0; p < R; ++p) {
    const Row& row = t.rows[static_cast<std::size_t>(lay.order[p])];
    lay.first[p] = row.first;
    lay.last[p] = row.last;
    for (int c = row.first; c <= row.last; ++c) {
      ++count[static_cast<std::size_t>(c)];
      span_lo[static_cast<std::size_t>(c)] = std::min(span_lo[static_cast<std::size_t>(c)], static_cast<int>(p));
      span_hi[static_cast<std::size_t>(c)] = std::max(span_hi[static_cast<std::size_t>(c)], static_cast<int>(p));
    }
  }
  // Every term is >= 0, so a repair never pays for itself and a clean layout (cost 0) always
  // beats a repaired one. Per column: a growing distance from its stitch band (never credit for
  // shrinking it), a little per cell changed, more for a half row outside the column's span.
  auto delta = [&](int c, int d, std::size_t pos) {
    const auto& tg = target[static_cast<std::size_t>(c)];
    const int n = count[static_cast<std::size_t>(c)];
    if (n + d < 1) return kInf;  // never empty a column
    double cost = std::max(0.0, deviation(n + d, tg) - deviation(n, tg)) + 0.05;
    const int ip = static_cast<int>(pos);
    if (d > 0 && (ip < span_lo[static_cast<std::size_t>(c)] || ip > span_hi[static_cast<std::size_t>(c)])) cost += 0.5;
    return cost;
  };
  // Warps whose segment the row at `pos` uses with its kept faces in columns [lo, hi]. A row
  // crosses each warp once, on the segment its faces on both sides share.
  auto warps_used = [&](std::size_t pos, int lo, int hi) {
    const auto r = static_cast<std::size_t>(lay.order[pos]);
    return use.count(r, t.rows[r].first, t.rows[r].last, lo, hi);
  };
  // Cost of moving one end of the row at `pos` from column `from` to `to` (right end if `right`):
  // the column terms plus kWarpStitchCost per warp that loses its stitch in this row (a dropped face's
  // warp segment is woven by nobody, so that warp comes out a stitch short). Half-row stitches
  // hold their warps (no face, so no segment): they cost no warp length.
  auto move_cost = [&](std::size_t pos, bool right, int from, int to) {
    const int lo = lay.first[pos], hi = lay.last[pos];
    double c = kWarpStitchCost * (right ? std::max(0, warps_used(pos, lo, from) - warps_used(pos, lo, to))
                                        : std::max(0, warps_used(pos, from, hi) - warps_used(pos, to, hi)));
    if (right) {
      for (int x = from + 1; x <= to; ++x) c += delta(x, +1, pos);
      for (int x = to + 1; x <= from; ++x) c += delta(x, -1, pos);
    } else {
      for (int x = to; x < from; ++x) c += delta(x, +1, pos);
      for (int x = from; x < to; ++x) c += delta(x, -1, pos);
    }
    return c;
  };
  auto apply = [&](std::size_t pos, bool right, int from, int to) {
    int d = 0;
    if (right) {
      for (int x = from + 1; x <= to; ++x) ++count[static_cast<std::size_t>(x)], ++d;
      for (int x = to + 1; x <= from; ++x) --count[static_cast<std::size_t>(x)], ++d;
      lay.last[pos] = to;
    } else {
      for (int x = to; x < from; ++x) ++count[static_cast<std::size_t>(x)], ++d;
      for (int x = from; x < to; ++x) --count[static_cast<std::size_t>(x)], ++d;
      lay.first[pos] = to;
    }
    lay.changed += d;
  };
  for (std::size_t p = 0; p + 1 < R; ++p) {
    const bool right = is_ltr(p, start_rtl);
    const int a = right ? lay.last[p] : lay.first[p];
    const int b = right ? lay.last[p + 1] : lay.first[p + 1];
    if (std::abs(a - b) <= 1) continue;
    double best = kInf;
    int best_a = a, best_b = b;
    const int lo = std::max(0, std::min(a, b) - 1), hi = std::min(M - 1, std::max(a, b) + 1);
    for (int na = lo; na <= hi; ++na) {
      // the row must keep at least one stitch
      if (right ? na < lay.first[p] : na > lay.last[p]) continue;
      const double ca = move_cost(p, right, a, na);
      if (ca == kInf) continue;
      for (int nb = std::max(lo, na - 1); nb <= std::min(hi, na + 1); ++nb) {
        if (right ? nb < lay.first[p + 1] : nb > lay.last[p + 1]) continue;
        const double cb = move_cost(p + 1, right, b, nb);
        if (ca + cb < best) {
          best = ca + cb;
          best_a = na;
          best_b = nb;
        }
      }
    }
    WEAVE_ASSERT(best < kInf, "no rule-4 repair exists between rows " + std::to_string(p + 1) + " and " +
                                  std::to_string(p + 2));
    apply(p, right, a, best_a);
    apply(p + 1, right, b, best_b);
    lay.cost += best;
    ++lay.repairs;
  }
}

}  // namespace

KnitMapBuild build_knit_map(const StitchMesh& mesh, const std::vector<std::pair<double, double>>& target) {
  const int M = mesh.columns_count();
  WEAVE_ASSERT(M >= 1, "the stitch mesh has no column");
  WEAVE_ASSERT(static_cast<int>(target.size()) == M, "one target interval per column");
  const Traced t = trace(mesh);
  WEAVE_ASSERT(!t.rows.empty(), "the stitch mesh has no stitch");

  Layout best;
  bool best_rtl = false;
  const WarpUse use(mesh, t);
  for (bool start_rtl : {false, true}) {
    Layout lay = order_rows(t, start_rtl);
    repair(mesh, t, use, target, start_rtl, lay);
    // Fewer repairs first (a clean layout always wins), then the cheaper, then the fewer cells changed.
    auto key = [](const Layout& l) { return std::tuple(l.repairs > 0, l.cost, l.changed); };
    if (!start_rtl || key(lay) < key(best)) {
      best = std::move(lay);
      best_rtl = start_rtl;
    }
  }

  const int N = static_cast<int>(best.order.size());
  KnitMapBuild out;
  out.map = wcode::KnitMap(N, M, Cell::white);
  out.face_row.assign(mesh.faces.size(), 0);
  out.traced_rows = N;
  out.repaired_turns = best.repairs;
  std::vector<int> row_at(static_cast<std::size_t>(N));  // traced row -> its 1-based map row
  for (int p = 0; p < N; ++p) row_at[static_cast<std::size_t>(best.order[static_cast<std::size_t>(p)])] = p + 1;
  out.rows_above.assign(static_cast<std::size_t>(N), {});
  for (std::size_t r = 0; r < t.succ.size(); ++r) {
    auto& above = out.rows_above[static_cast<std::size_t>(row_at[r] - 1)];
    for (int s : t.succ[r]) above.push_back(row_at[static_cast<std::size_t>(s)]);
    std::sort(above.begin(), above.end());
    above.erase(std::unique(above.begin(), above.end()), above.end());
  }
  for (int p = 0; p < N; ++p) {
    const std::size_t up = static_cast<std::size_t>(p);
    const Row& row = t.rows[static_cast<std::size_t>(best.order[up])];
    const Cell d = is_ltr(up, best_rtl) ? Cell::ltr : Cell::rtl;
    for (int c = best.first[up]; c <= best.last[up]; ++c) {
      out.map.set(p + 1, c + 1, d);
      if (c < row.first || c > row.last) out.added.push_back({p + 1, c + 1});
    }
    for (int c = row.first; c <= row.last; ++c) {
      const int f = row.faces[static_cast<std::size_t>(c - row.first)];
      if (c >= best.first[up] && c <= best.last[up])
        out.face_row[static_cast<std::size_t>(f)] = p + 1;
      else
        ++out.dropped_stitches;
    }
  }
  // Gray between each column's first and last stitch.
  for (int c = 1; c <= M; ++c) {
    int lo = 0, hi = 0;
    for (int i = 1; i <= N; ++i)
      if (wcode::is_stitch(out.map.at(i, c))) {
        if (lo == 0) lo = i;
        hi = i;
      }
    for (int i = lo; lo != 0 && i <= hi; ++i)
      if (!wcode::is_stitch(out.map.at(i, c))) out.map.set(i, c, Cell::gray);
  }
  const wcode::KnitCheck check = wcode::check_knit(out.map, 1);
  WEAVE_ASSERT(check.ok(), "the knitting map pass produced an invalid map: " + wcode::describe(check.violations.front()));
  return out;
}

int rows_between_at_most(const KnitMapBuild& build, int a, int b) { return RowsBetween(build).at_most(a, b); }

RowsBetween::RowsBetween(const KnitMapBuild& build) : build_(build), below_(build.rows_above.size()), forced_(build.rows_above.size()) {
  const int N = static_cast<int>(build.rows_above.size());
  for (int r = 1; r <= N; ++r)
    for (int s : build.rows_above[static_cast<std::size_t>(r - 1)]) below_[static_cast<std::size_t>(s - 1)].push_back(r);
}

int RowsBetween::at_most(int a, int b) {
  const int N = static_cast<int>(build_.rows_above.size());
  WEAVE_ASSERT(1 <= a && a < b && b <= N, "rows_between_at_most: rows out of order or outside the map");
  // forced_[r - 1]: r must come before a (a chain of rows_above leads from r to a) or after b.
  std::fill(forced_.begin(), forced_.end(), 0);
  auto reach = [this](int from, const std::vector<std::vector<int>>& next) {
    stack_.assign(1, from);
    forced_[static_cast<std::size_t>(from - 1)] = 1;
    while (!stack_.empty()) {
      const int r = stack_.back();
      stack_.pop_back();
      for (int s : next[static_cast<std::size_t>(r - 1)])
        if (!forced_[static_cast<std::size_t>(s - 1)]) {
          forced_[static_cast<std::size_t>(s - 1)] = 1;
          stack_.push_back(s);
        }
    }
  };
  reach(a, below_);
  WEAVE_ASSERT(!forced_[static_cast<std::size_t>(b - 1)], "rows_between_at_most: row b lies below row a");
  reach(b, build_.rows_above);
  return static_cast<int>(std::count(forced_.begin(), forced_.end(), 0));
}

}  // namespace weave::compiler
