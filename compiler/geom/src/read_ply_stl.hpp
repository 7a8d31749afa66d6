// PLY (ascii, binary little and big endian) and STL (ascii and binary) input without CGAL, with located errors.
#pragma once

#include <string>

#include "weave/geom/read_mesh_file.hpp"

namespace weave::geom::detail {

/// Reads a PLY file's `bytes`: the `vertex` element's x, y, z properties (any numeric type) and
/// the `face` element's `vertex_indices` (or `vertex_index`) list; other elements and
/// properties are skipped. V is scaled by mm_per_unit, polygons are fan-triangulated,
/// face_line holds the 1-based line of each face record in an ascii file (0 in a binary one).
/// Throws diag::UserError at `where` (the recipe's mesh) naming `path` and the problem (bad
/// header, unknown type, a count the file cannot hold, a short file, a bad number, a face
/// index out of range, a face with fewer than 3 vertices, no vertex or no face); an ascii
/// record's error also names its line. Complexity O(file size).
MeshFile read_ply(const std::string& path, const std::string& bytes, double mm_per_unit, const diag::Location& where);

/// Reads an STL file's `bytes`: binary (80-byte header, triangle count, 50 bytes per triangle;
/// recognised by its exact size) or ascii (`solid ... facet ... outer loop vertex X Y Z ...`).
/// Bit-identical corners are merged into one vertex (STL stores every triangle's corners), so
/// a closed or connected surface stays connected. Errors as read_ply. Complexity O(file size)
/// expected (hashing).
MeshFile read_stl(const std::string& path, const std::string& bytes, double mm_per_unit, const diag::Location& where);

}  // namespace weave::geom::detail
