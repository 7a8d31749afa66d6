// Pass "darts": cut the surface open along a path so that the warps can end there.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "weave/geom/mesh.hpp"

namespace weave::geom {

/// A mesh after a cut, with where each vertex came from.
struct DartCut {
  Mesh mesh;                  ///< the input with the path's vertices duplicated on one side
  std::vector<int> original;  ///< #V: the input vertex each vertex copies (identity for old ones)
  std::vector<int> path;      ///< the cut's vertices (input ids), tip first
};

/// Opens `m` (manifold, consistently oriented) along `path`, a chain of mesh edges whose last
/// vertex lies on the boundary and whose inner vertices do not: every path vertex but an
/// interior tip gets a copy used by the faces on the right of the path (the tip also when it
/// lies on a boundary, which joins two boundary loops). New vertices are appended after the
/// old ones, so old vertex ids stay valid. A slit from an interior tip keeps a disk a disk.
/// Complexity O(F + path x valence).
DartCut cut_dart(const Mesh& m, const std::vector<int>& path);

/// One dart the pipeline cut: from an interior point along mesh edges to the boundary.
struct DartRecord {
  Eigen::Vector3d from;      ///< mm: the interior end (the extremum for automatic darts)
  Eigen::Vector3d to;        ///< mm: the boundary end
  double length_mm = 0;      ///< length of the cut along the surface
  bool automatic = false;    ///< cut by `darts = auto` (else a `dart` line of the recipe)
};

/// The record of a dart along `path` (mesh vertex ids, interior end first) on `m`, before it is cut.
DartRecord dart_record(const Mesh& m, const std::vector<int>& path, bool automatic);

/// cut_dart applied in place; `side` (per vertex, may be null) is carried to the copies. Returns
/// DartCut::original (#V after the cut: each vertex's vertex before it).
std::vector<int> apply_dart(Mesh& m, std::vector<int>* side, const std::vector<int>& path);

}  // namespace weave::geom
