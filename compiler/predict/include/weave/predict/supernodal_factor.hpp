// The global step's factor by supernodes: P^T L D L^T P x = b for three right-hand sides, L's columns grouped.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace weave::predict {

/// A sparse L D L^T factor (L unit lower, its diagonal not stored, P a fill-reducing permutation),
/// its columns grouped into supernodes: runs of consecutive columns j..j+w-1 whose column j's rows
/// are j+1..j+w-1 and then the rows below the run, each next column the same rows less its own. The
/// rows below a run are stored once and their values row by row (the run's w values of a row
/// together), so a triangular sweep reads and writes each row of the right-hand side once per run,
/// not once per non-zero (on the fabric's METIS-ordered grid 90 % of L's non-zeros are in runs of
/// two columns or more, most of ten or more; docs/predict.md, "The global step by supernodes").
///
/// The forward sweep (L y = b) does each row's updates in the order of a column-by-column sweep
/// (its columns ascending, each a multiply and a subtraction): the same bits. The backward sweep
/// (L^T x = y) subtracts a column's terms from the rows below its run before those from its run
/// (a column-by-column sweep takes them by row, ascending): the same terms, other rounding.
class SupernodalFactor {
public:
  SupernodalFactor() = default;
  /// L: n x n, strictly lower (no diagonal stored), compressed, its rows ascending in each column
  /// (checked; the runs are found by comparing the columns' rows, so any such L will do). d: the n
  /// pivots. p: the permutation (P b, as Eigen's permutationP(); empty: the identity, as
  /// SimplicialLDLT leaves it in its natural ordering).
  SupernodalFactor(const Eigen::SparseMatrix<double>& L, const Eigen::VectorXd& d,
                   const Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int>& p);

  /// x with P^T L D L^T P x = b, for b #n x 3.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& b) const;

  int size() const { return n_; }
  int supernodes() const { return static_cast<int>(runs_.size()); }

private:
  struct Run {
    int first, width;  ///< columns first .. first + width - 1
    int below;         ///< its rows below the run: rows_[below .. below + count)
    int count;
    long long inner;   ///< the run's own strictly lower triangle, column by column: values_[inner ..)
    long long block;   ///< the rows below, row by row (width values a row): values_[block ..)
  };
  /// Runs this wide sweep two rows below them at a time as pairs of numbers (SIMD pairs, GCC's and
  /// Clang's vector extension), the backward sweep the run's columns as rows of sums.
  static constexpr int kWide = 2;
  using Pair = double __attribute__((vector_size(16)));
  int n_ = 0;
  int widest_ = 0;
  std::vector<Run> runs_;
  std::vector<int> rows_;
  std::vector<double> values_;
  Eigen::VectorXd d_;
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> p_;
};

}  // namespace weave::predict
