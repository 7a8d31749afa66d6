// Placeholder surface pipeline until the geometry passes land.
#include "weave/compiler/surface.hpp"

namespace weave::compiler {

SurfaceResult compile_surface(const SurfaceJob& job) {
  throw lang::UserError(lang::Diagnostic::at(lang::Severity::error, job.surface.where,
                                             "surface pieces are not supported yet; use `knitmap = \"FILE.knit\"`"));
}

}  // namespace weave::compiler
