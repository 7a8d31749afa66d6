// Fuzz target `mesh`: the mesh reader (OBJ and OFF through read_text_mesh, PLY and STL through read_ply_stl).
// Every input is read as each of the four formats (so that tests/data's meshes seed it as they are).
#include <cstdint>

#include "fuzz_support.hpp"
#include "weave/diag/diagnostics.hpp"
#include "weave/geom/read_mesh_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  for (const char* name : {"fuzz.obj", "fuzz.off", "fuzz.ply", "fuzz.stl"}) {
    const std::string path = weave::fuzz::write_scratch(name, data, size);
    try {
      const auto file = weave::geom::read_mesh_file(path, 1.0, weave::diag::Location{"fuzz.weave", 1, 1});
      // Every face the reader returns refers to a vertex it returns.
      for (Eigen::Index f = 0; f < file.mesh.F.rows(); ++f)
        for (int c = 0; c < 3; ++c)
          if (file.mesh.F(f, c) < 0 || file.mesh.F(f, c) >= file.mesh.V.rows()) std::abort();
    } catch (const weave::diag::UserError&) {
    }
  }
  return 0;
}
