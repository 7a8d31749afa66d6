// Tests of weave::predict::SupernodalFactor: the global step's sweeps by runs of columns against a column-by-column sweep.
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include <Eigen/SparseCholesky>

#include "weave/predict/lay_fabric.hpp"
#include "weave/predict/supernodal_factor.hpp"

using namespace weave;

namespace {

using Ldlt = Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, predict::FabricOrdering>;
using NaturalLdlt = Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>>;

template <class Factor>
predict::SupernodalFactor by_runs(const Factor& ldlt) {
  return predict::SupernodalFactor(ldlt.matrixL().nestedExpression(), ldlt.vectorD(), ldlt.permutationP());
}

// The sweep the solver took before: column by column, each non-zero a multiply and a subtraction.
template <class Factor>
Eigen::MatrixXd by_columns(const Factor& ldlt, const Eigen::MatrixXd& b) {
  using Rows = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
  const bool permuted = ldlt.permutationP().size() > 0;  // none in the natural ordering
  Rows y = permuted ? Rows(ldlt.permutationP() * b) : Rows(b);
  const auto& L = ldlt.matrixL().nestedExpression();
  const auto n = static_cast<int>(L.cols());
  for (int j = 0; j < n; ++j) {
    const Eigen::RowVector3d yj = y.row(j);
    for (int p = L.outerIndexPtr()[j]; p < L.outerIndexPtr()[j + 1]; ++p) y.row(L.innerIndexPtr()[p]) -= L.valuePtr()[p] * yj;
  }
  for (int j = 0; j < n; ++j) y.row(j) /= ldlt.vectorD()(j);
  for (int j = n - 1; j >= 0; --j) {
    Eigen::RowVector3d yj = y.row(j);
    for (int p = L.outerIndexPtr()[j]; p < L.outerIndexPtr()[j + 1]; ++p) yj -= L.valuePtr()[p] * y.row(L.innerIndexPtr()[p]);
    y.row(j) = yj;
  }
  return permuted ? Eigen::MatrixXd(ldlt.permutationPinv() * y) : Eigen::MatrixXd(y);
}

// A side x side grid with springs to the four neighbours, bending over three nodes in a line and a
// pull on every node: the fabric's stencil.
Eigen::SparseMatrix<double> grid(int side) {
  std::vector<Eigen::Triplet<double>> t;
  auto id = [side](int r, int c) { return r * side + c; };
  auto add = [&t](const std::vector<std::pair<int, double>>& terms, double w) {
    for (const auto& [i, a] : terms)
      for (const auto& [j, b] : terms) t.emplace_back(i, j, w * a * b);
  };
  for (int r = 0; r < side; ++r)
    for (int c = 0; c < side; ++c) {
      add({{id(r, c), 1.0}}, 0.1);
      if (c + 1 < side) add({{id(r, c), 1.0}, {id(r, c + 1), -1.0}}, 1.0);
      if (r + 1 < side) add({{id(r, c), 1.0}, {id(r + 1, c), -1.0}}, 0.7);
      if (c + 2 < side) add({{id(r, c), 1.0}, {id(r, c + 1), -2.0}, {id(r, c + 2), 1.0}}, 0.001);
      if (r + 2 < side) add({{id(r, c), 1.0}, {id(r + 1, c), -2.0}, {id(r + 2, c), 1.0}}, 0.001);
    }
  Eigen::SparseMatrix<double> A(side * side, side * side);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

Eigen::MatrixXd random_rhs(Eigen::Index n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-100.0, 100.0);
  Eigen::MatrixXd b(n, 3);
  for (Eigen::Index i = 0; i < b.size(); ++i) b.data()[i] = u(rng);
  return b;
}

}  // namespace

TEST_CASE("supernodal: the fabric's grid is solved by runs of columns, to rounding of a column-by-column sweep",
          "[predict][solve][supernodal]") {
  const Eigen::SparseMatrix<double> A = grid(40);
  const Ldlt ldlt(A);
  REQUIRE(ldlt.info() == Eigen::Success);
  const predict::SupernodalFactor factor = by_runs(ldlt);
  CHECK(factor.size() == 1600);
  CHECK(factor.supernodes() < factor.size() * 2 / 3);  // METIS's separators are runs of many columns
  const Eigen::MatrixXd b = random_rhs(A.rows(), 7);
  const Eigen::MatrixXd x = factor.solve(b);
  const Eigen::MatrixXd reference = by_columns(ldlt, b);
  CHECK((x - reference).norm() <= 1e-13 * reference.norm());
  CHECK((A * x - b).norm() <= 1e-10 * b.norm());
  CHECK(x != reference);  // the backward sweep's other order rounds differently somewhere
}

TEST_CASE("supernodal: runs of one column give the same bits as a column-by-column sweep", "[predict][solve][supernodal]") {
  // A chain (tridiagonal) in its own order: each column's only row is the next column, so each run
  // is one column (the last two one run, whose first column has no row below the run) and the
  // backward sweep takes each column's terms in the same order as a column-by-column one.
  const int n = 200;
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, 2.5 + 0.01 * i);
    if (i + 1 < n) {
      t.emplace_back(i, i + 1, -1.0 - 0.001 * i);
      t.emplace_back(i + 1, i, -1.0 - 0.001 * i);
    }
  }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  const NaturalLdlt ldlt(A);
  REQUIRE(ldlt.info() == Eigen::Success);
  CHECK(by_runs(ldlt).supernodes() == n - 1);
  const Eigen::MatrixXd b = random_rhs(n, 11);
  const Eigen::MatrixXd x = by_runs(ldlt).solve(b);
  CHECK(x == by_columns(ldlt, b));
  CHECK((A * x - b).norm() <= 1e-12 * b.norm());
}

TEST_CASE("supernodal: a dense factor is one run, a diagonal one a run per column, an empty one solves to nothing",
          "[predict][solve][supernodal]") {
  Eigen::MatrixXd dense = Eigen::MatrixXd::Constant(6, 6, -0.3);
  dense.diagonal().setConstant(3.0);
  const Eigen::SparseMatrix<double> A = dense.sparseView();
  const NaturalLdlt full(A);
  REQUIRE(full.info() == Eigen::Success);
  const predict::SupernodalFactor one = by_runs(full);
  CHECK(one.supernodes() == 1);
  const Eigen::MatrixXd b = random_rhs(6, 3);
  CHECK((dense * one.solve(b) - b).norm() <= 1e-12 * b.norm());

  Eigen::SparseMatrix<double> D(4, 4);
  for (int i = 0; i < 4; ++i) D.insert(i, i) = 1.0 + i;
  const NaturalLdlt diagonal(D);
  const predict::SupernodalFactor each = by_runs(diagonal);
  CHECK(each.supernodes() == 4);
  const Eigen::MatrixXd c = random_rhs(4, 5);
  CHECK(each.solve(c) == by_columns(diagonal, c));

  const predict::SupernodalFactor empty(Eigen::SparseMatrix<double>(0, 0), Eigen::VectorXd(0),
                                        Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int>(0));
  CHECK(empty.supernodes() == 0);
  CHECK(empty.solve(Eigen::MatrixXd(0, 3)).rows() == 0);
}
