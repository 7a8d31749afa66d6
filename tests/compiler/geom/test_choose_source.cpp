// Tests of choose_source.cpp's geometry helpers: the mirror partners against a brute-force search.
#include <cmath>
#include <vector>

#include <catch2/catch.hpp>

#include "../../../compiler/geom/src/topology.hpp"  // internal: the radius is 1.5 mean edges
#include "weave/geom/choose_source.hpp"

using namespace weave;

namespace {

/// A wavy plate of n x n jittered vertices (deterministic), moved by `offset`.
geom::Mesh plate(int n, const Eigen::Vector3d& offset) {
  geom::Mesh m;
  m.V.resize(n * n, 3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double jx = 0.3 * std::sin(12.9898 * i + 78.233 * j), jy = 0.3 * std::cos(39.3468 * i + 11.135 * j);
      m.V.row(i * n + j) = Eigen::RowVector3d(i + jx, j + jy, 0.3 * std::sin(0.4 * i) * std::cos(0.3 * j)) + offset.transpose();
    }
  m.F.resize(2 * (n - 1) * (n - 1), 3);
  int f = 0;
  for (int i = 0; i + 1 < n; ++i)
    for (int j = 0; j + 1 < n; ++j) {
      const int a = i * n + j, b = a + n, c = b + 1, d = a + 1;
      m.F.row(f++) = Eigen::RowVector3i(a, b, c);
      m.F.row(f++) = Eigen::RowVector3i(a, c, d);
    }
  return m;
}

}  // namespace

TEST_CASE("choose_source: mirror partners are each vertex's nearest vertex to its mirror image within 1.5 mean edges", "[source][auto]") {
  // Near the origin and far from it (the grid's cell bounds then round at a larger scale).
  for (const Eigen::Vector3d offset : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1e5, -3e4, 2e4)}) {
    INFO("offset " << offset.transpose());
    const geom::Mesh m = plate(36, offset);
    // A tilted plane: some images fall off the plate (-1), most between the vertices.
    const geom::MirrorPlane mp{Eigen::Vector3d(1, 0.25, 0.1).normalized(), Eigen::Vector3d(17.3, 16.8, 0.2) + offset, 0};
    const std::vector<int> partners = geom::mirror_partners(m, mp);
    REQUIRE(partners.size() == static_cast<std::size_t>(m.vertices()));
    const double radius = 1.5 * geom::detail::mean_edge_length(m);
    int off = 0, differ = 0;
    for (int v = 0; v < m.vertices(); ++v) {
      const Eigen::Vector3d p = m.vertex(v);
      const Eigen::Vector3d r = p - 2.0 * mp.normal.dot(p - mp.point) * mp.normal;
      int best = -1;
      double best_d = radius * radius;
      for (int u = 0; u < m.vertices(); ++u) {  // every vertex: of equally near ones the lowest index
        const double d = (m.vertex(u) - r).squaredNorm();
        if (d < best_d || (d == best_d && u < best)) best_d = d, best = u;
      }
      off += best < 0;
      differ += partners[static_cast<std::size_t>(v)] != best;
    }
    CHECK(differ == 0);
    CHECK(off > 0);
    CHECK(off < m.vertices() / 2);
  }
}

TEST_CASE("choose_source: the screening on a screening mesh made apart is screen_sources' own", "[source][auto]") {
  const geom::Mesh m = plate(50, Eigen::Vector3d(0, 0, 0));  // 4802 faces: screened on a decimated copy
  geom::SurfaceJob job;
  job.source.kind = geom::SourceKind::automatic;
  job.source.bounds.warps = 100;
  job.stitch_width_mm = 2.0;
  job.stitch_height_mm = 1.0;
  const geom::Mesh coarse = geom::screening_mesh(m);
  CHECK(coarse.faces() < m.faces());
  const geom::Screening alone = geom::screen_sources(m, job), apart = geom::screen_sources(m, job, coarse);
  REQUIRE(!alone.ranked.empty());
  REQUIRE(apart.ranked.size() == alone.ranked.size());
  CHECK(apart.coarse_faces == alone.coarse_faces);
  for (std::size_t i = 0; i < alone.ranked.size(); ++i) {
    INFO("rank " << i + 1);
    CHECK(geom::recipe_text(apart.ranked[i].spec) == geom::recipe_text(alone.ranked[i].spec));
    CHECK(apart.ranked[i].score.total == alone.ranked[i].score.total);
  }
  // The mesh given is the one screened on (here the surface itself), and a small surface is its own.
  CHECK(geom::screen_sources(m, job, m).coarse_faces == m.faces());
  const geom::Mesh small = plate(20, Eigen::Vector3d(0, 0, 0));
  CHECK(geom::screening_mesh(small).F == small.F);
}
