// Pass "surface input" for mesh files: OBJ, OFF, PLY or STL read as-is (no silent repair), scaled to mm.
#pragma once

#include <string>
#include <vector>

#include "weave/geom/mesh.hpp"
#include "weave/diag/diagnostics.hpp"

namespace weave::geom {

/// A mesh as read from a file, with where each face came from for diagnostics.
struct MeshFile {
  Mesh mesh;                    ///< V in mm (file units x mm_per_unit); polygons fan-triangulated
  std::string path;             ///< the file as given
  std::vector<int> face_line;   ///< #F: 1-based line of the face's record (OBJ, OFF); 0 when unknown
};

/// Reads `path` as a polygon soup, the format chosen by extension (.obj .off .ply .stl, any case),
/// all through weave's own readers (no CGAL, nothing printed): OBJ and OFF in one pass over the
/// bytes (an OBJ of 4 MB or more in two halves on two cores, read 64 KiB at a time, never whole;
/// numbers as std::from_chars reads them;
/// a malformed record is reported at FILE:LINE, with a note at `where`),
/// PLY (ascii, binary little or big endian) and STL (ascii, binary; identical corners merged)
/// with errors at `where` naming the file, the problem and, for ascii records, the line. Nothing
/// is merged (beyond STL's corners), oriented or dropped here: checking is `check_surface`'s job.
/// Throws diag::UserError: a missing file, a folder, a device, an empty file, no or an unknown
/// extension (lang::mesh_file_problem, at `where`), a parse error. Complexity O(file size).
MeshFile read_mesh_file(const std::string& path, double mm_per_unit, const diag::Location& where);

}  // namespace weave::geom
