// Pass "field": geodesic distance from the source vertices over the mesh (fast marching).
#pragma once

#include <array>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "weave/geom/mesh.hpp"

namespace weave::geom {

/// Unsigned geodesic distance (mm) from the vertex set `sources` (and the mesh edges joining two
/// of them) to every vertex of `m`, to second order: fast marching on m and on its 1-to-4
/// midpoint subdivision (the same surface, edges halved), combined by Richardson extrapolation
/// D = 2 D_{h/2} - D_h, which cancels fast marching's first-order error (measured: warp length
/// errors fall from 4 % to below 0.15 % on a 1 mm hemisphere mesh). A single source vertex (a
/// point source) starts from straight-line distances on its first rings (2 coarse, 4 fine),
/// which removes the point singularity's offset. When the mean relative correction
/// |D_{h/2} - D_h| / D exceeds 0.1 % (steep, strongly curved surfaces: the triple peak), the
/// extrapolation uses h/2 and h/4 instead (16 F faces). Meshes above 600k faces
/// skip the subdivision (their edges are short enough). Independent solves run on both cores
/// (oneTBB); the result does not depend on the schedule. Postcondition (checked,
/// diag::InternalError otherwise): every distance finite and >= 0. Complexity O(F log F).
Eigen::VectorXd geodesic_distance(const Mesh& m, const std::vector<int>& sources);

/// The field of geodesic_distance computed in stages, for `darts = auto`: the constructor solves h
/// and h/2; when their correction asks for h/4, values() is first the h/2 estimate
/// 2 D_{h/2} - D_h (enough to find the interior extrema that darts are cut from) and finish()
/// adds the h/4 level. With `side` (#V, from cut_source: +1, -1, 0 on the source; empty =
/// unsigned) the values are negated where side < 0, and a source that splits the surface into two
/// sides (no face touching both) is marched one side per core; unfolding an obtuse corner then
/// stops at a vertex on the other side (a geodesic does not cross its source). `keep_levels`: the
/// levels' values and adjacency stay, for the field after a cut below.
class GeodesicField {
 public:
  GeodesicField(const Mesh& m, const std::vector<int>& sources, const std::vector<int>& side, bool keep_levels = false);
  /// The field on `m`, the mesh `before` was solved on with darts cut (cut_dart; `original`, #V:
  /// each vertex's vertex before the cut, identity on the old ones; same sources), equal to
  /// GeodesicField(m, sources, side) finished when that makes the same h/4 decision, within 1e-9 mm
  /// (tested; measured: identical bits). Each level solved before
  /// the cut is re-solved only where the cut changes it: a front from the cut's lips, stopped where
  /// the new distances stop differing from the old ones (see resolved()); a level not solved before
  /// is solved in full. When `before` needed h/4, that decision stands (a slit does not change how
  /// steep the surface is): h/2 and h/4 are solved at once, the h level (which only serves the
  /// decision) is not, and the field is complete on return. Keeps its levels (a later cut).
  GeodesicField(const Mesh& m, const std::vector<int>& sources, const std::vector<int>& side, GeodesicField&& before,
                const std::vector<int>& original);
  ~GeodesicField();
  GeodesicField(GeodesicField&&) noexcept;
  GeodesicField& operator=(GeodesicField&&) noexcept;
  /// #V, mm: the final field once complete(), else the h/2 estimate.
  const Eigen::VectorXd& values() const;
  /// No level is pending: values() is the final field.
  bool complete() const;
  /// The correction asked for the h/4 level.
  bool refined() const;
  /// Solves the pending h/4 level (nothing when complete()). The mesh given to the constructor
  /// must still be alive and unchanged.
  void finish();
  /// Per level (h, h/2, h/4): how many vertices the field after a cut settled anew; -1 where the
  /// level was solved in full or not at all.
  const std::array<int, 3>& resolved() const;

 private:
  struct State;
  GeodesicField(const Mesh& m, const std::vector<int>& sources, const std::vector<int>& side, State* before,
                const std::vector<int>& original, bool keep_levels);
  std::unique_ptr<State> s_;
};

/// The final GeodesicField(m, sources, side): geodesic_distance negated on the vertices whose
/// `side` is < 0 (the signed field of a curve source; `side` from cut_source, #V).
Eigen::VectorXd signed_geodesic_distance(const Mesh& m, const std::vector<int>& sources, const std::vector<int>& side);

/// One fast-marching solve, first order, the building block of geodesic_distance. on the triangle mesh (Kimmel-Sethian planar-front update, first order):
/// each vertex is settled once in order of distance; a vertex is updated from a face by the
/// planar wavefront through the face's two settled vertices when the front arrives from inside
/// the face, else along the edges. Obtuse corners are handled by unfolding the neighbouring
/// faces into the corner's plane until a vertex inside the corner's cone is found (virtual edge).
/// Postcondition (checked, diag::InternalError otherwise): every distance is finite and >= 0.
/// Requires a connected mesh and at least one source. Complexity O(F log F).
Eigen::VectorXd fast_marching(const Mesh& m, const std::vector<int>& sources);

namespace detail {
class Csr;
/// fast_marching with m's faces per vertex given (`Topology::vertex_faces` or `vertex_face_rows(m)`),
/// for a caller that has them already: the same distances.
Eigen::VectorXd fast_marching(const Mesh& m, const Csr& vertex_faces, const std::vector<int>& sources);

/// The march's geometry of every face of a base mesh (edge lengths, Gram inverses), computed once
/// for many marches on cuts of it (`source = auto`'s screening cuts the coarse mesh by one plane a
/// candidate and keeps most faces as they were). The base must outlive it.
class BaseFaceGeometry {
 public:
  explicit BaseFaceGeometry(const Mesh& base);
  ~BaseFaceGeometry();
  BaseFaceGeometry(const BaseFaceGeometry&) = delete;
  BaseFaceGeometry& operator=(const BaseFaceGeometry&) = delete;
  /// fast_marching(cut, sources) with `cut`'s faces per vertex given: a face of `cut` whose corners
  /// are a base face's, in the same order (the cut's faces in the base's order), at the base's
  /// positions bit for bit, takes that face's geometry; any other face's is computed. A face's
  /// geometry depends only on its corners' positions in order, so the distances are fast_marching's.
  Eigen::VectorXd fast_marching(const Mesh& cut, const Csr& vertex_faces, const std::vector<int>& sources) const;

 private:
  struct Frames;
  const Mesh& base_;
  std::unique_ptr<Frames> frames_;
};
}  // namespace detail

}  // namespace weave::geom
