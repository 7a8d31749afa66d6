// Mesh file input: OBJ and OFF through our one-pass reader, PLY and STL through CGAL's plain readers.
#include "weave/geom/read_mesh_file.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/PLY.h>
#include <CGAL/IO/STL.h>
#include <fmt/core.h>

#include "ply_header.hpp"
#include "read_text_mesh.hpp"

namespace weave::geom {
namespace {

using Point = CGAL::Epick::Point_3;
using diag::Diagnostic;
using diag::Severity;
using diag::UserError;

std::string lower_ext(const std::string& path) {
  auto dot = path.find_last_of('.');
  if (dot == std::string::npos) return "";
  std::string e = path.substr(dot + 1);
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

}  // namespace

MeshFile read_mesh_file(const std::string& path, double mm_per_unit, const diag::Location& where) {
  const std::string ext = lower_ext(path);
  if (ext != "obj" && ext != "off" && ext != "ply" && ext != "stl")
    throw UserError(Diagnostic::at(Severity::error, where,
        fmt::format("cannot read `{}`: unknown mesh format `.{}`; use .obj, .off, .ply or .stl", path, ext)));
  if (!(mm_per_unit > 0))
    throw UserError(Diagnostic::at(Severity::error, where, fmt::format("mesh scale must be positive (got {} mm per unit)", mm_per_unit)));
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw UserError(Diagnostic::at(Severity::error, where, fmt::format("cannot open mesh file `{}`", path)));
  }
  if (ext == "obj" || ext == "off") return detail::read_text_mesh(path, ext == "obj", mm_per_unit);
  std::vector<Point> pts;
  std::vector<std::vector<std::size_t>> polys;
  bool ok = false;
  if (ext == "ply") detail::check_ply_header(path);
  if (ext == "ply") ok = CGAL::IO::read_PLY(path, pts, polys);
  else ok = CGAL::IO::read_STL(path, pts, polys);
  if (!ok || pts.empty() || polys.empty())
    throw UserError(Diagnostic::at(Severity::error, diag::Location{path, 0, 0},
        fmt::format("not a readable {} mesh ({} vertices, {} faces read); check that the file is a complete triangle mesh",
                    ext, pts.size(), polys.size())));

  for (std::size_t i = 0; i < pts.size(); ++i)  // binary records have no line to point at
    if (!std::isfinite(pts[i].x()) || !std::isfinite(pts[i].y()) || !std::isfinite(pts[i].z()) ||
        !std::isfinite(pts[i].x() * mm_per_unit) || !std::isfinite(pts[i].y() * mm_per_unit) || !std::isfinite(pts[i].z() * mm_per_unit))
      throw UserError(Diagnostic::at(Severity::error, diag::Location{path, 0, 0},
          fmt::format("vertex {} has a coordinate that is not a finite number ([{}, {}, {}] x {} mm per unit); fix or "
                      "delete this vertex", i + 1, pts[i].x(), pts[i].y(), pts[i].z(), mm_per_unit)));
  MeshFile out;
  out.path = path;
  out.mesh.V.resize(static_cast<Eigen::Index>(pts.size()), 3);
  for (std::size_t i = 0; i < pts.size(); ++i)
    for (int c = 0; c < 3; ++c) out.mesh.V(static_cast<Eigen::Index>(i), c) = pts[i][c] * mm_per_unit;
  std::vector<std::array<int, 4>> tris;  // a, b, c, line
  for (std::size_t p = 0; p < polys.size(); ++p) {
    const auto& poly = polys[p];
    const int line = 0;
    for (auto i : poly)
      if (i >= pts.size())
        throw UserError(Diagnostic::at(Severity::error, diag::Location{path, line, 0},
            fmt::format("face {} refers to vertex {} but the file has {} vertices", p + 1, i, pts.size())));
    if (poly.size() < 3)
      throw UserError(Diagnostic::at(Severity::error, diag::Location{path, line, 0},
          fmt::format("face {} has {} vertices; a face needs at least 3", p + 1, poly.size())));
    for (std::size_t k = 1; k + 1 < poly.size(); ++k)
      tris.push_back({static_cast<int>(poly[0]), static_cast<int>(poly[k]), static_cast<int>(poly[k + 1]), line});
  }
  out.mesh.F.resize(static_cast<Eigen::Index>(tris.size()), 3);
  out.face_line.resize(tris.size());
  for (std::size_t t = 0; t < tris.size(); ++t) {
    for (int c = 0; c < 3; ++c) out.mesh.F(static_cast<Eigen::Index>(t), c) = tris[t][static_cast<std::size_t>(c)];
    out.face_line[t] = tris[t][3];
  }
  return out;
}

}  // namespace weave::geom
