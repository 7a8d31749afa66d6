// The solver laying a fabric onto its form (or leaving it free): projective dynamics, precompute then solve.
#pragma once

#include <array>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "weave/predict/closest_points.hpp"
#include "weave/predict/fabric.hpp"
#include "weave/predict/supernodal_factor.hpp"

namespace weave::predict {

/// The global matrix's fill-reducing ordering: METIS's nested dissection (Eigen's MetisSupport, in
/// lay_fabric.cpp so that no user of this header needs metis.h). On the fabric's grid-like graph it
/// leaves 17 % fewer non-zeros in L than Eigen's default AMD (vest_back_144: 2.53 M against 3.06 M),
/// and every iteration passes over L once (docs/predict.md). Fewer than two nodes: the identity (METIS
/// divides by zero on an empty graph). Thread-safe: one METIS call at a time (it draws from one
/// process-wide random state), so the order is the same however many solvers are built at once.
struct FabricOrdering {
  using PermutationType = Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int>;
  void operator()(const Eigen::SparseMatrix<double, Eigen::ColMajor, int>& A, PermutationType& perm) const;
};

/// The energy's weights (docs/predict.md). Each term is w/2 |A x - p|^2 with p its projection.
/// A thread segment of rest L weighs stretch x 1 mm / max(L, 0.25 mm) (a uniform yarn: energy
/// per mm of thread ~ strain^2; a sewn pair of picks, L = 0, weighs as a 0.25 mm segment).
struct Weights {
  double stretch = 1.0;   ///< warp and weft segments: |x_a - x_b| -> rest
  double shear = 0.01;    ///< each cell's two diagonals -> sqrt(width^2 + height^2) of its rest
  /// Shear locking: a plain weave shears freely only up to its locking angle, then its yarns jam
  /// (picture-frame tests; docs/predict.md). Each cell's diagonals are held, at the stretch
  /// weight, within the lengths of its rest sides at 90 +- lock_deg, so the weft a cell lacks
  /// beyond the lock shows as strain, not as shear. 90: no lock.
  double lock_deg = 35.0;
  /// Three consecutive picks of a thread: the turn between its two segments' directions -> 0, as
  /// (m / l1) x_a - (m / l1 + m / l2) x_b + (m / l2) x_c with the segments' rests l1, l2 and
  /// m = min(l1, l2) (x_a - 2 x_b + x_c for equal rests; none across a sewn pair, rest 0).
  double bending = 0.001;
  double pull = 0.1;      ///< every node -> its closest point on the form
  /// The weft of a row as one rope (docs/predict.md, "The weft as one rope per row"): the machine
  /// lays the row's `@row length_mm` through an open shed and the weft slides there before the
  /// beat, so the row's total is fixed, not how it divides between columns. The row's weft
  /// segments are projected together onto sum of lengths = the row's rest (each moved by the same
  /// share of the shortfall); false: each onto its own rest L / c, as a separate yarn per column.
  bool weft_rope = true;
  /// With the rope: each weft segment is also held at its share of the row's rest (L / c), this
  /// much weaker than stretch (the beat and the interlacing's friction fix the weft once beaten).
  double weft_share = 0.1;
  /// The fitting (docs/predict.md, "Fitted onto the form"): the fabric's edge (edge_nodes: each
  /// row's turning picks, the first and last rows) pulled to the form's boundary curve, at this
  /// weight per node, as a person fitting the piece lays its edge along the form's. 0: off (the
  /// edge is pulled onto the form's surface only, and may slide along it).
  double edge = 0.0;
};

/// How the solve steps (docs/predict.md, "A quasi-Newton lay"): projective dynamics with Anderson
/// acceleration, or L-BFGS on the same energy with the global matrix as its initial Hessian.
enum class Method { anderson, lbfgs };

struct LayOptions {
  Weights weights;
  Method method = Method::anderson;  ///< lbfgs: lower energies at the same cap on the Table 1 rows, not yet the default (docs/predict.md)
  int lbfgs_history = 6;     ///< L-BFGS: the pairs (s, y) kept (20 laid hemisphere_72 no better)
  /// L-BFGS stopping rule: the energy fell by at most this share of itself over the last
  /// lbfgs_window iterations (scale-free: the energy at the minimum is not zero, the fabric does
  /// not fit its form), or a full step moved no node more than tolerance_mm; else the cap.
  double lbfgs_tol = 1e-5;
  int lbfgs_window = 5;
  int max_iterations = 100;  ///< the fixed cap: same input, same bits
  int query_every = 1;       ///< the pull queries the form every this many iterations, between them its tangent planes (> 1 is faster and less accurate: docs/predict.md)
  int anderson = 10;         ///< Anderson window (0: plain local-global)
  double tolerance_mm = 1e-4;  ///< stop when no node moved more than this in an iteration
  /// The weft rope's segments enter the global matrix at this share of their weight (1: plain
  /// projective dynamics). A rope slides freely (only Weights::weft_share holds a column), but
  /// the matrix of one spring per segment makes that slide as stiff as stretch, so the plain step
  /// crawls along it; with a lighter matrix the step is a preconditioned gradient step of the same
  /// energy (Liu et al. 2017), the same fixed point, and its right-hand side adds back the rest.
  double rope_matrix = 0.2;
  /// or when the energy's gradient |M (G(X) - X)| (M the global matrix, G the global step: with
  /// the right-hand side that adds back what M leaves out, -gradient E) fell to this share of the
  /// start's (0: off; docs/predict.md)
  double gradient_tol = 0.0;
  double stall = 0.0;        ///< or when the energy fell by at most this share over the last 10 iterations (0: off; the figures still move after the energy flattens)
};

struct Laid {
  Eigen::MatrixXd X;  ///< #nodes x 3, mm
  std::vector<int> triangles;  ///< on the form: each node's last closest point's triangle (ClosestPoints::closest_walk), else empty
  int iterations = 0;
  double energy = 0;
  /// The stopping rule ended the lay (no node moved tolerance_mm, the stall or gradient rule);
  /// false: max_iterations did, and the fabric was still moving (the figures are where the lay had
  /// got to: the boundary's slide along the form is the slowest mode, docs/predict.md).
  bool settled = false;
};

/// Precompute: the constraints of `fabric` and the one sparse factorisation of the global
/// step's matrix sum(w A^T A) (plus a proximal 1e-6 I for a free fabric, whose energy is
/// translation-invariant). `form` may be null: the free shape. `form` must outlive the solver.
class FabricSolver {
public:
  FabricSolver(const Fabric& fabric, const ClosestPoints* form, const LayOptions& options = {});

  /// Solve: from X0 (#nodes x 3), local-global iterations with Anderson acceleration and an
  /// energy check (an accelerated step that raises the energy is replaced by the plain step),
  /// until the stopping rule or max_iterations. Deterministic.
  Laid solve(Eigen::MatrixXd X0) const;

  /// The energy at X (projections taken at X).
  double energy(const Eigen::MatrixXd& X) const;

  /// The energy's gradient at X (#nodes x 3), as the L-BFGS lay takes it: M X - rhs(X) plus the shear
  /// targets' dependence on their cells' sides.
  Eigen::MatrixXd gradient(const Eigen::MatrixXd& X) const;

private:
  /// |x_a - x_b| -> [lo, hi] (a thread segment or the weak shear: lo = hi = its rest; the
  /// shear lock: the range of a cell's diagonal).
  struct Spring {
    int a, b;
    double lo, hi, w;
    int cell;   ///< a shear term following its cell's current sides (with the rope), else -1: [lo, hi] as stored
    bool lock;  ///< with cell >= 0: the lock's range, else the weak shear's right angle
  };
  /// The nodes' last closest points on the form, their triangles (where the next query's walk
  /// starts) and those triangles' normals.
  struct Feet {
    Eigen::MatrixXd points, normals;
    std::vector<int> triangles;
  };
  /// The local step at X: every projection, summed into the global step's right-hand side;
  /// the energy at X into *energy. The pull projects onto the form (AABB queries hinted by
  /// walks from `feet`, which receives the answers) when `query`, else onto each foot's tangent plane.
  /// `sides_gradient` (#nodes x 3, optional) receives the part of the energy's gradient that the
  /// right-hand side leaves out: the shear terms' targets follow their cells' current sides (with
  /// the rope), so their energy depends on X through the sides too (L-BFGS needs the whole gradient;
  /// the local-global step treats the targets as fixed).
  Eigen::MatrixXd project_rhs(const Eigen::MatrixXd& X, const Eigen::MatrixXd& prox, double* energy,
                              Feet* feet = nullptr, bool query = true, Eigen::MatrixXd* sides_gradient = nullptr) const;

  /// L-BFGS (Liu et al. 2017): the energy's gradient from the local step (M X - rhs), the global
  /// matrix's inverse as the initial inverse Hessian of the two-loop recursion, an Armijo
  /// backtracking line search on the energy. Deterministic.
  Laid solve_lbfgs(Eigen::MatrixXd X0) const;

  /// The global step: the factored matrix's solve for the three columns of rhs (#nodes x 3).
  Eigen::MatrixXd back_substitute(const Eigen::MatrixXd& rhs) const;
  const ClosestPoints* form_;
  LayOptions options_;
  int n_ = 0;
  struct Bend {
    int a, b, c;
    double w;
    std::array<double, 3> k;  ///< k0 x_a + k1 x_b + k2 x_c -> 0 (bend_coefficients)
  };
  /// One row's weft: springs_[begin, end) projected together onto sum |x_a - x_b| = rest.
  struct Rope {
    std::size_t begin, end;
    double rest;
    double compliance = 0;  ///< sum of its springs' 1 / w: the shortfall is shared in proportion to 1 / w (to the rests)
  };
  std::vector<Spring> springs_;
  /// The springs' node pairs, each once (a weft segment and its share spring, a cell's weak shear and
  /// its lock have the same two nodes): project_rhs takes each pair's difference and length once.
  std::vector<std::array<int, 2>> pairs_;
  std::vector<int> pair_of_;  ///< per spring: its pair (pairs_[pair_of_[i]] = {a, b})
  std::vector<std::array<int, 4>> cell_sides_;  ///< per cell: the pairs of its sides 0-1, 3-2 (weft), 0-3, 1-2 (warp)
  std::vector<Rope> ropes_;
  std::vector<int> rope_of_;  ///< per spring: its rope, or -1
  std::vector<std::array<int, 4>> cells_;  ///< each cell's corners (Cell::v)
  double lock_sin_ = 0;
  std::vector<Bend> bends_;
  std::vector<int> edge_;  ///< the nodes pulled to the form's boundary curve (Weights::edge > 0 and a form with a boundary)
  double prox_ = 0;
  Eigen::SparseMatrix<double> matrix_;  ///< the global matrix (for the gradient's norm)
  SupernodalFactor factor_;  ///< the global matrix's L D L^T (SimplicialLDLT ordered by FabricOrdering), by supernodes
};

}  // namespace weave::predict
