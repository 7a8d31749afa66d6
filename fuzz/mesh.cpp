// Fuzz target `mesh`: the mesh readers (OBJ and OFF through read_text_mesh, PLY and STL through read_ply_stl).
// Every input is read as each of the four formats (so that tests/data's meshes seed it as they are):
// from memory through the four readers, and once per input from a scratch file through
// read_mesh_file (the extension picked by the input's size), so that the file route stays fuzzed
// without writing and reading a file four times per input.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fuzz_support.hpp"
#include "read_ply_stl.hpp"
#include "read_text_mesh.hpp"
#include "weave/diag/diagnostics.hpp"
#include "weave/geom/read_mesh_file.hpp"

namespace {

// Every face the reader returns refers to a vertex it returns.
void check(const weave::geom::MeshFile& file) {
  for (Eigen::Index f = 0; f < file.mesh.F.rows(); ++f)
    for (int c = 0; c < 3; ++c)
      if (file.mesh.F(f, c) < 0 || file.mesh.F(f, c) >= file.mesh.V.rows()) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace detail = weave::geom::detail;
  const weave::diag::Location where{"fuzz.weave", 1, 1};
  const std::string bytes = weave::fuzz::text_of(data, size);
  for (int format = 0; format < 4; ++format) {
    try {
      if (format == 0) check(detail::read_text_mesh("fuzz.obj", bytes, true, 1.0));
      if (format == 1) check(detail::read_text_mesh("fuzz.off", bytes, false, 1.0));
      if (format == 2) check(detail::read_ply("fuzz.ply", bytes, 1.0, where));
      if (format == 3) check(detail::read_stl("fuzz.stl", bytes, 1.0, where));
    } catch (const weave::diag::UserError&) {
    }
  }
  static const char* const names[] = {"fuzz.obj", "fuzz.off", "fuzz.ply", "fuzz.stl"};
  try {
    check(weave::geom::read_mesh_file(weave::fuzz::write_scratch(names[size % 4], data, size), 1.0, where));
  } catch (const weave::diag::UserError&) {
  }
  return 0;
}
