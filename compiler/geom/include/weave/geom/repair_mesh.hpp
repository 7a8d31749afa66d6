// Pass "mesh repair": what CAD and slicer tools do on import (drop unused vertices, weld coincident ones, drop zero-area faces).
#pragma once

#include <string>

#include "weave/geom/read_mesh_file.hpp"

namespace weave::geom {

/// What repair_mesh changed, for its one note.
struct MeshRepairs {
  int unused_vertices = 0;      ///< vertices no face uses (left behind when faces are deleted)
  int welded_vertices = 0;      ///< vertices merged into another within weld_tolerance_mm
  int zero_area_faces = 0;      ///< faces dropped: a repeated vertex (after welding) or no area
  double weld_tolerance_mm = 0;
  bool any() const { return unused_vertices + welded_vertices + zero_area_faces > 0; }
  /// "dropped 1 unused vertex, welded 4 coincident vertices (within 0.0001 mm), dropped 2 zero-area faces".
  std::string describe() const;
};

struct RepairedMesh {
  MeshFile file;  ///< the mesh without what was dropped; face_line follows the faces kept
  MeshRepairs repairs;
};

/// Repairs `file` as a CAD tool does on import, in this order: vertices within
/// weld_tolerance_mm = 1e-6 x the bounding-box diagonal of the vertices faces use (at least
/// 1e-9 mm) are welded into the first of them (a grid of that cell size: O(V) expected);
/// faces with a repeated vertex or an area of at most 1e-10 x their longest edge squared (the
/// same test check_surface applies) are dropped; vertices no kept face uses are dropped and
/// the rest renumbered in file order. Nothing else is changed: duplicate faces, non-manifold
/// edges and orientation are check_surface's to report. Vertex positions are untouched.
RepairedMesh repair_mesh(MeshFile file);

}  // namespace weave::geom
