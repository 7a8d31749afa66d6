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
  // The diagnostics of the file (its reading or a line of it) get a note at the recipe's line.
  auto noted = [&](const UserError& e) {
    diag::Diagnostics d = e.diagnostics();
    d.note(where, fmt::format("while reading the mesh `{}` named here", path));
    return UserError(d);
  };
  const std::string ext = lang::mesh_extension(path);
  if (ext != "ply" && ext != "stl") {
    try {
      return detail::read_text_mesh(path, ext == "obj", mm_per_unit);
    } catch (const UserError& e) {
      throw noted(e);
    }
  }
  std::string bytes;
  try {
    bytes = diag::read_input(path, diag::InputKind::mesh);
  } catch (const UserError& e) {
    throw noted(e);
  }
  if (ext == "ply") return detail::read_ply(path, bytes, mm_per_unit, where);
  return detail::read_stl(path, bytes, mm_per_unit, where);
}

}  // namespace weave::geom
