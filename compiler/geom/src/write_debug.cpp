// Debug writers: coloured field PLY and isocurve OBJ.
#include "weave/geom/write_debug.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <string_view>

#include <fmt/format.h>

#include "weave/diag/atomic_file.hpp"

namespace weave::geom {
namespace {

// Through diag's atomic writer like every output (a device written in place, a link followed).
void write_out(const std::string& path, const fmt::memory_buffer& text) {
  diag::write_file_atomic(path, std::string_view(text.data(), text.size()));
}

}  // namespace

void write_field_ply(const std::string& path, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Eigen::VectorXd& D) {
  fmt::memory_buffer text;
  const auto f = std::back_inserter(text);
  fmt::format_to(f, "ply\nformat ascii 1.0\ncomment weave geodesic distance field, mm\nelement vertex {}\n", V.rows());
  fmt::format_to(f, "property float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\n"
                "property uchar blue\nproperty float quality\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n",
             F.rows());
  const double lo = std::min(0.0, D.minCoeff()), hi = std::max(0.0, D.maxCoeff());
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    double d = D[i];
    double s = d >= 0 ? (hi > 0 ? d / hi : 0) : (lo < 0 ? d / lo : 0);  // 0..1 away from zero
    int fade = static_cast<int>(std::lround(255 * (1 - s)));
    int r = d >= 0 ? 255 : fade, g = fade, b = d >= 0 ? fade : 255;
    fmt::format_to(f, "{} {} {} {} {} {} {}\n", V(i, 0), V(i, 1), V(i, 2), r, g, b, d);
  }
  for (Eigen::Index i = 0; i < F.rows(); ++i) fmt::format_to(f, "3 {} {} {}\n", F(i, 0), F(i, 1), F(i, 2));
  write_out(path, text);
}

void write_isocurves_obj(const std::string& path, const std::vector<Isocurve>& curves) {
  fmt::memory_buffer text;
  const auto f = std::back_inserter(text);
  fmt::format_to(f, "# weave warp isocurves (mm), one polyline per warp, left to right\n");
  long base = 1;
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const auto& cv = curves[c];
    fmt::format_to(f, "o warp_{}_k{}\n# distance {} mm, length {} mm\n", c + 1, cv.k, cv.distance_mm, cv.length_mm);
    for (const auto& p : cv.points) fmt::format_to(f, "v {} {} {}\n", p.x(), p.y(), p.z());
    fmt::format_to(f, "l");
    for (std::size_t i = 0; i < cv.points.size(); ++i) fmt::format_to(f, " {}", base + static_cast<long>(i));
    fmt::format_to(f, "\n");
    base += static_cast<long>(cv.points.size());
  }
  write_out(path, text);
}

}  // namespace weave::geom
