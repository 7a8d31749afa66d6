// Meshing of the stdlib's parametric surfaces (rings for spheres, grids for the rest).
#include "weave/geom/parametric_surface.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <string_view>
#include <vector>

#include <fmt/core.h>

#include "weave/geom/remesh_surface.hpp"

namespace weave::geom {
namespace {

using diag::Diagnostic;
using diag::Severity;
using diag::UserError;
constexpr double pi = 3.14159265358979323846;

// A parameter, checked against its range in the surface catalogue (lang::surface_info).
double param(const SurfaceSpec& s, std::string_view name) {
  const lang::SurfaceInfo& info = lang::surface_info(s.kind);
  const lang::SurfaceParam* spec = nullptr;
  for (const auto& p : info.params)
    if (p.name == name) spec = &p;
  WEAVE_ASSERT(spec, fmt::format("{}: `{}` is not in the surface catalogue", info.name, name));
  auto it = s.params.find(std::string(name));
  if (it == s.params.end())
    throw UserError(Diagnostic::at(Severity::error, s.where, fmt::format("{} needs `{}`", info.name, name)));
  const double v = it->second, lo = spec->min, hi = spec->max;
  if (!(spec->min_open ? v > lo : v >= lo) || !(v <= hi) || !std::isfinite(v))
    throw UserError(Diagnostic::at(Severity::error, s.where,
        fmt::format("{}: `{}` = {} is out of range; it must be {} {} and <= {}", info.name, name, v,
                    spec->min_open ? ">" : ">=", lo, hi)));
  return v;
}

struct Builder {
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> f;
  int add(const Eigen::Vector3d& p) {
    v.push_back(p);
    return static_cast<int>(v.size()) - 1;
  }
  Mesh mesh() const {
    Mesh m;
    m.V.resize(static_cast<Eigen::Index>(v.size()), 3);
    for (std::size_t i = 0; i < v.size(); ++i) m.V.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
    m.F.resize(static_cast<Eigen::Index>(f.size()), 3);
    for (std::size_t i = 0; i < f.size(); ++i) m.F.row(static_cast<Eigen::Index>(i)) = f[i].transpose();
    return m;
  }
};

// Spherical cap of polar half-angle alpha: a pole vertex, then rings of constant polar angle
// about 0.87 h apart, each with about 2 pi r / h vertices, zipped together by azimuth.
Mesh sphere_cap(double R, double alpha, double h) {
  Builder b;
  const int rings = std::max(2, static_cast<int>(std::ceil(R * alpha / (0.866 * h))));
  std::vector<std::vector<int>> ring(static_cast<std::size_t>(rings) + 1);
  std::vector<double> phase(static_cast<std::size_t>(rings) + 1, 0.0);
  ring[0].push_back(b.add(Eigen::Vector3d(0, 0, R)));
  for (int i = 1; i <= rings; ++i) {
    double th = alpha * i / rings;
    int n = std::max(6, static_cast<int>(std::lround(2 * pi * R * std::sin(th) / h)));
    phase[static_cast<std::size_t>(i)] = (i % 2) * pi / n;
    for (int j = 0; j < n; ++j) {
      double ph = phase[static_cast<std::size_t>(i)] + 2 * pi * j / n;
      ring[static_cast<std::size_t>(i)].push_back(
          b.add(R * Eigen::Vector3d(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th))));
    }
  }
  for (int i = 1; i <= rings; ++i) {
    const auto& in = ring[static_cast<std::size_t>(i - 1)];
    const auto& out = ring[static_cast<std::size_t>(i)];
    const int ni = static_cast<int>(in.size()), no = static_cast<int>(out.size());
    const double pi0 = phase[static_cast<std::size_t>(i - 1)], po0 = phase[static_cast<std::size_t>(i)];
    auto ai = [&](int j) { return pi0 + 2 * pi * j / ni; };
    auto ao = [&](int k) { return po0 + 2 * pi * k / no; };
    int j = 0, k = 0;
    while (j < ni || k < no) {
      bool adv_in = k == no || (j < ni && ai(j + 1) < ao(k + 1));
      if (adv_in) {
        b.f.emplace_back(in[static_cast<std::size_t>(j % ni)], out[static_cast<std::size_t>(k % no)], in[static_cast<std::size_t>((j + 1) % ni)]);
        ++j;
      } else {
        b.f.emplace_back(in[static_cast<std::size_t>(j % ni)], out[static_cast<std::size_t>(k % no)], out[static_cast<std::size_t>((k + 1) % no)]);
        ++k;
      }
    }
  }
  // The pole ring has one vertex: its "advance inner" triangles are degenerate; drop them.
  std::vector<Eigen::Vector3i> keep;
  for (auto& t : b.f)
    if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2]) keep.push_back(t);
  b.f = keep;
  return b.mesh();
}

// Regular grid over [0,1]^2 mapped by `pos`, nu x nv cells, diagonals alternating per cell so
// that no direction is favoured. (u, v) -> pos must be orientation preserving for +normal.
Mesh grid(int nu, int nv, const std::function<Eigen::Vector3d(double, double)>& pos) {
  Builder b;
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i) b.add(pos(static_cast<double>(i) / nu, static_cast<double>(j) / nv));
  auto id = [&](int i, int j) { return j * (nu + 1) + i; };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      int a = id(i, j), c = id(i + 1, j), d = id(i + 1, j + 1), e = id(i, j + 1);
      if ((i + j) % 2 == 0) {
        b.f.emplace_back(a, c, d);
        b.f.emplace_back(a, d, e);
      } else {
        b.f.emplace_back(a, c, e);
        b.f.emplace_back(c, d, e);
      }
    }
  return b.mesh();
}

int cells(double len, double h) { return std::max(2, static_cast<int>(std::ceil(len / h))); }

// Height field over the plate: fine grid, isotropic remeshing to h, vertices put back on z = f(x, y).
Mesh height_field(double w, double hgt, double h, const std::function<double(double, double)>& z) {
  const double fine = h / 2;
  Mesh m = grid(cells(w, fine), cells(hgt, fine), [&](double u, double v) {
    double x = (u - 0.5) * w, y = (v - 0.5) * hgt;
    return Eigen::Vector3d(x, y, z(x, y));
  });
  m = remesh_surface(m, h, 5);
  for (int i = 0; i < m.vertices(); ++i) m.V(i, 2) = z(m.V(i, 0), m.V(i, 1));
  return m;
}

}  // namespace

double stdlib_edge_mm(const SurfaceSpec& s, double stitch_width_mm, double stitch_height_mm) {
  const double fine = std::min(stitch_width_mm, stitch_height_mm);
  double radius = 0;  // the smallest radius of curvature; 0: varies over the surface
  switch (s.kind) {
    case SurfaceKind::hemisphere:
    case SurfaceKind::cap:
    case SurfaceKind::cylinder: radius = param(s, "radius"); break;
    case SurfaceKind::plate: radius = std::numeric_limits<double>::infinity(); break;
    case SurfaceKind::saddle:
    case SurfaceKind::triple_peak:
    case SurfaceKind::mesh_file: break;
  }
  // A chord of length e on a circle of radius R lies e^2 / (8 R) inside it.
  const double chord = radius > 0 ? std::sqrt(8 * radius * kStdlibSagittaMm) : 0;
  return std::min(stitch_width_mm, std::max(fine, chord));
}

bool combinatorics_by_construction(SurfaceKind kind) {
  switch (kind) {
    case SurfaceKind::hemisphere:
    case SurfaceKind::cap:
    case SurfaceKind::cylinder:
    case SurfaceKind::plate: return true;
    case SurfaceKind::saddle:
    case SurfaceKind::triple_peak:
    case SurfaceKind::mesh_file: return false;
  }
  return false;
}

Mesh parametric_surface(const SurfaceSpec& s, double h) {
  WEAVE_ASSERT(h > 0, "edge length must be positive");
  switch (s.kind) {
    case SurfaceKind::hemisphere: {
      double R = param(s, "radius");
      return sphere_cap(R, pi / 2, h);
    }
    case SurfaceKind::cap: {
      double R = param(s, "radius");
      double a = param(s, "angle");
      if (a >= 180)
        throw UserError(Diagnostic::at(Severity::error, s.where, "cap: `angle` = 180 is a closed sphere; use an angle below 180 degrees"));
      return sphere_cap(R, a * pi / 180, h);
    }
    case SurfaceKind::cylinder: {
      double R = param(s, "radius");
      double a = param(s, "angle");
      double L = param(s, "length");
      if (a >= 360)
        throw UserError(Diagnostic::at(Severity::error, s.where, "cylinder: `angle` = 360 is a closed tube; use an angle below 360 degrees"));
      double ar = a * pi / 180;
      return grid(cells(R * ar, h), cells(L, h), [&](double u, double v) {
        double t = (u - 0.5) * ar;
        return Eigen::Vector3d(R * std::sin(t), (v - 0.5) * L, R * std::cos(t));
      });
    }
    case SurfaceKind::plate: {
      double w = param(s, "width"), hh = param(s, "height");
      return grid(cells(w, h), cells(hh, h), [&](double u, double v) { return Eigen::Vector3d((u - 0.5) * w, (v - 0.5) * hh, 0); });
    }
    case SurfaceKind::saddle: {
      double w = param(s, "width"), hh = param(s, "height");
      double d = param(s, "depth");
      return height_field(w, hh, h, [=](double x, double y) { return d * ((2 * x / w) * (2 * x / w) - (2 * y / hh) * (2 * y / hh)); });
    }
    case SurfaceKind::triple_peak: {
      double w = param(s, "width"), hh = param(s, "height");
      double p = param(s, "peak");
      double sg = std::min(w, hh) / 6;
      return height_field(w, hh, h, [=](double x, double y) {
        auto g = [&](double cx, double cy) { return std::exp(-((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (2 * sg * sg)); };
        return p * (g(-w / 4, -hh / 4) + g(w / 4, -hh / 4) + g(0, hh / 4));
      });
    }
    case SurfaceKind::mesh_file: break;
  }
  WEAVE_ASSERT(false, "parametric_surface called for a mesh file");
  return {};
}

}  // namespace weave::geom
