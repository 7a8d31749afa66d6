// Mesh file input: OBJ and OFF through our one-pass reader, PLY and STL through our own readers (no CGAL text on stderr).
#include "weave/geom/read_mesh_file.hpp"

#include <fmt/core.h>

#include "weave/lang/surfaces.hpp"
#include "read_ply_stl.hpp"
#include "read_text_mesh.hpp"

namespace weave::geom {
namespace {

using diag::Diagnostic;
using diag::Severity;
using diag::UserError;

}  // namespace

MeshFile read_mesh_file(const std::string& path, double mm_per_unit, const diag::Location& where) {
  if (const std::string why = lang::mesh_file_problem(path); !why.empty())
    throw UserError(Diagnostic::at(Severity::error, where, fmt::format("cannot read mesh `{}`: {}", path, why)));
  if (!(mm_per_unit > 0))
    throw UserError(Diagnostic::at(Severity::error, where, fmt::format("mesh scale must be positive (got {} mm per unit)", mm_per_unit)));
  std::string bytes;
  try {
    bytes = diag::read_input(path, diag::InputKind::mesh);
  } catch (const UserError& e) {
    diag::Diagnostics d = e.diagnostics();
    d.note(where, fmt::format("while reading the mesh `{}` named here", path));
    throw UserError(d);
  }
  const std::string ext = lang::mesh_extension(path);
  if (ext == "ply") return detail::read_ply(path, bytes, mm_per_unit, where);
  if (ext == "stl") return detail::read_stl(path, bytes, mm_per_unit, where);
  try {
    return detail::read_text_mesh(path, std::move(bytes), ext == "obj", mm_per_unit);
  } catch (const UserError& e) {
    // The error points into the mesh file; the note says which recipe line named it.
    diag::Diagnostics d = e.diagnostics();
    d.note(where, fmt::format("while reading the mesh `{}` named here", path));
    throw UserError(d);
  }
}

}  // namespace weave::geom
