// Stitch mesh PLY writer and stitch-size statistics (pass "stitches").
#include "weave/compiler/stitch_output.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <memory>
#include <string_view>

#include <fmt/format.h>

#include "weave/diag/atomic_file.hpp"
#include "weave/diag/diagnostics.hpp"

namespace weave::compiler {
namespace {

struct Summary {
  double sum = 0, lo = std::numeric_limits<double>::infinity(), hi = 0;
  int n = 0;
  void add(double v) {
    sum += v;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    ++n;
  }
  double mean() const { return n ? sum / n : 0.0; }
};

/// A row's colour: hue by the golden angle, alternate rows lighter, as in Liu et al.'s pictures.
std::array<int, 3> row_colour(int row) {
  const double h = std::fmod(row * 0.618033988749895, 1.0) * 6.0;
  const double v = row % 2 ? 0.95 : 0.7, s = 0.65;
  const int i = static_cast<int>(h);
  const double f = h - i, p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  double r = v, g = t, b = p;
  switch (i % 6) {
    case 1: r = q, g = v, b = p; break;
    case 2: r = p, g = v, b = t; break;
    case 3: r = p, g = q, b = v; break;
    case 4: r = t, g = p, b = v; break;
    case 5: r = v, g = p, b = q; break;
    default: break;
  }
  return {static_cast<int>(r * 255), static_cast<int>(g * 255), static_cast<int>(b * 255)};
}

using Face = KnittedMesh::Face;

/// A stitch's width across its column, the weft's length through it: between its two sides'
/// midpoints (quads), from its side's midpoint to its apex (turn triangles).
double stitch_width(const StitchFace& sf, const std::vector<Eigen::Vector3d>& V, const std::vector<int>& fv) {
  auto P = [&](int k) -> const Eigen::Vector3d& { return V[static_cast<std::size_t>(fv[static_cast<std::size_t>(k)])]; };
  if (sf.kind == FaceKind::quad) return 0.5 * ((P(0) + P(3)) - (P(1) + P(2))).norm();
  // tri_left: (A s, B apex, A s+1); tri_right: (A apex, B u, B u+1)
  const Eigen::Vector3d side = sf.kind == FaceKind::tri_left ? Eigen::Vector3d(0.5 * (P(0) + P(2))) : Eigen::Vector3d(0.5 * (P(1) + P(2)));
  return (side - (sf.kind == FaceKind::tri_left ? P(1) : P(0))).norm();
}

}  // namespace

StitchOutput stitch_output(const StitchMesh& mesh, const KnitMapBuild& build, double s_w, double s_h,
                           const std::vector<wcode::RowTurns>& row_turns, const std::string& ply_path) {
  std::vector<Eigen::Vector3d> V;
  V.reserve(static_cast<std::size_t>(mesh.offset.back()));
  for (const auto& w : mesh.warps) V.insert(V.end(), w.points.begin(), w.points.end());
  const auto& K = build.map;
  WEAVE_ASSERT(row_turns.empty() || static_cast<int>(row_turns.size()) == K.rows() + 1,
               "one turn span per weaving row");
  // The weft of knitting row i (weaving row i + 1) runs between the warps it turns at: a stitch
  // whose column lies outside them (a turn triangle, its apex warp held) binds none of it.
  auto weft_crosses = [&](int row, int col) {
    if (row_turns.empty()) return true;
    const wcode::RowTurns& t = row_turns[static_cast<std::size_t>(row)];
    return col >= t.first && col + 1 <= t.last;
  };

  Summary width, height;
  std::vector<double> row_weft(static_cast<std::size_t>(K.rows()), 0.0);
  double distortion = 0;  // sum over quads of ((w - s_w) / s_w)^2 + ((h - s_h) / s_h)^2
  int quads = 0, tris = 0;
  std::vector<Face> faces;
  faces.reserve(mesh.faces.size() + build.added.size());
  // Per column, the kept faces by map row, to place half-row stitches.
  std::vector<std::vector<std::pair<int, int>>> by_col(static_cast<std::size_t>(mesh.columns_count()));
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const int row = build.face_row[f];
    if (row == 0) continue;
    const StitchFace& sf = mesh.faces[f];
    std::vector<int> fv = mesh.face_vertices(static_cast<int>(f));
    by_col[static_cast<std::size_t>(sf.column)].push_back({row, static_cast<int>(f)});
    auto P = [&](int k) -> const Eigen::Vector3d& { return V[static_cast<std::size_t>(fv[static_cast<std::size_t>(k)])]; };
    const double w = stitch_width(sf, V, fv);
    if (weft_crosses(row, sf.column + 1)) row_weft[static_cast<std::size_t>(row) - 1] += w;
    width.add(w);
    if (sf.kind == FaceKind::quad) {
      ++quads;
      const double h = 0.5 * ((P(3) - P(0)).norm() + (P(2) - P(1)).norm());
      height.add(h);
      distortion += (w / s_w - 1) * (w / s_w - 1) + (h / s_h - 1) * (h / s_h - 1);
    } else {
      ++tris;
      const Eigen::Vector3d apex = sf.kind == FaceKind::tri_left ? P(1) : P(0);
      // At the piece's edge (the row ends against white), knit it as a quad: split the apex.
      const int col = sf.column + 1;
      const int beyond = sf.kind == FaceKind::tri_left ? col + 1 : col - 1;
      if (beyond < 1 || beyond > K.cols() || K.at(row, beyond) == wcode::Cell::white) {
        const Eigen::Vector3d h = sf.kind == FaceKind::tri_left ? Eigen::Vector3d(P(2) - P(0)) : Eigen::Vector3d(P(2) - P(1));
        const int lo = static_cast<int>(V.size());
        V.push_back(apex - 0.5 * h);
        V.push_back(apex + 0.5 * h);
        if (sf.kind == FaceKind::tri_left)
          fv = {fv[0], lo, lo + 1, fv[2]};
        else
          fv = {lo, fv[1], fv[2], lo + 1};
      }
    }
    faces.push_back({std::move(fv), row});
  }
  for (auto& c : by_col) std::sort(c.begin(), c.end());
  for (const AddedStitch& a : build.added) {
    const auto& col = by_col[static_cast<std::size_t>(a.col) - 1];
    if (col.empty()) continue;
    auto it = std::lower_bound(col.begin(), col.end(), std::pair<int, int>{a.row, -1});
    if (it == col.end() || (it != col.begin() && a.row - std::prev(it)->first < it->first - a.row)) it = std::prev(it);
    const std::vector<int> fv = mesh.face_vertices(it->second);
    // A half-row stitch is its column's nearest stitch moved by s_h: the weft crosses it as wide.
    if (weft_crosses(a.row, a.col))
      row_weft[static_cast<std::size_t>(a.row) - 1] += stitch_width(mesh.faces[static_cast<std::size_t>(it->second)], V, fv);
    const Eigen::Vector3d p0 = V[static_cast<std::size_t>(fv.front())];
    const Eigen::Vector3d p3 = V[static_cast<std::size_t>(fv.back())];
    const Eigen::Vector3d shift = (a.row > it->first ? 1.0 : -1.0) * (p3 - p0).normalized() * s_h;
    const int base = static_cast<int>(V.size());
    std::vector<int> nv;
    for (int v : fv) {
      V.push_back(V[static_cast<std::size_t>(v)] + shift);
      nv.push_back(base + static_cast<int>(nv.size()));
    }
    faces.push_back({std::move(nv), a.row});
  }

  std::map<std::string, double> st;
  st["stitch_width_mean_mm"] = width.mean();
  st["stitch_width_min_mm"] = width.n ? width.lo : 0.0;
  st["stitch_width_max_mm"] = width.hi;
  st["stitch_height_mean_mm"] = height.mean();
  st["stitch_height_min_mm"] = height.n ? height.lo : 0.0;
  st["stitch_height_max_mm"] = height.hi;
  st["stitch_width_rel_error"] = width.mean() / s_w - 1.0;
  st["stitch_height_rel_error"] = height.n ? height.mean() / s_h - 1.0 : 0.0;
  st["stitch_distortion"] = quads ? std::sqrt(distortion / (2.0 * quads)) : 0.0;
  st["stitch_quads"] = quads;
  st["stitch_triangles"] = tris;
  st["stitches_added"] = static_cast<double>(build.added.size());
  st["stitches_dropped"] = build.dropped_stitches;
  st["stitch_rows"] = K.rows();
  st["rule4_repairs"] = build.repaired_turns;

  if (!ply_path.empty()) {
    fmt::memory_buffer text;  // written through diag's atomic writer, like every output
    const auto out = std::back_inserter(text);
    fmt::format_to(out,
               "ply\nformat ascii 1.0\ncomment weave stitch mesh: one face per knitting-map stitch, coloured by row\n"
               "element vertex {}\nproperty float x\nproperty float y\nproperty float z\nelement face {}\n"
               "property list uchar int vertex_indices\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
               "end_header\n",
               V.size(), faces.size());
    for (const auto& p : V) fmt::format_to(out, "{:.4f} {:.4f} {:.4f}\n", p.x(), p.y(), p.z());
    for (const Face& f : faces) {
      const auto c = row_colour(f.row);
      fmt::format_to(out, "{}", f.v.size());
      for (int v : f.v) fmt::format_to(out, " {}", v);
      fmt::format_to(out, " {} {} {}\n", c[0], c[1], c[2]);
    }
    diag::write_file_atomic(ply_path, std::string_view(text.data(), text.size()));
  }
  std::vector<KnittedMesh::WarpPiece> warps;
  for (std::size_t w = 0; w < mesh.warps.size(); ++w) {
    KnittedMesh::WarpPiece piece{static_cast<int>(w) + 1, {mesh.offset[w]}};
    for (int s = 0; s < mesh.warps[w].segments(); ++s) {
      if (mesh.warps[w].gap[static_cast<std::size_t>(s)]) {
        if (piece.v.size() > 1) warps.push_back(piece);
        piece.v.clear();
      }
      piece.v.push_back(mesh.offset[w] + s + 1);
    }
    if (piece.v.size() > 1) warps.push_back(std::move(piece));
  }
  return {std::move(st), {std::move(V), std::move(faces), std::move(warps)}, std::move(row_weft)};
}

}  // namespace weave::compiler
