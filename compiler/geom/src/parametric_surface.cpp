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
// about 0.87 h apart, each with about 2 pi r / h vertices, zipped together by azimuth. Written
// straight into the mesh: the ring sizes give the vertex and face counts before any is made.
Mesh sphere_cap(double R, double alpha, double h) {
  const int rings = std::max(2, static_cast<int>(std::ceil(R * alpha / (0.866 * h))));
  std::vector<int> size(static_cast<std::size_t>(rings) + 1, 1), first(static_cast<std::size_t>(rings) + 2, 0);
  for (int i = 1; i <= rings; ++i)
    size[static_cast<std::size_t>(i)] = std::max(6, static_cast<int>(std::lround(2 * pi * R * std::sin(alpha * i / rings) / h)));
  for (int i = 0; i <= rings; ++i) first[static_cast<std::size_t>(i) + 1] = first[static_cast<std::size_t>(i)] + size[static_cast<std::size_t>(i)];
  auto phase = [&](int i) { return i == 0 ? 0.0 : (i % 2) * pi / size[static_cast<std::size_t>(i)]; };
  Mesh m;
  m.V.resize(first.back(), 3);
  m.V.row(0) << 0, 0, R;
  for (int i = 1; i <= rings; ++i) {
    const double th = alpha * i / rings, p0 = phase(i);
    const int n = size[static_cast<std::size_t>(i)];
    for (int j = 0; j < n; ++j) {
      const double ph = p0 + 2 * pi * j / n;
      const int id = first[static_cast<std::size_t>(i)] + j;
      m.V(id, 0) = R * (std::sin(th) * std::cos(ph));
      m.V(id, 1) = R * (std::sin(th) * std::sin(ph));
      m.V(id, 2) = R * std::cos(th);
    }
  }
  // Each zip of rings i - 1 and i makes one face per vertex of either; the pole ring's one
  // "advance inner" face repeats the pole and is not made.
  m.F.resize(first.back() + first[static_cast<std::size_t>(rings)] - 2, 3);
  int nf = 0;
  for (int i = 1; i <= rings; ++i) {
    const int ni = size[static_cast<std::size_t>(i) - 1], no = size[static_cast<std::size_t>(i)];
    const int in0 = first[static_cast<std::size_t>(i) - 1], out0 = first[static_cast<std::size_t>(i)];
    const double pi0 = phase(i - 1), po0 = phase(i);
    auto ai = [&](int j) { return pi0 + 2 * pi * j / ni; };
    auto ao = [&](int k) { return po0 + 2 * pi * k / no; };
    int j = 0, k = 0;
    while (j < ni || k < no) {
      const bool adv_in = k == no || (j < ni && ai(j + 1) < ao(k + 1));
      const int a = in0 + j % ni, b = out0 + k % no;
      const int c = adv_in ? in0 + (j + 1) % ni : out0 + (k + 1) % no;
      if (a != c) m.F.row(nf++) << a, b, c;
      (adv_in ? j : k) += 1;
    }
  }
  WEAVE_ASSERT(nf == m.F.rows(), fmt::format("sphere_cap made {} faces, counted {}", nf, m.F.rows()));
  return m;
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
