// A fabric on every other row and warp, rest lengths summed: the free shape and the flat control solve on it.
#include "weave/predict/coarse.hpp"

#include "weave/diag/diagnostics.hpp"

namespace weave::predict {

CoarseFabric coarsened(const Fabric& f) {
  // The kept indices 1, 3, 5, ... and the last; coarse index of each kept one (1-based), 0 else.
  auto kept = [](int n) {
    std::vector<int> out;
    for (int i = 1; i <= n; i += 2) out.push_back(i);
    if (n > 0 && out.back() != n) out.push_back(n);
    return out;
  };
  const std::vector<int> rows = kept(f.rows), warps = kept(f.warps);
  CoarseFabric out;
  Fabric& c = out.fabric;
  c.stitch_width_mm = f.stitch_width_mm;
  c.stitch_height_mm = f.stitch_height_mm;
  c.rows = static_cast<int>(rows.size());
  c.warps = static_cast<int>(warps.size());
  c.node_at.assign(static_cast<std::size_t>(c.rows) * static_cast<std::size_t>(c.warps), -1);
  c.first_warp.assign(static_cast<std::size_t>(c.rows), 0);
  c.last_warp.assign(static_cast<std::size_t>(c.rows), 0);
  c.row_length_mm.assign(static_cast<std::size_t>(c.rows), 0.0);

  // Along each fine warp: the rest from its first pick to each pick.
  std::vector<double> along(f.nodes.size(), 0.0);
  for (const Segment& s : f.segments)  // fabric_of lists a warp's segments in row order
    if (s.thread == Thread::warp) along[static_cast<std::size_t>(s.b)] = along[static_cast<std::size_t>(s.a)] + s.rest_mm;
  auto weft_at = [&](int r, int j) {  // the fine row r's weft from its first warp to warp j
    const auto i = static_cast<std::size_t>(r - 1);
    const int columns = f.last_warp[i] - f.first_warp[i];
    return columns > 0 ? f.row_length_mm[i] * (j - f.first_warp[i]) / columns : 0.0;
  };
  auto fine_of = [&](int R, int J) { return f.node(rows[static_cast<std::size_t>(R - 1)], warps[static_cast<std::size_t>(J - 1)]); };
  auto weft_rest = [&](int R, int J) {  // column J to J + 1 of coarse row R
    const int r = rows[static_cast<std::size_t>(R - 1)];
    return weft_at(r, warps[static_cast<std::size_t>(J)]) - weft_at(r, warps[static_cast<std::size_t>(J - 1)]);
  };
  auto warp_rest = [&](int R0, int R1, int J) {
    return along[static_cast<std::size_t>(fine_of(R1, J))] - along[static_cast<std::size_t>(fine_of(R0, J))];
  };

  for (int R = 1; R <= c.rows; ++R) {
    const auto i = static_cast<std::size_t>(rows[static_cast<std::size_t>(R - 1)] - 1);
    if (!f.first_warp[i]) continue;
    int first = 0, last = 0;
    for (int J = 1; J <= c.warps; ++J) {
      const int j = warps[static_cast<std::size_t>(J - 1)];
      if (j < f.first_warp[i] || j > f.last_warp[i]) continue;
      if (!first) first = J;
      last = J;
    }
    if (!first) continue;
    c.first_warp[static_cast<std::size_t>(R - 1)] = first;
    c.last_warp[static_cast<std::size_t>(R - 1)] = last;
    for (int J = first; J <= last; ++J) {
      c.node_at[static_cast<std::size_t>(R - 1) * static_cast<std::size_t>(c.warps) + static_cast<std::size_t>(J - 1)] =
          static_cast<int>(c.nodes.size());
      c.nodes.push_back({R, J});
      out.fine.push_back(fine_of(R, J));
    }
    double length = 0;
    for (int J = first; J < last; ++J) {
      const double rest = weft_rest(R, J);
      length += rest;
      c.segments.push_back({c.node(R, J), c.node(R, J + 1), rest, Thread::weft, J, R});
    }
    c.row_length_mm[static_cast<std::size_t>(R - 1)] = length;
  }
  WEAVE_ASSERT(!c.nodes.empty(), "a fabric with nodes keeps some on every other row and warp");

  std::vector<int> last_pick(static_cast<std::size_t>(c.warps), 0);
  for (int R = 1; R <= c.rows; ++R)
    for (int J = 1; J <= c.warps; ++J) {
      const int n = c.node(R, J);
      if (n < 0) continue;
      int& below = last_pick[static_cast<std::size_t>(J - 1)];
      if (below) c.segments.push_back({c.node(below, J), n, warp_rest(below, R, J), Thread::warp, J, R});
      below = R;
    }

  std::vector<int> last_row(static_cast<std::size_t>(c.warps), 0);
  for (int R = 1; R <= c.rows; ++R) {
    const auto i = static_cast<std::size_t>(R - 1);
    if (c.last_warp[i] - c.first_warp[i] < 1) continue;
    for (int J = c.first_warp[i]; J < c.last_warp[i]; ++J) {
      int& R0 = last_row[static_cast<std::size_t>(J - 1)];
      if (R0)
        c.cells.push_back({{c.node(R0, J), c.node(R0, J + 1), c.node(R, J + 1), c.node(R, J)},
                           R0,
                           J,
                           0.5 * (weft_rest(R0, J) + weft_rest(R, J)),
                           0.5 * (warp_rest(R0, R, J) + warp_rest(R0, R, J + 1))});
      R0 = R;
    }
  }
  return out;
}

Weights coarse_weights(const Weights& w) {
  Weights out = w;
  out.shear = 0.5 * w.shear;
  out.bending = w.bending / 8;
  out.pull = 2 * w.pull;
  out.edge = 2 * w.edge;  // the edge is a curve: half of its nodes are kept
  return out;
}

Eigen::MatrixXd restrict_to(const CoarseFabric& c, const Eigen::MatrixXd& X) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(c.fine.size()), X.cols());
  for (std::size_t i = 0; i < c.fine.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = X.row(c.fine[i]);
  return out;
}

Eigen::MatrixXd prolongate(const CoarseFabric& c, const Fabric& f, const Eigen::MatrixXd& Xc, const Eigen::MatrixXd& X0) {
  WEAVE_ASSERT(Xc.rows() == static_cast<Eigen::Index>(c.fine.size()) && X0.rows() == static_cast<Eigen::Index>(f.nodes.size()),
               "one coarse position per coarse node, one start per fine node");
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(X0.rows(), X0.cols());
  std::vector<char> known(f.nodes.size(), 0);
  for (std::size_t i = 0; i < c.fine.size(); ++i) {
    D.row(c.fine[i]) = Xc.row(static_cast<Eigen::Index>(i)) - X0.row(c.fine[i]);
    known[static_cast<std::size_t>(c.fine[i])] = 1;
  }
  // One pass over a line of nodes (their ids in order, -1 where there is none): each unknown node
  // between two known ones gets their displacements weighed by index, one beyond the last known
  // node that node's. Newly filled nodes are marked known after the pass.
  std::vector<int> filled;
  auto fill_line = [&](const std::vector<int>& line) {
    int before = -1;  // index in line of the last known node
    for (int k = 0; k <= static_cast<int>(line.size()); ++k) {
      const bool end = k == static_cast<int>(line.size());
      if (!end && (line[static_cast<std::size_t>(k)] < 0 || !known[static_cast<std::size_t>(line[static_cast<std::size_t>(k)])])) continue;
      const int from = before + 1, to = end ? static_cast<int>(line.size()) : k;
      for (int m = from; m < to; ++m) {
        const int n = line[static_cast<std::size_t>(m)];
        if (n < 0) continue;
        if (before >= 0 && !end) {
          const double t = static_cast<double>(m - before) / (k - before);
          D.row(n) = (1 - t) * D.row(line[static_cast<std::size_t>(before)]) + t * D.row(line[static_cast<std::size_t>(k)]);
        } else if (before >= 0) {
          D.row(n) = D.row(line[static_cast<std::size_t>(before)]);
        } else if (!end) {
          D.row(n) = D.row(line[static_cast<std::size_t>(k)]);
        } else {
          continue;
        }
        filled.push_back(n);
      }
      before = k;
    }
    for (int n : filled) known[static_cast<std::size_t>(n)] = 1;
    filled.clear();
  };
  auto rows_pass = [&] {
    std::vector<int> line;
    for (int r = 1; r <= f.rows; ++r) {
      const auto i = static_cast<std::size_t>(r - 1);
      if (!f.first_warp[i]) continue;
      line.clear();
      for (int j = f.first_warp[i]; j <= f.last_warp[i]; ++j) line.push_back(f.node(r, j));
      fill_line(line);
    }
  };
  rows_pass();
  std::vector<int> line;
  for (int j = 1; j <= f.warps; ++j) {
    line.clear();
    for (int r = 1; r <= f.rows; ++r) line.push_back(f.node(r, j));
    fill_line(line);
  }
  rows_pass();
  return X0 + D;
}

}  // namespace weave::predict
