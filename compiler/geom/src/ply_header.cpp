// A check of a PLY file's header before CGAL's reader sees it.
#include "ply_header.hpp"

#include <fstream>
#include <sstream>

#include <fmt/core.h>

#include "weave/diag/diagnostics.hpp"

namespace weave::geom::detail {

void check_ply_header(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  bool element = false;
  // Lines are split as CGAL splits them (getline on '\n', words by operator>>).
  for (int n = 1; std::getline(in, line); ++n) {
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (n == 1 && keyword != "ply") return;  // not a PLY file: the reader says so
    if (n <= 2) continue;                     // `format ...`: checked by the reader
    if (keyword == "end_header") return;
    if (keyword == "element") element = true;
    if (keyword == "property" && !element)
      throw diag::UserError(diag::Diagnostic::at(diag::Severity::error, diag::Location{path, n, 0},
          "PLY header has a `property` line before any `element` line; declare the element first "
          "(`element vertex N`)"));
  }
  throw diag::UserError(diag::Diagnostic::at(diag::Severity::error, diag::Location{path, 0, 0},
      "PLY header has no `end_header` line; the file is cut short or not a PLY mesh"));
}

}  // namespace weave::geom::detail
