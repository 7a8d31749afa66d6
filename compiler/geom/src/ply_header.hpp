// A check of a PLY file's header before CGAL's reader sees it (which trusts the header's structure).
#pragma once
#include <string>

namespace weave::geom::detail {

/// Throws diag::UserError at FILE:LINE when the header of the PLY file `path` has a shape
/// CGAL's PLY reader does not survive: a `property` line before any `element` line (found by
/// fuzzing: CGAL appends it to a missing element), or no `end_header` line. A file that does
/// not start with `ply` is left to the reader (which refuses it). Reads the header only.
void check_ply_header(const std::string& path);

}  // namespace weave::geom::detail
