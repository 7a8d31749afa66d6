// Tests of weave::predict::ClosestPoints: the walked queries give the tree's answers.
#include <cmath>
#include <random>

#include <catch2/catch.hpp>

#include "weave/geom/mesh.hpp"
#include "weave/predict/closest_points.hpp"

using namespace weave;

namespace {

// A closed sphere of radius 20 mm (curved everywhere, so a wrong local minimum would show).
geom::Mesh sphere() {
  const int nu = 48, nv = 24;
  geom::Mesh m;
  m.V.resize(2 + nu * (nv - 1), 3);
  m.V.row(0) << 0, 0, 20;
  m.V.row(1) << 0, 0, -20;
  for (int j = 1; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const double th = M_PI * j / nv, ph = 2 * M_PI * i / nu;
      m.V.row(2 + (j - 1) * nu + i) << 20 * std::sin(th) * std::cos(ph), 20 * std::sin(th) * std::sin(ph), 20 * std::cos(th);
    }
  auto at = [&](int j, int i) { return 2 + (j - 1) * nu + (i % nu); };
  std::vector<Eigen::Vector3i> f;
  for (int i = 0; i < nu; ++i) {
    f.emplace_back(0, at(1, i), at(1, i + 1));
    f.emplace_back(1, at(nv - 1, i + 1), at(nv - 1, i));
    for (int j = 1; j + 1 < nv; ++j) {
      f.emplace_back(at(j, i), at(j + 1, i), at(j + 1, i + 1));
      f.emplace_back(at(j, i), at(j + 1, i + 1), at(j, i + 1));
    }
  }
  m.F.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (std::size_t k = 0; k < f.size(); ++k) m.F.row(static_cast<Eigen::Index>(k)) = f[k].transpose();
  return m;
}

// n points P at radius(t) in uniformly random directions, and Q: each moved 3 mm in a random
// direction, then mapped by radius_q(q, t) (t uniform in [-1, 1]).
struct Moves {
  Eigen::MatrixXd P, Q;
};
template <typename Radius, typename RadiusQ>
Moves random_moves(unsigned seed, Eigen::Index n, const Radius& radius, const RadiusQ& radius_q) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  auto direction = [&] { return Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized(); };
  Moves m{Eigen::MatrixXd(n, 3), Eigen::MatrixXd(n, 3)};
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d p = direction() * radius(u(rng));
    const Eigen::Vector3d q = p + 3 * direction();
    m.P.row(i) = p.transpose();
    m.Q.row(i) = radius_q(q, u(rng)).transpose();
  }
  return m;
}

}  // namespace

TEST_CASE("closest points: walking from the last answer's triangle finds the tree's nearest point", "[predict][closest]") {
  const geom::Mesh m = sphere();
  const predict::ClosestPoints form(m.V, m.F);
  // 500 points within 1.5 mm of the sphere, each moved 3 mm (several triangles) between two queries.
  const auto [P, Q] = random_moves(7, 500, [](double t) { return 20 + 1.5 * t; }, [](const Eigen::Vector3d& q, double) { return q; });
  std::vector<int> triangles;
  Eigen::MatrixXd normals;
  const Eigen::MatrixXd first = form.closest_walk(P, triangles, &normals);  // no start: the tree
  CHECK((first - form.closest(P)).cwiseAbs().maxCoeff() < 1e-9);
  const std::vector<int> from = triangles;
  const Eigen::MatrixXd walked = form.closest_walk(Q, triangles, &normals);
  const Eigen::MatrixXd tree = form.closest(Q);
  int moved = 0;
  for (Eigen::Index i = 0; i < Q.rows(); ++i) {
    INFO("point " << i);
    CHECK((walked.row(i) - Q.row(i)).norm() == Approx((tree.row(i) - Q.row(i)).norm()).margin(1e-9));
    CHECK(std::fabs(normals.row(i).norm() - 1) < 1e-9);
    moved += triangles[static_cast<std::size_t>(i)] != from[static_cast<std::size_t>(i)];
  }
  CHECK(moved > 400);  // the walks did go somewhere
}

TEST_CASE("closest points: a start on the far side of the form falls back to the tree", "[predict][closest]") {
  const geom::Mesh m = sphere();
  const predict::ClosestPoints form(m.V, m.F);
  Eigen::MatrixXd P(2, 3);
  P << 0, 0, 20.5, 0, 0, -20.5;
  std::vector<int> triangles;
  form.closest_walk(P, triangles);
  std::swap(triangles[0], triangles[1]);  // each point starts at the other pole
  const Eigen::MatrixXd C = form.closest_walk(P, triangles);
  CHECK(C(0, 2) == Approx(20).margin(1e-9));
  CHECK(C(1, 2) == Approx(-20).margin(1e-9));
}

TEST_CASE("closest points: a walked answer too far to trust is checked by the tree, from the walk's answer", "[predict][closest]") {
  // Points 4-10 mm outside the sphere (farther than two mean edge lengths from it): each walk's
  // answer goes to the tree as its first bound; the answer must be the tree's own.
  const geom::Mesh m = sphere();
  const predict::ClosestPoints form(m.V, m.F);
  const auto [P, Q] = random_moves(11, 300, [](double) { return 27.0; }, [](const Eigen::Vector3d& q, double t) {
    return Eigen::Vector3d(q.normalized() * (24 + 6 * std::fabs(t)));
  });
  std::vector<int> triangles;
  form.closest_walk(P, triangles);
  const Eigen::MatrixXd walked = form.closest_walk(Q, triangles), tree = form.closest(Q);
  for (Eigen::Index i = 0; i < Q.rows(); ++i) {
    INFO("point " << i);
    CHECK((walked.row(i) - Q.row(i)).norm() == Approx((tree.row(i) - Q.row(i)).norm()).margin(1e-12));
    CHECK((walked.row(i) - tree.row(i)).norm() < 1e-9);
  }
}

TEST_CASE("closest points: the boundary curve is the edges of one triangle, none on a closed form", "[predict][closest][edge]") {
  // A 100 mm square of two triangles: its boundary is the square's outline, not the diagonal.
  Eigen::MatrixXd V(4, 3);
  V << -50, -50, 0, 50, -50, 0, 50, 50, 0, -50, 50, 0;
  Eigen::MatrixXi F(2, 3);
  F << 0, 1, 2, 0, 2, 3;
  const predict::ClosestPoints square(V, F);
  REQUIRE(square.has_boundary());
  Eigen::MatrixXd P(3, 3);
  P << 40, 10, 3,  // nearest the side x = 50
      1, 2, 0,     // 48 mm from the sides x = 50 and y = 50, 51-52 mm from the others: not the diagonal
      -70, -60, 0; // beyond the corner
  const Eigen::MatrixXd C = square.closest_on_boundary(P);
  CHECK((C.row(0) - Eigen::RowVector3d(50, 10, 0)).norm() < 1e-9);
  CHECK((C.row(1) - P.row(1)).norm() == Approx(48.0));
  CHECK(std::fabs(C(1, 2)) < 1e-12);
  CHECK((C.row(2) - Eigen::RowVector3d(-50, -50, 0)).norm() < 1e-9);
  const geom::Mesh closed = sphere();
  CHECK_FALSE(predict::ClosestPoints(closed.V, closed.F).has_boundary());
}

TEST_CASE("closest points: a zero-area sliver inside the form does not open a boundary there", "[predict][closest][edge]") {
  // A 2 mm square whose inner segment 4-6-5 (y = 1) is a T-junction: the faces below it have the
  // edge 4-5, those above the edges 4-6 and 6-5, and the collinear sliver (4, 5, 6) joins them. A
  // mesh file's form can hold such a sliver (predict --target does not repair it): dropped from
  // the closest-point queries, it must still count in the boundary, which is the square's outline only.
  Eigen::MatrixXd V(7, 3);
  V << 0, 0, 0, 2, 0, 0, 2, 2, 0, 0, 2, 0, 0.5, 1, 0, 1.5, 1, 0, 1, 1, 0;
  Eigen::MatrixXi F(8, 3);
  F << 0, 1, 5, 0, 5, 4, 1, 2, 5, 0, 4, 3, 3, 4, 6, 3, 6, 2, 2, 6, 5, 4, 5, 6;
  const predict::ClosestPoints form(V, F);
  REQUIRE(form.has_boundary());
  Eigen::MatrixXd P(1, 3);
  P << 1, 1.05, 0;  // 0.05 mm above the segment, 0.95 mm below the side y = 2
  const Eigen::MatrixXd C = form.closest_on_boundary(P);
  CHECK((C.row(0) - Eigen::RowVector3d(1, 2, 0)).norm() < 1e-12);
}

TEST_CASE("closest points: a seam of coincident vertices inside the form does not open a boundary there", "[predict][closest][edge]") {
  // The 100 mm square's two triangles with their own copies of the diagonal's corners (an OBJ or PLY
  // file split along a texture seam: predict --target does not weld it). The boundary is the outline.
  Eigen::MatrixXd V(6, 3);
  V << -50, -50, 0, 50, -50, 0, 50, 50, 0, -50, -50, 0, 50, 50, 0, -50, 50, 0;
  Eigen::MatrixXi F(2, 3);
  F << 0, 1, 2, 3, 4, 5;
  const predict::ClosestPoints square(V, F);
  REQUIRE(square.has_boundary());
  Eigen::MatrixXd P(1, 3);
  P << 1, 2, 0;  // 0.7 mm from the diagonal, 48 mm from the sides x = 50 and y = 50
  const Eigen::MatrixXd C = square.closest_on_boundary(P);
  CHECK((C.row(0) - P.row(0)).norm() == Approx(48.0));
}
