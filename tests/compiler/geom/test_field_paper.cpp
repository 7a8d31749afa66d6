// The geodesic field against CGAL's exact geodesics on the paper's meshes (the vests and the triple peak), with the numbers docs/geometry.md states.
#include <cmath>

#include <catch2/catch.hpp>

#include "data_path.hpp"
#include "weave/geom/cut_source.hpp"
#include "weave/geom/exact_geodesic_distance.hpp"
#include "weave/geom/geodesic_distance.hpp"
#include "weave/geom/read_mesh_file.hpp"

using namespace weave::geom;

namespace {

/// The faces of `m` with every vertex within `band` mm of the plane x = 0, re-indexed.
Mesh band_around_x0(const Mesh& m, double band) {
  std::vector<int> keep_face, index(static_cast<std::size_t>(m.vertices()), -1);
  for (int f = 0; f < m.faces(); ++f) {
    bool in = true;
    for (int k = 0; k < 3; ++k) in = in && std::abs(m.V(m.F(f, k), 0)) <= band;
    if (in) keep_face.push_back(f);
  }
  Mesh out;
  out.F.resize(static_cast<Eigen::Index>(keep_face.size()), 3);
  int n = 0;
  for (std::size_t i = 0; i < keep_face.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      int& v = index[static_cast<std::size_t>(m.F(keep_face[i], k))];
      if (v < 0) v = n++;
      out.F(static_cast<Eigen::Index>(i), k) = v;
    }
  out.V.resize(n, 3);
  for (int v = 0; v < m.vertices(); ++v)
    if (index[static_cast<std::size_t>(v)] >= 0) out.V.row(index[static_cast<std::size_t>(v)]) = m.V.row(v);
  return out;
}

}  // namespace

// docs/geometry.md states the field's mean error against exact geodesics as 0.008-0.033 %
// (maxima 1.3-3.5 %, at vertices 2-3 mm from the source). Here: the vests at the paper's scale
// (6.5 mm per unit) cut to the 30 mm band around the source plane x = 0 (15k faces each, so
// that the O(F^2) oracle takes about a second), and the whole triple peak (10k faces, no darts).
// Measured 2026-12-16: mean 0.017 %, 0.016 %, 0.019 %; max 1.7 %, 2.6 %, 3.5 %.
TEST_CASE("geodesic_distance: on the paper's meshes, within the documented error of CGAL's exact geodesics",
          "[geom][field][oracle][paper]") {
  struct Case {
    const char* file;
    double band;  // mm either side of x = 0
  };
  for (const Case& c : {Case{"mannequin_front.obj", 30}, Case{"mannequin_back.obj", 30}, Case{"triple_peak.obj", 1e9}}) {
    INFO(c.file);
    const MeshFile mf = read_mesh_file(weave::test::source_path(std::string("examples/meshes/") + c.file), 6.5, {});
    const Mesh band = band_around_x0(mf.mesh, c.band);
    SourceSpec plane;
    plane.kind = SourceKind::plane;
    plane.normal = {1, 0, 0};
    plane.point = {0, 0, 0};
    const SourceCut cut = cut_source(band, plane);
    REQUIRE(cut.mesh.faces() > 9000);
    REQUIRE(cut.mesh.faces() < 17000);
    const Eigen::VectorXd D = geodesic_distance(cut.mesh, cut.source);
    const Eigen::VectorXd E = exact_geodesic_distance(cut.mesh, cut.source);
    double sum = 0, mx = 0;
    int n = 0;
    for (Eigen::Index v = 0; v < D.size(); ++v) {
      if (E[v] < 2.0) continue;  // as in the docs: vertices more than 2 mm from the source
      const double e = std::abs(D[v] - E[v]) / E[v];
      sum += e, mx = std::max(mx, e), ++n;
    }
    INFO(cut.mesh.faces() << " faces, " << n << " vertices: mean " << 100 * sum / n << " %, max " << 100 * mx << " %");
    REQUIRE(n > 4000);
    CHECK(sum / n < 0.00033);
    CHECK(mx < 0.04);
  }
}
