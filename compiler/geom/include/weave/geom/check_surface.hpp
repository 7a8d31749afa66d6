// Pass "surface checks": is the mesh an oriented 2-manifold disk that the weaving can use?
#pragma once

#include "weave/geom/mesh.hpp"
#include "weave/geom/read_mesh_file.hpp"
#include "weave/diag/diagnostics.hpp"

namespace weave::geom {

/// What the checks measured (all counts over faces and the vertices they use).
struct SurfaceStats {
  int vertices = 0, edges = 0, faces = 0;
  int euler = 0;            ///< V - E + F, computed here (1 for a disk)
  int boundary_loops = 0;
  int components = 0;
  int genus = 0;            ///< (2 - euler - boundary_loops) / 2
};

/// Which of check_surface's scans run.
///  - all: every scan below (mesh files, remeshed and cut surfaces);
///  - by_construction: only the degenerate-face scan, the one that depends on the vertex positions,
///    for a mesh whose faces are manifold, consistently oriented, one piece and a disk by how they
///    were indexed (parametric_surface's rings and grids: combinatorics_by_construction); the other
///    scans are skipped and the stats they give are the construction's (one component, one
///    boundary loop); V - E + F = 1 is still asserted (an internal error if the construction broke);
///  - after_repair: every scan but the degenerate-face one, for a mesh as repair_mesh returned it
///    (it dropped every face that scan finds, by the same test on the same positions).
enum class Scans { all, by_construction, after_repair };

/// Checks, in this order, and throws diag::UserError (at `where`, the recipe's `surface =`,
/// with counts and a hint; plus a note at FILE:LINE of the first offending face when `file`
/// knows it) when any fails:
///  - no degenerate faces (repeated vertex or zero area) and no duplicate faces;
///  - manifold: every edge has 1 or 2 faces, every vertex a single fan of faces;
///  - consistently oriented: every interior edge is used once in each direction;
///  - one connected component;
///  - a disk: exactly one boundary loop and V - E + F = 1 (an annulus such as a skull cap is
///    refused with the suggestion to cut a dart from the inner to the outer boundary).
/// Complexity O(F log F).
/// With require_disk = false the last check is skipped (explicit darts may still open it up).
/// With scans = by_construction only the first check's degenerate faces are looked for (see Scans).
SurfaceStats check_surface(const Mesh& m, const diag::Location& where, const MeshFile* file = nullptr,
                           bool require_disk = true, Scans scans = Scans::all);

}  // namespace weave::geom
