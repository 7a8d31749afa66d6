// Triangular sweeps by supernodes: each row of the right-hand side read and written once per run of columns.
#include "weave/predict/supernodal_factor.hpp"

#include <algorithm>
#include <array>

#include "weave/diag/diagnostics.hpp"

namespace weave::predict {

SupernodalFactor::SupernodalFactor(const Eigen::SparseMatrix<double>& L, const Eigen::VectorXd& d,
                                   const Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int>& p)
    : n_(static_cast<int>(L.cols())), d_(d), p_(p) {
  if (p_.size() == 0) p_.setIdentity(n_);  // SimplicialLDLT keeps none in its natural ordering
  WEAVE_ASSERT(L.rows() == L.cols() && d.size() == L.cols() && p_.size() == L.cols(), "a square factor, its pivots and its permutation");
  WEAVE_ASSERT(L.isCompressed(), "the factor is compressed");
  const int* outer = L.outerIndexPtr();
  const int* inner = L.innerIndexPtr();
  const double* value = L.valuePtr();
  for (int j = 0; j < n_; ++j)
    for (int q = outer[j]; q < outer[j + 1]; ++q)
      WEAVE_ASSERT(inner[q] > j && (q == outer[j] || inner[q] > inner[q - 1]), "the factor is strictly lower, its rows ascending");
  // Column c joins the run of column c - 1 when c - 1's rows are c and then c's rows.
  auto continues = [&](int c) {
    const int a = outer[c - 1], b = outer[c];
    if (b - a != outer[c + 1] - b + 1 || inner[a] != c) return false;
    return std::equal(inner + a + 1, inner + b, inner + b);
  };
  // Every non-zero once, and the rows below each run once: no room to spare (the factor is the
  // solver's largest array).
  values_.reserve(static_cast<std::size_t>(outer[n_]));
  for (int j = 0; j < n_;) {
    int w = 1;
    while (j + w < n_ && continues(j + w)) ++w;
    const int last = j + w - 1;
    Run run{j, w, static_cast<int>(rows_.size()), outer[last + 1] - outer[last], static_cast<long long>(values_.size()), 0};
    rows_.insert(rows_.end(), inner + outer[last], inner + outer[last + 1]);
    // The run's own triangle: the first w - 1 - k values of its column k.
    for (int k = 0; k < w; ++k) values_.insert(values_.end(), value + outer[j + k], value + outer[j + k] + (w - 1 - k));
    // The rows below, row by row: row r's value in column k is that column's (w - 1 - k + r)-th.
    const auto count = static_cast<std::size_t>(run.count), width = static_cast<std::size_t>(w);
    run.block = static_cast<long long>(values_.size());
    values_.resize(values_.size() + count * width);
    double* block = values_.data() + run.block;
    for (int k = 0; k < w; ++k) {
      const double* column = value + outer[j + k] + (w - 1 - k);
      for (std::size_t r = 0; r < count; ++r) block[r * width + static_cast<std::size_t>(k)] = column[r];
    }
    runs_.push_back(run);
    widest_ = std::max(widest_, w);
    j += w;
  }
  rows_.shrink_to_fit();
  runs_.shrink_to_fit();
}

Eigen::MatrixXd SupernodalFactor::solve(const Eigen::MatrixXd& b) const {
  WEAVE_ASSERT(b.rows() == n_ && b.cols() == 3, "three right-hand sides, one row per unknown");
  using Rows = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
  Rows permuted = p_ * b;
  double* y = permuted.data();
  // Offset of column k's values in a run's own triangle of width w.
  auto triangle = [](int w, int k) { return static_cast<long long>(k) * (w - 1) - static_cast<long long>(k) * (k - 1) / 2; };
  // L y = b: each row's updates from its columns in ascending order, as a column-by-column sweep.
  std::vector<Pair> broadcast(3 * static_cast<std::size_t>(widest_));
  for (const Run& run : runs_) {
    const int w = run.width;
    double* own = y + 3 * static_cast<std::ptrdiff_t>(run.first);
    for (int k = 0; k < w; ++k) {
      const double* lk = values_.data() + run.inner + triangle(w, k);
      const double y0 = own[3 * k], y1 = own[3 * k + 1], y2 = own[3 * k + 2];
      for (int i = k + 1; i < w; ++i) {
        const double l = lk[i - k - 1];
        own[3 * i] -= l * y0;
        own[3 * i + 1] -= l * y1;
        own[3 * i + 2] -= l * y2;
      }
    }
    const int* below = rows_.data() + run.below;
    int r = 0;
    if (w >= kWide) {
      // Two rows below at a time, as pairs of numbers (each row still takes its columns one by one,
      // ascending), against the run's own rows broadcast into pairs.
      for (int k = 0; k < 3 * w; ++k) broadcast[static_cast<std::size_t>(k)] = Pair{own[k], own[k]};
      const Pair* o = broadcast.data();
      const double* values = values_.data() + run.block;
      for (; r + 1 < run.count; r += 2) {
        double* ya = y + 3 * static_cast<std::ptrdiff_t>(below[r]);
        double* yb = y + 3 * static_cast<std::ptrdiff_t>(below[r + 1]);
        const double* la = values + static_cast<std::ptrdiff_t>(r) * w;
        const double* lb = la + w;
        Pair x0{ya[0], yb[0]}, x1{ya[1], yb[1]}, x2{ya[2], yb[2]};
        for (int k = 0; k < w; ++k) {
          const Pair l{la[k], lb[k]};
          x0 -= l * o[3 * k];
          x1 -= l * o[3 * k + 1];
          x2 -= l * o[3 * k + 2];
        }
        ya[0] = x0[0], yb[0] = x0[1];
        ya[1] = x1[0], yb[1] = x1[1];
        ya[2] = x2[0], yb[2] = x2[1];
      }
    }
    const double* row_values = values_.data() + run.block + static_cast<std::ptrdiff_t>(r) * w;
    for (; r < run.count; ++r, row_values += w) {
      double* yr = y + 3 * static_cast<std::ptrdiff_t>(below[r]);
      double r0 = yr[0], r1 = yr[1], r2 = yr[2];
      for (int k = 0; k < w; ++k) {
        const double l = row_values[k];
        r0 -= l * own[3 * k];
        r1 -= l * own[3 * k + 1];
        r2 -= l * own[3 * k + 2];
      }
      yr[0] = r0;
      yr[1] = r1;
      yr[2] = r2;
    }
  }
  for (int j = 0; j < n_; ++j) permuted.row(j) /= d_(j);
  // L^T x = y: a run's columns take the rows below it first (each row read once for the whole run),
  // then their own triangle, last column first.
  std::vector<double> acc(3 * static_cast<std::size_t>(widest_));
  std::array<std::vector<double>, 3> sums;
  for (auto& v : sums) v.resize(static_cast<std::size_t>(widest_));
  for (auto run = runs_.rbegin(); run != runs_.rend(); ++run) {
    const int w = run->width;
    double* own = y + 3 * static_cast<std::ptrdiff_t>(run->first);
    if (w < kWide) std::copy(own, own + 3 * w, acc.begin());
    const double* row_values = values_.data() + run->block;
    if (w >= kWide) {
      // The run's columns as three rows of sums, two rows below at a time (each column still takes
      // them one by one, ascending): loops over the run's columns, which vectorise.
      double* __restrict s0 = sums[0].data();
      double* __restrict s1 = sums[1].data();
      double* __restrict s2 = sums[2].data();
      for (int k = 0; k < w; ++k) {
        s0[k] = own[3 * k];
        s1[k] = own[3 * k + 1];
        s2[k] = own[3 * k + 2];
      }
      const int* below = rows_.data() + run->below;
      int r = 0;
      for (; r + 1 < run->count; r += 2, row_values += 2 * w) {
        const double* ya = y + 3 * static_cast<std::ptrdiff_t>(below[r]);
        const double* yb = y + 3 * static_cast<std::ptrdiff_t>(below[r + 1]);
        const double a0 = ya[0], a1 = ya[1], a2 = ya[2], b0 = yb[0], b1 = yb[1], b2 = yb[2];
        const double* __restrict la = row_values;
        const double* __restrict lb = row_values + w;
        for (int k = 0; k < w; ++k) {
          s0[k] = (s0[k] - la[k] * a0) - lb[k] * b0;
          s1[k] = (s1[k] - la[k] * a1) - lb[k] * b1;
          s2[k] = (s2[k] - la[k] * a2) - lb[k] * b2;
        }
      }
      if (r < run->count) {
        const double* ya = y + 3 * static_cast<std::ptrdiff_t>(below[r]);
        const double a0 = ya[0], a1 = ya[1], a2 = ya[2];
        const double* __restrict la = row_values;
        for (int k = 0; k < w; ++k) {
          s0[k] -= la[k] * a0;
          s1[k] -= la[k] * a1;
          s2[k] -= la[k] * a2;
        }
      }
      for (int k = 0; k < w; ++k) {
        acc[3 * static_cast<std::size_t>(k)] = s0[k];
        acc[3 * static_cast<std::size_t>(k) + 1] = s1[k];
        acc[3 * static_cast<std::size_t>(k) + 2] = s2[k];
      }
    }
    for (int r = 0; w < kWide && r < run->count; ++r, row_values += w) {
      const double* yr = y + 3 * static_cast<std::ptrdiff_t>(rows_[static_cast<std::size_t>(run->below + r)]);
      const double r0 = yr[0], r1 = yr[1], r2 = yr[2];
      for (int k = 0; k < w; ++k) {
        const double l = row_values[k];
        acc[3 * static_cast<std::size_t>(k)] -= l * r0;
        acc[3 * static_cast<std::size_t>(k) + 1] -= l * r1;
        acc[3 * static_cast<std::size_t>(k) + 2] -= l * r2;
      }
    }
    for (int k = w - 1; k >= 0; --k) {
      const double* lk = values_.data() + run->inner + triangle(w, k);
      double a0 = acc[3 * static_cast<std::size_t>(k)], a1 = acc[3 * static_cast<std::size_t>(k) + 1], a2 = acc[3 * static_cast<std::size_t>(k) + 2];
      for (int i = k + 1; i < w; ++i) {
        const double l = lk[i - k - 1];
        a0 -= l * own[3 * i];
        a1 -= l * own[3 * i + 1];
        a2 -= l * own[3 * i + 2];
      }
      own[3 * k] = a0;
      own[3 * k + 1] = a1;
      own[3 * k + 2] = a2;
    }
  }
  return p_.transpose() * permuted;
}

}  // namespace weave::predict
