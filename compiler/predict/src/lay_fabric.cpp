// Projective dynamics for a woven fabric: springs, shear diagonals, bending and a pull onto the form; one LDLT, Anderson.
#include "weave/predict/lay_fabric.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <tuple>
#include <utility>

#include <iostream>  // Eigen's MetisSupport writes its errors to std::cerr without including it

#include <Eigen/Cholesky>
#include <Eigen/SparseCholesky>
#include <Eigen/MetisSupport>
#include <Eigen/SparseCore>

#include "weave/diag/diagnostics.hpp"

namespace weave::predict {

void FabricOrdering::operator()(const Eigen::SparseMatrix<double, Eigen::ColMajor, int>& A, PermutationType& perm) const {
  // METIS divides by zero on an empty graph (an empty fabric, which the solver lays to nothing), and
  // one node has only one order.
  if (A.cols() <= 1) {
    perm.setIdentity(A.cols());
    return;
  }
  // METIS seeds one process-wide random state on each call and draws from it while it orders: two
  // solvers built at once (predict() lays the fabric while another core lays its free shape) drew
  // from each other's sequence, and the orders, so the laid bits, changed run to run. One call at a
  // time, each from METIS's default seed, is deterministic.
  static std::mutex metis;
  const std::lock_guard<std::mutex> lock(metis);
  Eigen::MetisOrdering<int>()(A, perm);
  // On a METIS error Eigen prints to std::cerr and leaves perm as it was.
  WEAVE_ASSERT(perm.size() == A.cols(), "METIS ordered the fabric's matrix");
}

namespace {

// The energy fell by at most `share` of its last value over the last `window` iterations.
bool fell_by_at_most(const std::vector<double>& history, std::size_t window, double share) {
  const std::size_t h = history.size();
  return h > window && history[h - 1 - window] - history.back() <= share * history.back();
}

/// The bending term's coefficients over three consecutive picks a, b, c of one thread whose two
/// segments rest l1 (a to b) and l2 (b to c): (m / l1, -(m / l1 + m / l2), m / l2), m = min(l1, l2),
/// the turn between the two segments' directions times the shorter rest. It is 0 along a straight
/// thread whatever the spacing, and x_a - 2 x_b + x_c for equal rests. x_a - 2 x_b + x_c itself is
/// not 0 on a straight thread of unequal rests: across a float of 46 stitch heights beside a pick
/// one stitch height away it pulled the float's far pick towards the near one about as hard as the
/// float's spring (1 mm / rest) holds it, and the floats along the triple peak's darts were laid 4-11 %
/// short (docs/predict.md, "The darts' floats laid short"). A sewn pair (a rest 0) has no direction
/// of its own: no term (nullopt).
std::optional<std::array<double, 3>> bend_coefficients(double l1, double l2) {
  if (!(l1 > 0) || !(l2 > 0)) return std::nullopt;
  const double m = std::min(l1, l2);
  return std::array<double, 3>{m / l1, -(m / l1 + m / l2), m / l2};
}

Laid finished(Eigen::MatrixXd X, std::vector<int> triangles, int iterations, double energy, bool settled) {
  Laid out;
  out.settled = settled;
  out.X = std::move(X);
  out.triangles = std::move(triangles);
  out.iterations = iterations;
  out.energy = energy;
  return out;
}

}  // namespace

FabricSolver::FabricSolver(const Fabric& fabric, const ClosestPoints* form, const LayOptions& options)
    : form_(form && !form->empty() ? form : nullptr), options_(options), n_(static_cast<int>(fabric.nodes.size())) {
  const Weights& w = options_.weights;
  auto spring_weight = [&](double rest) { return w.stretch * 1.0 / std::max(rest, 0.25); };
  // fabric_of and coarsened list each row's weft segments together, in order: one rope each.
  for (const Segment& s : fabric.segments) {
    if (w.weft_rope && s.thread == Thread::weft) {
      const Segment* prev = springs_.empty() ? nullptr : &fabric.segments[springs_.size() - 1];
      if (!prev || prev->thread != Thread::weft || prev->row != s.row) ropes_.push_back({springs_.size(), springs_.size(), 0.0});
      ropes_.back().end = springs_.size() + 1;
      ropes_.back().rest += s.rest_mm;
    }
    springs_.push_back({s.a, s.b, s.rest_mm, s.rest_mm, spring_weight(s.rest_mm), -1, false});
  }
  if (w.weft_rope && w.weft_share > 0)
    for (const Segment& s : fabric.segments)
      if (s.thread == Thread::weft) springs_.push_back({s.a, s.b, s.rest_mm, s.rest_mm, w.weft_share * spring_weight(s.rest_mm), -1, false});
  rope_of_.assign(springs_.size(), -1);
  for (std::size_t r = 0; r < ropes_.size(); ++r)
    for (std::size_t k = ropes_[r].begin; k < ropes_[r].end; ++k) {
      rope_of_[k] = static_cast<int>(r);
      ropes_[r].compliance += 1.0 / springs_[k].w;
    }
  // A cell with sides u, v at an angle 90 +- t has diagonals sqrt(u^2 + v^2 -+ 2 u v sin t). Without
  // the rope u, v are the cell's rest sides; with it a column's weft slides, so they are the cell's
  // current sides (means of its two weft and its two warp sides, taken in each local step): the
  // shear terms then hold an angle, not a length the rope has let go.
  lock_sin_ = std::sin(std::clamp(w.lock_deg, 0.0, 90.0) * M_PI / 180.0);
  for (const Cell& c : fabric.cells) {
    const double u = c.rest_width_mm, v = c.rest_height_mm;
    const double d = std::hypot(u, v);
    const int cell = w.weft_rope ? static_cast<int>(cells_.size()) : -1;
    cells_.push_back({c.v[0], c.v[1], c.v[2], c.v[3]});
    for (const auto& [a, b] : {std::pair{c.v[0], c.v[2]}, std::pair{c.v[1], c.v[3]}}) {
      springs_.push_back({a, b, d, d, w.shear, cell, false});
      if (w.lock_deg < 90.0)
        springs_.push_back({a, b, std::sqrt(std::max(0.0, d * d - 2 * u * v * lock_sin_)), std::sqrt(d * d + 2 * u * v * lock_sin_),
                            spring_weight(d), cell, true});
    }
  }
  rope_of_.resize(springs_.size(), -1);  // the cells' diagonals belong to no rope
  // Each node pair once: the segments', then each cell's two diagonals (the weak shear and the lock
  // share one); a share spring is its weft segment's pair. The cells' sides are their segments'.
  pair_of_.reserve(springs_.size());
  for (std::size_t k = 0; k < fabric.segments.size(); ++k) {
    pairs_.push_back({springs_[k].a, springs_[k].b});
    pair_of_.push_back(static_cast<int>(k));
  }
  if (w.weft_rope && w.weft_share > 0)
    for (std::size_t k = 0; k < fabric.segments.size(); ++k)
      if (fabric.segments[k].thread == Thread::weft) pair_of_.push_back(static_cast<int>(k));
  const std::size_t first_diagonal = pair_of_.size();
  for (std::size_t i = first_diagonal; i < springs_.size(); ++i) {
    const Spring& s = springs_[i];
    const bool lock_of_the_last = i > first_diagonal && s.lock && !springs_[i - 1].lock && springs_[i - 1].a == s.a && springs_[i - 1].b == s.b;
    if (!lock_of_the_last) pairs_.push_back({s.a, s.b});
    pair_of_.push_back(static_cast<int>(pairs_.size()) - 1);
  }
  for (std::size_t i = 0; i < springs_.size(); ++i)
    WEAVE_ASSERT(pairs_[static_cast<std::size_t>(pair_of_[i])][0] == springs_[i].a && pairs_[static_cast<std::size_t>(pair_of_[i])][1] == springs_[i].b,
                 "each spring's node pair");
  if (w.weft_rope) {
    // A cell's side is a segment's pair in either direction (a length does not depend on it).
    auto key = [](int a, int b) { return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | static_cast<std::uint64_t>(std::max(a, b)); };
    std::vector<std::pair<std::uint64_t, int>> by_nodes;
    by_nodes.reserve(fabric.segments.size());
    for (std::size_t k = 0; k < fabric.segments.size(); ++k) by_nodes.emplace_back(key(pairs_[k][0], pairs_[k][1]), static_cast<int>(k));
    std::sort(by_nodes.begin(), by_nodes.end());
    auto pair_between = [&](int a, int b) {
      const auto it = std::lower_bound(by_nodes.begin(), by_nodes.end(), std::pair{key(a, b), -1});
      if (it != by_nodes.end() && it->first == key(a, b)) return it->second;
      pairs_.push_back({a, b});
      return static_cast<int>(pairs_.size()) - 1;
    };
    for (const auto& v : cells_) cell_sides_.push_back({pair_between(v[0], v[1]), pair_between(v[3], v[2]), pair_between(v[0], v[3]), pair_between(v[1], v[2])});
  }
  // Bending along each warp (consecutive picks) and each row (consecutive warps), weighed by the
  // rests of the two segments (bend_coefficients): each node's rest to its pick below on its warp
  // and to its left neighbour in its row.
  std::vector<double> rest_below(fabric.nodes.size(), -1.0), rest_left(fabric.nodes.size(), -1.0);
  for (const Segment& s : fabric.segments) {
    const Node& a = fabric.nodes[static_cast<std::size_t>(s.a)];
    const Node& b = fabric.nodes[static_cast<std::size_t>(s.b)];
    if (s.thread == Thread::warp) rest_below[static_cast<std::size_t>(a.row > b.row ? s.a : s.b)] = s.rest_mm;
    else rest_left[static_cast<std::size_t>(a.warp > b.warp ? s.a : s.b)] = s.rest_mm;
  }
  auto bend = [&](int a, int b, int c, const std::vector<double>& rest_before) {
    if (const auto k = bend_coefficients(rest_before[static_cast<std::size_t>(b)], rest_before[static_cast<std::size_t>(c)]))
      bends_.push_back({a, b, c, w.bending, *k});
  };
  std::vector<int> prev(static_cast<std::size_t>(fabric.warps), -1), prev2(static_cast<std::size_t>(fabric.warps), -1);
  for (int r = 1; r <= fabric.rows; ++r) {
    const auto i = static_cast<std::size_t>(r - 1);
    for (int j = fabric.first_warp[i]; j && j <= fabric.last_warp[i]; ++j) {
      const int n = fabric.node(r, j);
      const auto k = static_cast<std::size_t>(j - 1);
      if (prev2[k] >= 0) bend(prev2[k], prev[k], n, rest_below);
      prev2[k] = prev[k];
      prev[k] = n;
      if (j >= fabric.first_warp[i] + 2) bend(fabric.node(r, j - 2), fabric.node(r, j - 1), n, rest_left);
    }
  }
  prox_ = form_ ? 0.0 : 1e-6;
  if (form_ && w.edge > 0 && form_->has_boundary()) edge_ = edge_nodes(fabric);

  std::vector<Eigen::Triplet<double>> t;
  t.reserve(springs_.size() * 4 + bends_.size() * 9 + static_cast<std::size_t>(n_));
  // A rope's segments enter the matrix at rope_matrix x their weight (LayOptions::rope_matrix):
  // project_rhs adds back what the matrix leaves out, so the fixed point (and the energy) is the same.
  for (std::size_t i = 0; i < springs_.size(); ++i) {
    const Spring& s = springs_[i];
    const double wm = rope_of_[i] >= 0 ? options_.rope_matrix * s.w : s.w;
    t.emplace_back(s.a, s.a, wm);
    t.emplace_back(s.b, s.b, wm);
    t.emplace_back(s.a, s.b, -wm);
    t.emplace_back(s.b, s.a, -wm);
  }
  for (const Bend& b : bends_) {
    const int v[3] = {b.a, b.b, b.c};
    for (int p = 0; p < 3; ++p)
      for (int q = 0; q < 3; ++q) t.emplace_back(v[p], v[q], b.w * b.k[static_cast<std::size_t>(p)] * b.k[static_cast<std::size_t>(q)]);
  }
  for (int i = 0; i < n_; ++i) t.emplace_back(i, i, (form_ ? w.pull : 0.0) + prox_);
  for (const int i : edge_) t.emplace_back(i, i, w.edge);  // the diagonal only: the pattern stays
  matrix_.resize(n_, n_);
  matrix_.setFromTriplets(t.begin(), t.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, FabricOrdering> ldlt(matrix_);
  WEAVE_ASSERT(ldlt.info() == Eigen::Success, "the fabric's global matrix is positive definite");
  // SimplicialLDLT's L: unit lower, its diagonal not stored (SupernodalFactor checks).
  factor_ = SupernodalFactor(ldlt.matrixL().nestedExpression(), ldlt.vectorD(), ldlt.permutationP());
}

Eigen::MatrixXd FabricSolver::project_rhs(const Eigen::MatrixXd& X, const Eigen::MatrixXd& prox, double* energy,
                                          Feet* feet, bool query, Eigen::MatrixXd* sides_gradient) const {
  double e = 0;
  // The nodes node by node (x, y, z of a node together: one cache line, not three columns).
  std::vector<Eigen::Vector3d> at(static_cast<std::size_t>(n_));
  for (int i = 0; i < n_; ++i) at[static_cast<std::size_t>(i)] = X.row(i).transpose();
  auto node = [&](int i) -> const Eigen::Vector3d& { return at[static_cast<std::size_t>(i)]; };
  // Each node pair's difference and length, once (pairs_).
  std::vector<Eigen::Vector3d> diff(pairs_.size());
  std::vector<double> length(pairs_.size());
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    diff[k] = node(pairs_[k][0]) - node(pairs_[k][1]);
    length[k] = diff[k].norm();
  }
  // A rope's springs are projected together onto sum |d_k| = rest: t_k = |d_k| + shortfall x
  // (1 / w_k) / sum (1 / w), the closest lengths in the springs' own metric (each spring keeps its direction).
  std::vector<double> shortfall(ropes_.size());
  for (std::size_t r = 0; r < ropes_.size(); ++r) {
    double laid = 0;
    for (std::size_t k = ropes_[r].begin; k < ropes_[r].end; ++k) laid += length[static_cast<std::size_t>(pair_of_[k])];
    shortfall[r] = (ropes_[r].rest - laid) / ropes_[r].compliance;
  }
  // Each cell's current sides (u: weft, v: warp), for the shear terms that follow them, and the
  // targets of its diagonals: the weak shear's right angle, the lock's shortest and longest.
  auto side = [&](int pair) { return length[static_cast<std::size_t>(pair)]; };
  std::vector<std::pair<double, double>> sides(options_.weights.weft_rope ? cells_.size() : 0);
  std::vector<std::array<double, 3>> diagonals(sides.size());
  for (std::size_t c = 0; c < sides.size(); ++c) {
    const auto& v = cell_sides_[c];
    sides[c] = {0.5 * (side(v[0]) + side(v[1])), 0.5 * (side(v[2]) + side(v[3]))};
    const auto [u, w] = sides[c];
    const double d2 = u * u + w * w;
    diagonals[c] = {std::sqrt(d2), std::sqrt(std::max(0.0, d2 - 2 * u * w * lock_sin_)), std::sqrt(d2 + 2 * u * w * lock_sin_)};
  }
  // dE/du and dE/dv per cell, for sides_gradient: a target T(u, v) = sqrt(u^2 + v^2 + k 2 u v sin L)
  // (k = 1 the lock's longest diagonal, -1 its shortest, 0 the weak shear's) has dT/du = (u + k v sin L) / T.
  std::vector<std::pair<double, double>> side_force(sides_gradient ? sides.size() : 0, {0.0, 0.0});
  // The springs' sums node by node (x, y, z of a node together: one cache line, not three columns).
  std::vector<Eigen::Vector3d> sums(static_cast<std::size_t>(n_), Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i < springs_.size(); ++i) {
    const Spring& s = springs_[i];
    const auto pair = static_cast<std::size_t>(pair_of_[i]);
    const Eigen::Vector3d& d = diff[pair];
    const double len = length[pair];
    const int rope = rope_of_[i];
    double lo = s.lo, hi = s.hi;
    double u = 0, v = 0;
    if (s.cell >= 0) {
      const auto cell = static_cast<std::size_t>(s.cell);
      std::tie(u, v) = sides[cell];
      const auto& [right, shortest, longest] = diagonals[cell];
      lo = s.lock ? shortest : right;
      hi = s.lock ? longest : right;
    }
    const double target = rope >= 0 ? std::max(0.0, len + shortfall[static_cast<std::size_t>(rope)] / s.w) : std::clamp(len, lo, hi);
    if (!side_force.empty() && s.cell >= 0 && target > 1e-12 && len != target) {
      const double k = !s.lock ? 0.0 : len > hi ? 1.0 : -1.0;
      const double f = -s.w * (len - target) / target;  // dE/dT / T
      auto& [fu, fv] = side_force[static_cast<std::size_t>(s.cell)];
      fu += f * (u + k * v * lock_sin_);
      fv += f * (v + k * u * lock_sin_);
    }
    const Eigen::Vector3d p = len > 1e-12 ? Eigen::Vector3d(d * (target / len)) : Eigen::Vector3d(target, 0, 0);
    e += 0.5 * s.w * (len - target) * (len - target);
    // A rope's segment weighs w in the energy and a w in the matrix: its right-hand side is
    // a w d + w (p - d), the step of the whole weight from the matrix's share.
    const Eigen::Vector3d q = rope >= 0 ? Eigen::Vector3d(options_.rope_matrix * d + (p - d)) : p;
    sums[static_cast<std::size_t>(s.a)] += s.w * q;
    sums[static_cast<std::size_t>(s.b)] -= s.w * q;
  }
  Eigen::MatrixXd rhs(n_, 3);
  for (int i = 0; i < n_; ++i) rhs.row(i) = sums[static_cast<std::size_t>(i)].transpose();
  if (sides_gradient) {
    // u = (|x0 - x1| + |x3 - x2|) / 2 (weft), v = (|x0 - x3| + |x1 - x2|) / 2 (warp): each side's unit vector, halved.
    *sides_gradient = Eigen::MatrixXd::Zero(n_, 3);
    auto add = [&](int a, int b, double f) {
      const Eigen::RowVector3d d = X.row(a) - X.row(b);
      const double len = d.norm();
      if (len <= 1e-12 || f == 0) return;
      sides_gradient->row(a) += (0.5 * f / len) * d;
      sides_gradient->row(b) -= (0.5 * f / len) * d;
    };
    for (std::size_t c = 0; c < side_force.size(); ++c) {
      const auto& v = cells_[c];
      const auto [fu, fv] = side_force[c];
      add(v[0], v[1], fu);
      add(v[3], v[2], fu);
      add(v[0], v[3], fv);
      add(v[1], v[2], fv);
    }
  }
  for (const Bend& b : bends_) e += 0.5 * b.w * (b.k[0] * node(b.a) + b.k[1] * node(b.b) + b.k[2] * node(b.c)).squaredNorm();
  if (form_) {
    const double w = options_.weights.pull;
    Eigen::MatrixXd C;
    if (feet && feet->points.rows() == n_ && !query) {
      // Between queries the form near each foot is its tangent plane: x - ((x - foot) . n) n.
      const Eigen::VectorXd d = ((X - feet->points).cwiseProduct(feet->normals)).rowwise().sum();
      C = X - feet->normals.cwiseProduct(d.replicate(1, 3));
    } else if (feet) {
      C = form_->closest_walk(X, feet->triangles, &feet->normals);
      feet->points = C;
    } else {
      C = form_->closest(X);
    }
    e += 0.5 * w * (X - C).squaredNorm();
    rhs += w * C;
  }
  if (!edge_.empty()) {
    // The fitting: each edge node to its closest point on the form's boundary curve, queried afresh.
    const double w = options_.weights.edge;
    Eigen::MatrixXd P(static_cast<Eigen::Index>(edge_.size()), 3);
    for (std::size_t k = 0; k < edge_.size(); ++k) P.row(static_cast<Eigen::Index>(k)) = X.row(edge_[k]);
    const Eigen::MatrixXd B = form_->closest_on_boundary(P);
    e += 0.5 * w * (P - B).squaredNorm();
    for (std::size_t k = 0; k < edge_.size(); ++k) rhs.row(edge_[k]) += w * B.row(static_cast<Eigen::Index>(k));
  }
  if (prox_ > 0) rhs += prox_ * prox;
  if (energy) *energy = e;
  return rhs;
}

// The global step for x, y and z at once, in one pass over L per triangle (Eigen's solve takes the
// three columns one after another: three passes over a factor that is larger than the caches), by
// supernodes (SupernodalFactor).
Eigen::MatrixXd FabricSolver::back_substitute(const Eigen::MatrixXd& rhs) const { return factor_.solve(rhs); }

double FabricSolver::energy(const Eigen::MatrixXd& X) const {
  double e = 0;
  project_rhs(X, X, &e);
  return e;
}

Eigen::MatrixXd FabricSolver::gradient(const Eigen::MatrixXd& X) const {
  Eigen::MatrixXd extra;
  const Eigen::MatrixXd rhs = project_rhs(X, X, nullptr, nullptr, true, &extra);
  return matrix_ * X - rhs + extra;
}

Laid FabricSolver::solve(Eigen::MatrixXd X) const {
  WEAVE_ASSERT(X.rows() == n_ && X.cols() == 3, "one initial position per node");
  if (options_.method == Method::lbfgs) return solve_lbfgs(std::move(X));
  if (n_ == 0) return Laid{};
  const Eigen::Index size = 3 * static_cast<Eigen::Index>(n_);
  auto flat = [&](const Eigen::MatrixXd& M) { return Eigen::Map<const Eigen::VectorXd>(M.data(), size); };
  auto global = [&](const Eigen::MatrixXd& rhs) { return back_substitute(rhs); };
  double e = 0;
  Feet feet;  // the last closest points: hints for the next queries, tangent planes between them
  Eigen::MatrixXd G = global(project_rhs(X, X, &e, &feet));
  // Anderson acceleration (type II) on the fixed-point map X -> G(X), with the energy check
  // of Peng et al. 2018: an accelerated iterate whose energy is higher falls back to G.
  std::deque<Eigen::VectorXd> dF, dG;
  const Eigen::Index window = std::max(1, options_.anderson + 1);
  Eigen::MatrixXd dFdF = Eigen::MatrixXd::Zero(window, window);  // dF's Gram matrix, kept across steps
  Eigen::VectorXd f_prev;
  Eigen::MatrixXd G_prev;  // the last step's G (its f is f_prev)
  // Stopping rule: the gradient fell to gradient_tol of the start's, no node moved more than
  // tolerance_mm, or the energy fell by no more than `stall` (relative) over the last kWindow
  // iterations; else max_iterations.
  constexpr std::size_t kWindow = 10;
  std::vector<double> history{e};
  double gradient0 = -1;
  int it = 0;
  bool settled = false;
  for (; it < options_.max_iterations; ++it) {
    if (options_.gradient_tol > 0) {
      const double gradient = (matrix_ * (G - X)).norm();
      if (gradient0 < 0) gradient0 = gradient;
      if (gradient <= options_.gradient_tol * gradient0) {
        settled = true;
        break;
      }
    }
    const auto g = flat(G);
    Eigen::VectorXd f = g - flat(X);
    if (options_.anderson > 0 && f_prev.size()) {
      // The window's oldest differences leave first and lend their storage to the new ones.
      Eigen::VectorXd df, dg;
      if (static_cast<int>(dF.size()) == options_.anderson) {
        df = std::move(dF.front());
        dg = std::move(dG.front());
        dF.pop_front();
        dG.pop_front();
        // The Gram matrix of the window moves with it: drop its first row and column.
        const auto m = static_cast<Eigen::Index>(dF.size());
        dFdF.topLeftCorner(m, m) = dFdF.block(1, 1, m, m).eval();
      }
      df = f - f_prev;
      dg = g - flat(G_prev);
      dF.push_back(std::move(df));
      dG.push_back(std::move(dg));
      // Only the new difference's dot products are new (the same operands in the same order as
      // a full recomputation: the same bits).
      const auto last = static_cast<Eigen::Index>(dF.size()) - 1;
      for (Eigen::Index b = 0; b <= last; ++b)
        dFdF(last, b) = dFdF(b, last) = dF[static_cast<std::size_t>(last)].dot(dF[static_cast<std::size_t>(b)]);
    }
    Eigen::MatrixXd next;
    bool accelerated = false;
    if (options_.anderson > 0 && !dF.empty()) {
      // The least-squares theta = argmin |f - dF theta| by its normal equations (m x m, m <= the
      // window), with a relative 1e-10 ridge for nearly parallel columns: a QR of the 3n x m
      // matrix costs as much as a back-substitution.
      const auto m = static_cast<Eigen::Index>(dF.size());
      Eigen::MatrixXd gram = dFdF.topLeftCorner(m, m);
      Eigen::VectorXd rhs_theta(m);
      for (Eigen::Index a = 0; a < m; ++a) rhs_theta(a) = dF[static_cast<std::size_t>(a)].dot(f);
      gram.diagonal().array() += 1e-10 * std::max(gram.trace(), 1e-300);
      const Eigen::VectorXd theta = gram.ldlt().solve(rhs_theta);
      // x = g - sum theta_k dG_k, each element's subtractions in the window's order, by blocks that
      // stay in the cache while the window's differences pass (one pass over each, not m over x).
      next.resize(n_, 3);
      Eigen::Map<Eigen::VectorXd> x(next.data(), size);
      constexpr Eigen::Index kBlock = 512;
      for (Eigen::Index i = 0; i < size; i += kBlock) {
        const Eigen::Index len = std::min(kBlock, size - i);
        auto xs = x.segment(i, len);
        xs = g.segment(i, len);
        for (std::size_t k = 0; k < dG.size(); ++k) xs -= theta(static_cast<Eigen::Index>(k)) * dG[k].segment(i, len);
      }
      accelerated = x.allFinite();
    }
    if (!accelerated) next = G;
    f_prev = std::move(f);
    double e_next = 0;
    const bool query = (it + 1) % std::max(1, options_.query_every) == 0;
    // A query overwrites the feet's points and normals and walks on from their triangles.
    auto trial_of = [&](const Feet& from) {
      if (!query) return from;
      Feet trial;
      trial.triangles = from.triangles;
      return trial;
    };
    Feet trial_feet = trial_of(feet);
    Eigen::MatrixXd rhs = project_rhs(next, next, &e_next, &trial_feet, query);
    if (!(e_next <= e) && next != G) {  // the accelerated step went uphill: take the plain one
      next = G;
      trial_feet = trial_of(feet);
      rhs = project_rhs(next, next, &e_next, &trial_feet, query);
      dF.clear();
      dG.clear();
      f_prev.resize(0);
    }
    const double moved = (next - X).rowwise().norm().maxCoeff();
    X = std::move(next);
    feet = std::move(trial_feet);
    e = e_next;
    G_prev = std::move(G);
    G = global(rhs);
    history.push_back(e);
    const bool stalled = fell_by_at_most(history, kWindow, options_.stall);
    if (moved < options_.tolerance_mm || stalled) {
      ++it;
      settled = true;
      break;
    }
  }
  return finished(std::move(X), std::move(feet.triangles), it, e, settled);
}

// L-BFGS on the energy the local step measures (Liu, Bouaziz, Kavan 2017). For these energies the
// gradient is M X - rhs(X) (M the global matrix, rhs the local step's right-hand side, which adds
// back what M leaves out of the rope) plus the shear targets' dependence on their cells' sides
// (project_rhs's sides_gradient), and M, factored once, is the initial Hessian: the first step
// from a fresh history is the plain projective-dynamics step. The history learns some of the
// curvature M lacks; the boundary's slide along the form (the pull holds a node only across it) stays
// the slowest mode, if 1.3-3.6x sooner than with Anderson (docs/predict.md, "A quasi-Newton lay").
// x, y and z are one vector of 3n (the columns of X).
Laid FabricSolver::solve_lbfgs(Eigen::MatrixXd X) const {
  if (n_ == 0) return Laid{};
  const Eigen::Index size = 3 * static_cast<Eigen::Index>(n_);
  auto flat = [&](const Eigen::MatrixXd& M) { return Eigen::Map<const Eigen::VectorXd>(M.data(), size); };
  auto matrix = [&](const Eigen::VectorXd& v) { return Eigen::Map<const Eigen::MatrixXd>(v.data(), n_, 3); };
  double e = 0;
  Feet feet;
  Eigen::MatrixXd extra;  // the gradient's part the right-hand side leaves out (the shear targets' sides)
  Eigen::MatrixXd rhs = project_rhs(X, X, &e, &feet, true, &extra);
  Eigen::VectorXd grad = flat(Eigen::MatrixXd(matrix_ * X - rhs + extra));
  std::deque<Eigen::VectorXd> S, Y;
  std::deque<double> rho;
  const int window = std::max(1, options_.lbfgs_window);
  std::vector<double> history{e};
  constexpr double kArmijo = 1e-4;
  constexpr int kBacktracks = 8;
  const double gradient0 = grad.norm();
  int it = 0;
  bool stopped = false;  // by the stopping rule, not the cap
  for (; it < options_.max_iterations; ++it) {
    if (options_.gradient_tol > 0 && grad.norm() <= options_.gradient_tol * gradient0) {
      stopped = true;
      break;
    }
    // The two-loop recursion with H0 = M^-1.
    Eigen::VectorXd q = grad;
    std::vector<double> a(S.size());
    for (std::size_t k = S.size(); k-- > 0;) {
      a[k] = rho[k] * S[k].dot(q);
      q -= a[k] * Y[k];
    }
    Eigen::VectorXd r = flat(back_substitute(matrix(q)));
    for (std::size_t k = 0; k < S.size(); ++k) {
      const double b = rho[k] * Y[k].dot(r);
      r += (a[k] - b) * S[k];
    }
    Eigen::VectorXd dir = -r;
    double slope = grad.dot(dir);
    if (!(slope < 0) && !S.empty()) {  // the history lost the curvature: restart from M
      S.clear();
      Y.clear();
      rho.clear();
      dir = -flat(back_substitute(matrix(grad)));
      slope = grad.dot(dir);
    }
    if (!(slope < 0)) break;  // the gradient is zero to rounding: nothing to descend
    // Armijo backtracking on the energy, from the full step (the plain step when the history is empty).
    double alpha = 1.0, e_next = 0;
    Eigen::MatrixXd next, rhs_next;
    Feet trial;
    for (int b = 0;; ++b) {
      next = X + alpha * matrix(dir);
      trial = feet;
      rhs_next = project_rhs(next, next, &e_next, &trial, true, &extra);
      if (e_next <= e + kArmijo * alpha * slope || b == kBacktracks) break;
      alpha *= 0.5;
    }
    // No decrease even at the shortest step (or an energy that is not a number): the step is not taken.
    // Once more from M when a history shaped it, else the lay stops where it is.
    if (!(e_next < e) && !(e_next <= e + kArmijo * alpha * slope)) {
      if (S.empty()) break;
      S.clear();
      Y.clear();
      rho.clear();
      continue;
    }
    const Eigen::VectorXd grad_next = flat(Eigen::MatrixXd(matrix_ * next - rhs_next + extra));
    Eigen::VectorXd s = alpha * dir;
    Eigen::VectorXd y = grad_next - grad;
    const double sy = s.dot(y);
    if (sy > 1e-12 * s.squaredNorm()) {  // keep only pairs of positive curvature
      S.push_back(std::move(s));
      Y.push_back(std::move(y));
      rho.push_back(1.0 / sy);
      if (static_cast<int>(S.size()) > options_.lbfgs_history) {
        S.pop_front();
        Y.pop_front();
        rho.pop_front();
      }
    }
    const double moved = (next - X).rowwise().norm().maxCoeff();
    X = std::move(next);
    feet = std::move(trial);
    e = e_next;
    grad = grad_next;
    history.push_back(e);
    const bool settled = options_.lbfgs_tol > 0 && fell_by_at_most(history, static_cast<std::size_t>(window), options_.lbfgs_tol);
    // A step the line search shortened says nothing of the distance left: only a full one counts.
    if ((alpha == 1.0 && moved < options_.tolerance_mm) || settled) {
      ++it;
      stopped = true;
      break;
    }
  }
  return finished(std::move(X), std::move(feet.triangles), it, e, stopped);
}

}  // namespace weave::predict
