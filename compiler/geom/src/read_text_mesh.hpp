// The text mesh formats (OBJ, OFF) read in one pass without CGAL, with FILE:LINE errors.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "weave/geom/read_mesh_file.hpp"

namespace weave::geom::detail {

/// A polygon soup as a reader collects it, before scaling (shared by every mesh reader).
struct Soup {
  std::vector<double> xyz;       ///< 3 per vertex, file units
  std::vector<int> vertex_line;  ///< per vertex: its 1-based line, 0 when binary
  std::vector<int> tri;          ///< 3 per triangle, 0-based
  std::vector<int> tri_line;     ///< per triangle: its record's 1-based line, 0 when binary
};

/// The soup scaled by mm_per_unit into a MeshFile; a coordinate that is not finite once scaled
/// is a UserError at FILE:LINE of its vertex (FILE alone for a binary one).
MeshFile to_mesh_file(const std::string& path, const Soup& soup, double mm_per_unit);
/// The same for the soups of consecutive parts of one file (vertex numbers and lines already the
/// file's), joined in order.
MeshFile to_mesh_file(const std::string& path, std::span<const Soup> parts, double mm_per_unit);

/// Reads a Wavefront OBJ (`v X Y Z` and `f I J K ...` lines; other records ignored) or an OFF file
/// in one pass over the file's bytes (an OBJ of 4 MB or more in two halves on two cores, each read
/// from the file 64 KiB at a time), numbers
/// as std::from_chars reads them. V is scaled by mm_per_unit,
/// polygons are fan-triangulated, face_line holds each triangle's 1-based line. A malformed record
/// (bad or non-finite number, index out of range, face with fewer than 3 vertices, no vertex or no
/// face) throws lang::UserError at FILE:LINE with the offending line shown; the slow path that
/// words the message runs only then. `obj` selects the format. Complexity O(file size).
MeshFile read_text_mesh(const std::string& path, bool obj, double mm_per_unit);
/// The same for the file's bytes already read (`text`).
MeshFile read_text_mesh(const std::string& path, std::string text, bool obj, double mm_per_unit);

}  // namespace weave::geom::detail
