// Shape prediction: initial positions, the solve on the form and free, and the figures and warnings that come out.
#include "weave/predict/predict.hpp"

#include <algorithm>
#include <cmath>
#include <array>
#include <numeric>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <fmt/core.h>
#include <tbb/task_group.h>

#include "weave/diag/diagnostics.hpp"
#include "weave/predict/closest_points.hpp"
#include "weave/predict/coarse.hpp"

namespace weave::predict {
namespace {

using json = nlohmann::ordered_json;

Figures figures_of(std::vector<double> v) {
  Figures f;
  if (v.empty()) return f;
  std::sort(v.begin(), v.end());
  f.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  f.p95 = v[std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(v.size()))) - 1)];
  f.max = v.back();
  return f;
}

json figures_json(const Figures& f) { return {{"mean", f.mean}, {"p95", f.p95}, {"max", f.max}}; }

double triangle_area(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return 0.5 * (b - a).cross(c - a).norm();
}

// The laid fabric's triangles: two per cell.
Eigen::MatrixXi fabric_triangles(const Fabric& f) {
  Eigen::MatrixXi F(2 * static_cast<Eigen::Index>(f.cells.size()), 3);
  for (std::size_t k = 0; k < f.cells.size(); ++k) {
    const Cell& c = f.cells[k];
    F.row(2 * static_cast<Eigen::Index>(k)) << c.v[0], c.v[1], c.v[2];
    F.row(2 * static_cast<Eigen::Index>(k) + 1) << c.v[0], c.v[2], c.v[3];
  }
  return F;
}

// The rigid motion (rotation or reflection, and translation) best mapping X onto the form,
// by a fixed number (8) of closest-point rounds (ICP with orthogonal Procrustes, no det fix) on
// every 4th node (a rigid motion has 6 degrees of freedom; a thousand nodes fix it), then
// applied to all of them.
Eigen::MatrixXd align_to(const Eigen::MatrixXd& X, const ClosestPoints& form) {
  constexpr Eigen::Index kEvery = 4;
  Eigen::MatrixXd Y((X.rows() + kEvery - 1) / kEvery, 3), C;
  for (Eigen::Index i = 0; i < Y.rows(); ++i) Y.row(i) = X.row(i * kEvery);
  Eigen::Matrix3d total_R = Eigen::Matrix3d::Identity();
  Eigen::RowVector3d total_t = Eigen::RowVector3d::Zero();
  std::vector<int> triangles;  // each round's walks start from the last round's answers
  for (int round = 0; round < 8; ++round) {
    C = form.closest_walk(Y, triangles);
    const Eigen::RowVector3d my = Y.colwise().mean(), mc = C.colwise().mean();
    const Eigen::Matrix3d H = (Y.rowwise() - my).transpose() * (C.rowwise() - mc);
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::Matrix3d R = svd.matrixV() * svd.matrixU().transpose();  // orthogonal: reflections allowed
    Y = ((Y.rowwise() - my) * R.transpose()).rowwise() + mc;
    // y -> R (y - my) + mc composed after the motion so far (rows: y R^T + t).
    total_R = R * total_R;
    total_t = (total_t - my) * R.transpose() + mc;
  }
  return (X * total_R.transpose()).rowwise() + total_t;
}

std::string where(const Eigen::Vector3d& p) { return fmt::format("({:.1f}, {:.1f}, {:.1f}) mm", p.x(), p.y(), p.z()); }

// The free shape: a coarse figure, solved on every other row and warp (a quarter of the nodes),
// aligned rigidly to the form; writes p.free_iterations and p.free_mm only.
void solve_free_shape(const Fabric& f, const Eigen::MatrixXd& X0, const ClosestPoints& form, const PredictOptions& o,
                      Prediction& p) {
  LayOptions lay = o.lay;
  lay.max_iterations = o.free_max_iterations;
  lay.weights = coarse_weights(lay.weights);
  const CoarseFabric coarse = coarsened(f);
  Laid free = FabricSolver(coarse.fabric, nullptr, lay).solve(restrict_to(coarse, X0));
  p.free_iterations = free.iterations;
  const Eigen::MatrixXd Y = align_to(free.X, form);
  const Eigen::MatrixXd C = form.closest(Y);
  std::vector<double> d(static_cast<std::size_t>(Y.rows()));
  for (Eigen::Index i = 0; i < Y.rows(); ++i) d[static_cast<std::size_t>(i)] = (Y.row(i) - C.row(i)).norm();
  p.free_mm = figures_of(std::move(d));
}

json pick_json(const Node& n) { return {{"row", n.row}, {"warp", n.warp}}; }
json point_json(const Eigen::Vector3d& x) { return json::array({x.x(), x.y(), x.z()}); }

json worst_json(const Worst& w) {
  return {{"strain", {{"thread", w.thread == Thread::warp ? "warp" : "weft"},
                      {"strain_pct", w.strain_pct},
                      {"from", pick_json(w.from)},
                      {"to", pick_json(w.to)},
                      {"near", point_json(w.strain_near)},
                      {"laid_mm", w.strain_laid_mm},
                      {"rest_mm", w.strain_rest_mm}}},
          {"coverage", {{"mm", w.coverage_mm},
                        {"at", point_json(w.coverage_at)},
                        {"pick", pick_json(w.coverage_pick)},
                        {"pick_mm", w.coverage_pick_mm}}}};
}

}  // namespace

Eigen::MatrixXd initial_from_samples(const Fabric& f, const std::vector<NodeSample>& samples) {
  WEAVE_ASSERT(!samples.empty(), "initial positions need at least one sample");
  const auto n = static_cast<Eigen::Index>(f.nodes.size());
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(n, 3);
  std::vector<int> count(f.nodes.size(), 0);
  for (const NodeSample& s : samples) {
    if (s.row < 1 || s.row > f.rows || s.warp < 1 || s.warp > f.warps) continue;
    const int id = f.node(s.row, s.warp);
    if (id < 0) continue;
    X.row(id) += s.p.transpose();
    ++count[static_cast<std::size_t>(id)];
  }
  for (Eigen::Index i = 0; i < n; ++i)
    if (count[static_cast<std::size_t>(i)]) X.row(i) /= count[static_cast<std::size_t>(i)];
  std::vector<char> known(f.nodes.size());
  for (std::size_t i = 0; i < known.size(); ++i) known[i] = count[i] > 0;
  std::vector<char> warp_known(static_cast<std::size_t>(f.warps), 0);
  // Along each warp: interpolate between sampled picks, extrapolate past the ends.
  for (int j = 1; j <= f.warps; ++j) {
    std::vector<int> picks, sampled;
    for (int r = 1; r <= f.rows; ++r)
      if (const int id = f.node(r, j); id >= 0) {
        picks.push_back(r);
        if (known[static_cast<std::size_t>(id)]) sampled.push_back(r);
      }
    if (sampled.empty()) continue;
    warp_known[static_cast<std::size_t>(j - 1)] = 1;
    auto P = [&](int r) { return Eigen::RowVector3d(X.row(f.node(r, j))); };
    for (int r : picks) {
      const int id = f.node(r, j);
      if (known[static_cast<std::size_t>(id)]) continue;
      const auto hi = std::lower_bound(sampled.begin(), sampled.end(), r);
      int r0, r1;
      if (hi == sampled.begin()) {
        r0 = sampled.front();
        r1 = sampled.size() > 1 ? sampled[1] : r0;
      } else if (hi == sampled.end()) {
        r1 = sampled.back();
        r0 = sampled.size() > 1 ? sampled[sampled.size() - 2] : r1;
      } else {
        r0 = *std::prev(hi);
        r1 = *hi;
      }
      const double t = r1 == r0 ? 0.0 : double(r - r0) / double(r1 - r0);
      X.row(id) = (1 - t) * P(r0) + t * P(r1);
    }
    for (int r : picks) known[static_cast<std::size_t>(f.node(r, j))] = 1;
  }
  // Warps without a sample: the nearest sampled warp's pick in the same row, s_w over.
  for (const Node& nd : f.nodes) {
    const int id = f.node(nd.row, nd.warp);
    if (warp_known[static_cast<std::size_t>(nd.warp - 1)]) continue;
    for (int d = 1; d <= f.warps; ++d) {
      for (int j : {nd.warp - d, nd.warp + d}) {
        if (j < 1 || j > f.warps || !warp_known[static_cast<std::size_t>(j - 1)]) continue;
        int r = nd.row, other = -1;
        for (int k = 0; k < f.rows && other < 0; ++k)
          for (int rr : {r - k, r + k})
            if (rr >= 1 && rr <= f.rows && f.node(rr, j) >= 0 && other < 0) other = f.node(rr, j);
        if (other < 0) continue;
        X.row(id) = X.row(other) + Eigen::RowVector3d((nd.warp - j) * f.stitch_width_mm, 0, 0);
        d = f.warps + 1;
        break;
      }
    }
  }
  return X;
}

Eigen::MatrixXd initial_on_form(const Fabric& f, const geom::Mesh& target) {
  const auto n = static_cast<Eigen::Index>(f.nodes.size());
  Eigen::MatrixXd G(n, 2);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Node& nd = f.nodes[static_cast<std::size_t>(i)];
    G(i, 0) = (nd.warp - 1) * f.stitch_width_mm;
    G(i, 1) = (nd.row - 1) * f.stitch_height_mm;
  }
  const Eigen::RowVector2d gc = G.colwise().mean();
  G.rowwise() -= gc;
  const Eigen::RowVector3d c = target.V.colwise().mean();
  const Eigen::MatrixXd D = target.V.rowwise() - c;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(D.transpose() * D);  // ascending eigenvalues
  const Eigen::Vector3d e1 = eig.eigenvectors().col(2), e2 = eig.eigenvectors().col(1);
  const bool rows_longer = G.col(1).cwiseAbs().maxCoeff() >= G.col(0).cwiseAbs().maxCoeff();
  Eigen::MatrixXd X(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double u = rows_longer ? G(i, 0) : G(i, 1), v = rows_longer ? G(i, 1) : G(i, 0);
    X.row(i) = c + (u * e2 + v * e1).transpose();
  }
  ClosestPoints form(target.V, target.F);
  return form.empty() ? X : form.closest(X);
}

const char* rests_name(Rests r) {
  switch (r) {
    case Rests::wcode: return "wcode";
    case Rests::floats: return "floats";
    case Rests::warp: return "warp";
    case Rests::weft: return "weft";
    case Rests::all: return "all";
  }
  return "wcode";
}

namespace {

// A float: a warp segment across two rows or more that releases in two of them or more.
bool is_float(const Fabric& f, const Segment& s) {
  return s.thread == Thread::warp &&
         f.nodes[static_cast<std::size_t>(s.b)].row - f.nodes[static_cast<std::size_t>(s.a)].row >= 2 &&
         s.rest_mm >= 1.5 * f.stitch_height_mm;
}

}  // namespace

Fabric without_floats(const Fabric& fabric) {
  Fabric f = fabric;
  std::erase_if(f.segments, [&](const Segment& s) { return is_float(fabric, s); });
  return f;
}

Fabric rests_from(const Fabric& fabric, const Eigen::MatrixXd& X, Rests which) {
  WEAVE_ASSERT(X.rows() == static_cast<Eigen::Index>(fabric.nodes.size()), "one start position per pick");
  Fabric f = fabric;
  if (which == Rests::wcode) return f;
  const bool warp = which == Rests::warp || which == Rests::all, weft = which == Rests::weft || which == Rests::all;
  for (Segment& s : f.segments) {
    const bool named = s.thread == Thread::weft ? weft : warp || (which == Rests::floats && is_float(f, s));
    if (named) s.rest_mm = (X.row(s.a) - X.row(s.b)).norm();
  }
  if (weft) {
    std::fill(f.row_length_mm.begin(), f.row_length_mm.end(), 0.0);
    for (const Segment& s : f.segments)
      if (s.thread == Thread::weft) f.row_length_mm[static_cast<std::size_t>(s.row - 1)] += s.rest_mm;
  }
  // A cell's rest sides are the means of its two weft and its two warp sides' rests (fabric_of): follow them.
  std::vector<double> right_of(f.nodes.size(), 0.0), below(f.nodes.size(), 0.0);  // the weft segment from a pick, the warp segment to it
  for (const Segment& s : f.segments)
    (s.thread == Thread::weft ? right_of[static_cast<std::size_t>(s.a)] : below[static_cast<std::size_t>(s.b)]) = s.rest_mm;
  auto warp_side = [&](int r0, int r, int j) {  // warp j's rest from its pick in row r0 up to its pick in row r
    double sum = 0;
    for (int q = r0 + 1; q <= r; ++q)
      if (const int n = f.node(q, j); n >= 0) sum += below[static_cast<std::size_t>(n)];
    return sum;
  };
  for (Cell& c : f.cells) {
    const int r = f.nodes[static_cast<std::size_t>(c.v[3])].row;
    c.rest_width_mm = 0.5 * (right_of[static_cast<std::size_t>(c.v[0])] + right_of[static_cast<std::size_t>(c.v[3])]);
    c.rest_height_mm = 0.5 * (warp_side(c.row, r, c.column) + warp_side(c.row, r, c.column + 1));
  }
  return f;
}

Prediction predict(const Fabric& f_wcode, const geom::Mesh& target, const Eigen::MatrixXd& X0, const PredictOptions& o) {
  WEAVE_ASSERT(target.faces() > 0, "the prediction needs a target with faces");
  // The floats to clip are the W-code's (its rests say which warp segments float), so they are
  // picked before other rests replace the W-code's; the cells then keep the rests named.
  if (o.clip_floats) {
    PredictOptions w = o;
    w.clip_floats = false;
    w.rests = Rests::wcode;
    Fabric f = rests_from(f_wcode, X0, o.rests);  // the same segments in the same order, other rests
    std::vector<Segment> kept;
    for (std::size_t i = 0; i < f.segments.size(); ++i)
      if (!is_float(f_wcode, f_wcode.segments[i])) kept.push_back(f.segments[i]);
    f.segments = std::move(kept);
    Prediction p = predict(f, target, X0, w);
    p.floats_clipped = static_cast<int>(f_wcode.segments.size() - f.segments.size());
    p.rests = o.rests;
    return p;
  }
  if (o.rests != Rests::wcode) {
    PredictOptions w = o;
    w.rests = Rests::wcode;
    Prediction p = predict(rests_from(f_wcode, X0, o.rests), target, X0, w);
    p.rests = o.rests;
    return p;
  }
  const Fabric& f = f_wcode;
  Prediction p;
  p.nodes = static_cast<int>(f.nodes.size());
  p.segments = static_cast<int>(f.segments.size());
  ClosestPoints form(target.V, target.F);
  if (form.empty())
    throw diag::UserError("the target form has no triangle of positive area: there is nothing to lay the fabric on");
  // The free shape needs only X0 and the form: it is solved on another core while the fabric is
  // laid and measured (each solve is serial and deterministic, the closest-point queries are
  // independent per node, so the bits do not depend on which core runs what).
  tbb::task_group free_task;
  if (o.free_shape && p.nodes > 0) free_task.run([&] { solve_free_shape(f, X0, form, o, p); });
  Eigen::MatrixXd start = X0;
  if (o.coarse_iterations > 0 && p.nodes > 0) {
    // The slowest modes (the boundary's slide) are long ones: they settle on the coarse fabric
    // at a quarter of the cost an iteration, the fine iterations then settle the short ones.
    LayOptions lay = o.lay;
    lay.max_iterations = o.coarse_iterations;
    lay.weights = coarse_weights(lay.weights);
    const CoarseFabric coarse = coarsened(f);
    const Laid c = FabricSolver(coarse.fabric, &form, lay).solve(restrict_to(coarse, X0));
    start = prolongate(coarse, f, c.X, X0);
  }
  Laid laid = FabricSolver(f, &form, o.lay).solve(std::move(start));
  p.iterations = laid.iterations;
  p.settled = laid.settled;
  p.energy = laid.energy;
  p.laid = std::move(laid.X);
  const std::vector<int> laid_triangles = std::move(laid.triangles);
  const Eigen::MatrixXd& X = p.laid;

  // Strain of every segment with a rest length; sewn picks measured as a gap.
  std::vector<double> all, warp, weft;
  std::vector<double> warp_sum(static_cast<std::size_t>(f.warps), 0), row_sum(static_cast<std::size_t>(f.rows), 0);
  std::vector<int> warp_n(static_cast<std::size_t>(f.warps), 0), row_n(static_cast<std::size_t>(f.rows), 0);
  // Per warp, the row of its worst segment (for "where").
  std::vector<double> warp_worst(static_cast<std::size_t>(f.warps), -1);
  std::vector<int> warp_worst_node(static_cast<std::size_t>(f.warps), -1);
  p.node_strain.assign(f.nodes.size(), 0.0);
  // A row's weft is one rope (Weights::weft_rope): its strain is the row's, laid total / rest total - 1;
  // how unevenly it divides between the columns is `weft_share_pct`, a slide, not a stretch.
  std::vector<double> rope_laid(static_cast<std::size_t>(f.rows), 0), rope_rest(static_cast<std::size_t>(f.rows), 0);
  for (const Segment& s : f.segments)
    if (s.thread == Thread::weft) {
      rope_laid[static_cast<std::size_t>(s.row - 1)] += (X.row(s.a) - X.row(s.b)).norm();
      rope_rest[static_cast<std::size_t>(s.row - 1)] += s.rest_mm;
    }
  std::vector<double> share;
  for (const Segment& s : f.segments) {
    const double len = (X.row(s.a) - X.row(s.b)).norm();
    if (s.rest_mm <= 0) {
      p.sewn_gap_max_mm = std::max(p.sewn_gap_max_mm, len);
      continue;
    }
    double e = 100.0 * std::fabs(len / s.rest_mm - 1.0);
    if (s.thread == Thread::weft && o.lay.weights.weft_rope) {
      const auto r = static_cast<std::size_t>(s.row - 1);
      const double scale = rope_laid[r] / rope_rest[r];  // the rope's share of this column, laid
      share.push_back(100.0 * std::fabs(len / (s.rest_mm * scale) - 1.0));
      e = 100.0 * std::fabs(scale - 1.0);
    }
    all.push_back(e);
    if (e > p.worst.strain_pct) {
      p.worst.strain_pct = e;
      p.worst.thread = s.thread;
      p.worst.from = f.nodes[static_cast<std::size_t>(s.a)];
      p.worst.to = f.nodes[static_cast<std::size_t>(s.b)];
      p.worst.strain_near = 0.5 * (X.row(s.a) + X.row(s.b)).transpose();
      p.worst.strain_laid_mm = len;
      p.worst.strain_rest_mm = s.rest_mm;
      if (s.thread == Thread::weft && o.lay.weights.weft_rope) {
        const auto r = static_cast<std::size_t>(s.row - 1);
        p.worst.from = {s.row, f.first_warp[r]};
        p.worst.to = {s.row, f.last_warp[r]};
        p.worst.strain_laid_mm = rope_laid[r];
        p.worst.strain_rest_mm = rope_rest[r];
      }
    }
    for (int v : {s.a, s.b}) p.node_strain[static_cast<std::size_t>(v)] = std::max(p.node_strain[static_cast<std::size_t>(v)], e);
    if (s.thread == Thread::warp) {
      warp.push_back(e);
      const auto k = static_cast<std::size_t>(s.warp - 1);
      warp_sum[k] += e;
      ++warp_n[k];
      if (e > warp_worst[k]) {
        warp_worst[k] = e;
        warp_worst_node[k] = s.b;
      }
    } else {
      weft.push_back(e);
      const auto k = static_cast<std::size_t>(s.row - 1);
      row_sum[k] += e;
      ++row_n[k];
    }
  }
  p.strain_pct = figures_of(all);
  p.warp_strain_pct = figures_of(warp);
  p.weft_strain_pct = figures_of(weft);
  p.weft_share_pct = figures_of(std::move(share));
  p.warp_strain.resize(static_cast<std::size_t>(f.warps));
  p.row_strain.resize(static_cast<std::size_t>(f.rows));
  for (std::size_t k = 0; k < p.warp_strain.size(); ++k) p.warp_strain[k] = warp_n[k] ? warp_sum[k] / warp_n[k] : 0.0;
  for (std::size_t k = 0; k < p.row_strain.size(); ++k) p.row_strain[k] = row_n[k] ? row_sum[k] / row_n[k] : 0.0;

  // Coverage: every target vertex to the laid fabric, with its share (a third) of its faces' area.
  const Eigen::MatrixXi FT = fabric_triangles(f);
  std::vector<double> vertex_area(static_cast<std::size_t>(target.vertices()), 0.0);
  for (int t = 0; t < target.faces(); ++t) {
    const double a = triangle_area(target.vertex(target.F(t, 0)), target.vertex(target.F(t, 1)), target.vertex(target.F(t, 2)));
    p.target_area_mm2 += a;
    for (int k = 0; k < 3; ++k) vertex_area[static_cast<std::size_t>(target.F(t, k))] += a / 3;
  }
  ClosestPoints fabric(X, FT);
  if (!fabric.empty()) {
    std::vector<double> d;
    double within = 0;
    p.target_distance_mm.assign(vertex_area.size(), -1.0);
    const Eigen::MatrixXd near = fabric.closest(target.V);  // one batch, on every core
    for (int v = 0; v < target.vertices(); ++v) {
      if (vertex_area[static_cast<std::size_t>(v)] <= 0) continue;
      const double dist = (near.row(v) - target.V.row(v)).norm();
      p.target_distance_mm[static_cast<std::size_t>(v)] = dist;
      d.push_back(dist);
      if (dist <= 1.0) within += vertex_area[static_cast<std::size_t>(v)];
      if (dist > f.stitch_width_mm) p.missing_area_mm2 += vertex_area[static_cast<std::size_t>(v)];
    }
    p.coverage_mm = figures_of(d);
    // Where the worst miss is: its sample, and the pick nearest to the fabric's point closest to it.
    const auto& dist = p.target_distance_mm;
    const int worst_v = dist.empty() ? -1 : static_cast<int>(std::max_element(dist.begin(), dist.end()) - dist.begin());
    if (worst_v >= 0 && p.nodes > 0) {
      const Eigen::RowVector3d foot = near.row(worst_v);
      Eigen::Index pick = 0;
      (X.rowwise() - foot).rowwise().squaredNorm().minCoeff(&pick);
      p.worst.coverage_mm = p.target_distance_mm[static_cast<std::size_t>(worst_v)];
      p.worst.coverage_at = target.V.row(worst_v).transpose();
      p.worst.coverage_pick = f.nodes[static_cast<std::size_t>(pick)];
      p.worst.coverage_pick_mm = (X.row(pick) - target.V.row(worst_v)).norm();
    }
    p.within_1mm = p.target_area_mm2 > 0 ? within / p.target_area_mm2 : 0.0;
  } else {
    p.missing_area_mm2 = p.target_area_mm2;
  }
  // The cells' centres on the form, each walked from its first corner's foot.
  Eigen::MatrixXd centres(static_cast<Eigen::Index>(f.cells.size()), 3);
  std::vector<int> centre_triangles(f.cells.size());
  for (std::size_t k = 0; k < f.cells.size(); ++k) {
    const Cell& c = f.cells[k];
    centres.row(static_cast<Eigen::Index>(k)) = 0.25 * (X.row(c.v[0]) + X.row(c.v[1]) + X.row(c.v[2]) + X.row(c.v[3]));
    centre_triangles[k] = laid_triangles.empty() ? -1 : laid_triangles[static_cast<std::size_t>(c.v[0])];
  }
  centres = form.closest_walk(centres, centre_triangles);
  std::vector<double> shear;
  for (std::size_t cell = 0; cell < f.cells.size(); ++cell) {
    const Cell& c = f.cells[cell];
    const double rest = c.rest_width_mm * c.rest_height_mm;
    const auto P = [&](int k) { return Eigen::Vector3d(X.row(c.v[k]).transpose()); };
    const double area = triangle_area(P(0), P(1), P(2)) + triangle_area(P(0), P(2), P(3));
    p.rest_area_mm2 += rest;
    p.laid_area_mm2 += area;
    const Eigen::Vector3d centre = 0.25 * (P(0) + P(1) + P(2) + P(3));
    if ((centres.row(static_cast<Eigen::Index>(cell)) - centre.transpose()).norm() > 1.0)
      p.off_form_area_mm2 += area;
    else
      p.compressed_area_mm2 += std::max(0.0, rest - area);
    // Shear: the angle between weft (0-1, 3-2) and warp (0-3, 1-2) sides at the corners.
    double sum = 0;
    int n = 0;
    for (const auto& [corner, a, b] : {std::array{0, 1, 3}, std::array{1, 0, 2}, std::array{2, 3, 1}, std::array{3, 2, 0}}) {
      const Eigen::Vector3d u = P(a) - P(corner), v = P(b) - P(corner);
      if (u.norm() < 1e-9 || v.norm() < 1e-9) continue;
      const double cosine = std::clamp(u.dot(v) / (u.norm() * v.norm()), -1.0, 1.0);
      sum += std::fabs(90.0 - std::acos(cosine) * 180.0 / M_PI);
      ++n;
    }
    if (n) shear.push_back(sum / n);
  }
  const double on_form = p.laid_area_mm2 - p.off_form_area_mm2;
  p.overlap_area_mm2 = std::max(0.0, on_form - (p.target_area_mm2 - p.missing_area_mm2));
  p.excess_area_mm2 = p.off_form_area_mm2 + p.overlap_area_mm2 + p.compressed_area_mm2;
  p.shear_deg = figures_of(std::move(shear));

  free_task.wait();

  // Warnings: warps, then runs of rows, over the threshold, with where they are. A warp's floats
  // that release one s_h in every row between their picks are named: only more rows between their
  // picks (the stitch mesh's) or more C lines a row (up to the machine's stitch_height_max over s_h,
  // which the compile gives a float whose gap needs them) lengthen them.
  std::vector<std::vector<std::pair<int, int>>> full_floats(static_cast<std::size_t>(f.warps));
  // Each warp's laid and rest totals: the floats' note is for a warp laid longer than its rest.
  std::vector<double> warp_laid(static_cast<std::size_t>(f.warps)), warp_rest(static_cast<std::size_t>(f.warps));
  for (const Segment& s : f.segments) {
    if (s.thread == Thread::warp) {
      warp_laid[static_cast<std::size_t>(s.warp - 1)] += (X.row(s.a) - X.row(s.b)).norm();
      warp_rest[static_cast<std::size_t>(s.warp - 1)] += s.rest_mm;
    }
    const int r0 = f.nodes[static_cast<std::size_t>(s.a)].row, r1 = f.nodes[static_cast<std::size_t>(s.b)].row;
    if (s.thread == Thread::warp && r1 - r0 >= 2 && std::lround(s.rest_mm / f.stitch_height_mm) == r1 - r0)
      full_floats[static_cast<std::size_t>(s.warp - 1)].push_back({r0 + 1, r1 - 1});
  }
  for (int j = 1; j <= f.warps; ++j) {
    const auto k = static_cast<std::size_t>(j - 1);
    if (p.warp_strain[k] <= o.warn_strain_pct) continue;
    const int at = warp_worst_node[k];
    const Node& nd = f.nodes[static_cast<std::size_t>(at)];
    std::string message = fmt::format("warp {} is strained {:.1f} % on average (worst {:.1f} % at row {}, near {}): its "
                                      "releases do not match its length on the form",
                                      j, p.warp_strain[k], warp_worst[k], nd.row, where(X.row(at).transpose()));
    if (const auto& spans = full_floats[k]; !spans.empty() && warp_laid[k] > warp_rest[k]) {
      std::string rows;
      for (std::size_t n = 0; n < spans.size() && n < 3; ++n)
        rows += fmt::format("{}{}-{}", n == 0 ? "" : n + 1 == std::min<std::size_t>(spans.size(), 3) ? " and " : ", ",
                            spans[n].first, spans[n].second);
      if (spans.size() > 3) rows += fmt::format(" and {} more", spans.size() - 3);
      message += fmt::format("; it floats over rows {} releasing one stitch height in every row: only more rows "
                             "between its picks, or more releases a row (up to the machine's stitch_height_max over "
                             "s_h, one C line each), give those floats more warp (the compile's warning about short "
                             "floats says whether its gaps needed more than their rows allow)",
                             rows);
    }
    p.warnings.push_back({j, std::nullopt, p.warp_strain[k], std::move(message)});
  }
  for (int r = 1; r <= f.rows;) {
    if (p.row_strain[static_cast<std::size_t>(r - 1)] <= o.warn_strain_pct) {
      ++r;
      continue;
    }
    int last = r, worst = r;
    while (last + 1 <= f.rows && p.row_strain[static_cast<std::size_t>(last)] > o.warn_strain_pct) {
      ++last;
      if (p.row_strain[static_cast<std::size_t>(last - 1)] > p.row_strain[static_cast<std::size_t>(worst - 1)]) worst = last;
    }
    const auto wi = static_cast<std::size_t>(worst - 1);
    const int mid = f.node(worst, (f.first_warp[wi] + f.last_warp[wi]) / 2);
    p.warnings.push_back(
        {std::nullopt, std::pair{r, last}, p.row_strain[wi],
         fmt::format("{} weft strained {:.1f} % on average at worst (row {}, warps {}-{}, near {}): the rows' "
                     "@row length_mm or their woven columns do not match the form",
                     r == last ? fmt::format("row {}:", r) : fmt::format("rows {}-{}:", r, last), p.row_strain[wi], worst,
                     f.first_warp[wi], f.last_warp[wi], where(X.row(mid).transpose()))});
    r = last + 1;
  }
  return p;
}

nlohmann::ordered_json to_json(const Prediction& p) {
  json warnings = json::array();
  for (const Warning& w : p.warnings)
    warnings.push_back({{"warp", w.warp ? json(*w.warp) : json(nullptr)},
                        {"rows", w.rows ? json::array({w.rows->first, w.rows->second}) : json(nullptr)},
                        {"strain_pct", w.strain_pct},
                        {"message", w.message}});
  json out = {{"strain_pct", figures_json(p.strain_pct)},
          {"warp_strain_pct", figures_json(p.warp_strain_pct)},
          {"weft_strain_pct", figures_json(p.weft_strain_pct)},
          {"weft_share_pct", figures_json(p.weft_share_pct)},
          {"coverage_mm",
           {{"mean", p.coverage_mm.mean}, {"p95", p.coverage_mm.p95}, {"max", p.coverage_mm.max}, {"within_1mm", p.within_1mm}}},
          {"shear_deg", figures_json(p.shear_deg)},
          {"free_mm", figures_json(p.free_mm)},
          {"area_mm2",
           {{"target", p.target_area_mm2},
            {"fabric_rest", p.rest_area_mm2},
            {"fabric_laid", p.laid_area_mm2},
            {"excess", p.excess_area_mm2},
            {"off_form", p.off_form_area_mm2},
            {"overlap", p.overlap_area_mm2},
            {"compressed", p.compressed_area_mm2},
            {"missing", p.missing_area_mm2}}},
          {"sewn_gap_max_mm", p.sewn_gap_max_mm},
          {"per_warp_strain_pct", p.warp_strain},
          {"per_row_strain_pct", p.row_strain},
          {"solver", {{"nodes", p.nodes}, {"segments", p.segments}, {"iterations", p.iterations}, {"settled", p.settled}, {"free_iterations", p.free_iterations}, {"energy", p.energy}}},
          {"worst", worst_json(p.worst)},
          {"warnings", warnings}};
  // A diagnosis, not the W-code's prediction: say which rests were the start's.
  if (p.rests != Rests::wcode) out["rests_from_start"] = rests_name(p.rests);
  if (p.floats_clipped >= 0) out["floats_clipped"] = p.floats_clipped;
  return out;
}

std::string predicted_ply(const Fabric& f, const Prediction& p, double warn_strain_pct) {
  std::string out = fmt::format(
      "ply\nformat ascii 1.0\ncomment weave predicted fabric on the form, vertices coloured by strain (blue 0 %, red >= {} %)\n"
      "element vertex {}\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\n"
      "property uchar blue\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n",
      2 * warn_strain_pct, p.laid.rows(), f.cells.size());
  for (Eigen::Index i = 0; i < p.laid.rows(); ++i) {
    const double t = std::clamp(p.node_strain[static_cast<std::size_t>(i)] / (2 * warn_strain_pct), 0.0, 1.0);
    out += fmt::format("{:.4f} {:.4f} {:.4f} {} {} {}\n", p.laid(i, 0), p.laid(i, 1), p.laid(i, 2),
                       static_cast<int>(255 * t), static_cast<int>(255 * (1 - std::fabs(2 * t - 1))),
                       static_cast<int>(255 * (1 - t)));
  }
  for (const Cell& c : f.cells) out += fmt::format("4 {} {} {} {}\n", c.v[0], c.v[1], c.v[2], c.v[3]);
  return out;
}

}  // namespace weave::predict
