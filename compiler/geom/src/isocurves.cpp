// Marching triangles: ordered, oriented polylines of the distance field's level sets.
#include "weave/geom/isocurves.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <iterator>
#include <optional>
#include <span>

#include <Eigen/Geometry>
#include <fmt/core.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "topology.hpp"

namespace weave::geom {
namespace {

using diag::Diagnostic;
using diag::Severity;

struct Piece {
  std::vector<Eigen::Vector3d> pts;
  bool closed = false;
  double length = 0;
};

std::string at(const Eigen::Vector3d& p) { return fmt::format("[{:.1f}, {:.1f}, {:.1f}]", p.x(), p.y(), p.z()); }

}  // namespace

std::vector<Isocurve> isocurves(const Mesh& m, const Eigen::VectorXd& D, double spacing, const diag::Location& where,
                                std::vector<diag::Diagnostic>* notes, bool allow_fold_back) {
  WEAVE_ASSERT(spacing > 0, "isocurve spacing must be positive");
  WEAVE_ASSERT(D.size() == m.vertices(), "one distance per vertex");
  const auto shared = detail::shared_topology(m);
  const detail::Topology& t = *shared;
  const int nf = m.faces();
  // Levels within 0.01 spacing of the field's extreme values are not woven: the boundary lies on
  // them (a 60 mm plate's edges at d = +-30 mm) or they only graze it, and the field's round-off
  // there (measured 0.004 mm at a remeshed plate's corners) would cut them into fragments. The
  // source level d = 0 is kept when it is an extreme (a source on the boundary: the level runs along it).
  const double edge_tol = 0.01 * spacing;
  int kmin = static_cast<int>(std::ceil((D.minCoeff() + edge_tol) / spacing));
  int kmax = static_cast<int>(std::floor((D.maxCoeff() - edge_tol) / spacing));
  if (std::abs(D.minCoeff()) <= edge_tol) kmin = std::min(kmin, 0);
  if (std::abs(D.maxCoeff()) <= edge_tol) kmax = std::max(kmax, 0);
  std::vector<Isocurve> out;
  if (kmax < kmin) return out;
  // Faces bucketed by the levels their value range spans: O(F + crossings) for all levels.
  const double dmin_all = D.minCoeff();
  // Listed over fixed chunks of faces on both cores and joined in chunk order: the same pairs in
  // the same order as one loop over the faces (each level's faces in increasing order).
  const int chunks = std::clamp(nf / 32768, 1, 32);
  std::vector<std::vector<std::pair<int, int>>> part(static_cast<std::size_t>(chunks));
  tbb::parallel_for(0, chunks, [&](int ch) {
    auto& out_part = part[static_cast<std::size_t>(ch)];
    const int f0 = static_cast<int>(static_cast<long>(nf) * ch / chunks), f1 = static_cast<int>(static_cast<long>(nf) * (ch + 1) / chunks);
    for (int f = f0; f < f1; ++f) {
      double lo = std::min({D[m.F(f, 0)], D[m.F(f, 1)], D[m.F(f, 2)]}), hi = std::max({D[m.F(f, 0)], D[m.F(f, 1)], D[m.F(f, 2)]});
      int k0 = std::max(kmin, static_cast<int>(std::floor(lo / spacing)) - 1), k1 = std::min(kmax, static_cast<int>(std::ceil(hi / spacing)) + 1);
      for (int k = k0; k <= k1; ++k)
        if (lo <= k * spacing && k * spacing <= hi) out_part.emplace_back(k - kmin, f);
    }
  });
  std::size_t listed = 0;
  for (const auto& p : part) listed += p.size();
  std::vector<std::pair<int, int>> level_faces;
  level_faces.reserve(listed);
  for (auto& p : part) {
    level_faces.insert(level_faces.end(), p.begin(), p.end());
    std::vector<std::pair<int, int>>().swap(p);
  }
  detail::Csr by_level = detail::Csr::from_pairs(static_cast<std::size_t>(kmax - kmin + 1), level_faces);
  level_faces.clear();
  level_faces.shrink_to_fit();
  // The levels are traced on both cores and joined in level order: the notes of the levels before
  // the first level that fails, that level's own and its error, as one loop over the levels gives.
  // A level's records (where it enters and leaves each of its faces) are indexed by the face's place
  // in the level's list: each thread keeps one map from faces to places (-1 outside the level).
  struct Level {
    std::optional<Isocurve> curve;
    std::vector<Diagnostic> notes;
    std::exception_ptr error;
  };
  tbb::enumerable_thread_specific<std::vector<int>> places([&] { return std::vector<int>(static_cast<std::size_t>(nf), -1); });
  std::vector<Level> levels(static_cast<std::size_t>(kmax - kmin + 1));
  auto trace_level = [&](int k, std::vector<int>& place, Level& lv) {
    const std::span<const int> faces = by_level[static_cast<std::size_t>(k - kmin)];
    struct Places {  // the level's faces placed, and unplaced when it ends (or throws)
      std::vector<int>& place;
      std::span<const int> fs;
      Places(std::vector<int>& p, std::span<const int> f) : place(p), fs(f) {
        int i = 0;
        for (int x : fs) place[static_cast<std::size_t>(x)] = i++;
      }
      ~Places() {
        for (int x : fs) place[static_cast<std::size_t>(x)] = -1;
      }
    } placed(place, faces);
    auto slot_of = [&](int f) {
      WEAVE_ASSERT(place[static_cast<std::size_t>(f)] >= 0, "an isocurve leaves a face for one its level does not span");
      return static_cast<std::size_t>(place[static_cast<std::size_t>(f)]);
    };
    std::vector<int> entry(faces.size(), -1), exit(faces.size(), -1);
    std::vector<char> used(faces.size(), 0);  // traced
    const double L = k * spacing;
    // Vertices on the level count as above it, except at the field's minimum (a source on the
    // boundary): there they count as below, so that the level runs along them.
    const bool at_min = L <= dmin_all;
    auto above = [&](int v) { return at_min ? D[v] > L : D[v] >= L; };
    // Per face: the edge where the level enters (below -> above in face order) and leaves.
    std::vector<int> crossing;
    std::size_t slot = 0;
    for (int f : faces) {
      for (int i = 0; i < 3; ++i) {
        bool a = above(m.F(f, i)), b = above(m.F(f, (i + 1) % 3));
        int e = t.face_edges(f, (i + 2) % 3);
        if (!a && b) entry[slot] = e;
        if (a && !b) exit[slot] = e;
      }
      if (entry[slot] >= 0) crossing.push_back(f);
      ++slot;
    }
    auto point = [&](int e) {
      int a = t.edges[static_cast<std::size_t>(e)][0], b = t.edges[static_cast<std::size_t>(e)][1];
      double s = (L - D[a]) / (D[b] - D[a]);
      return Eigen::Vector3d((1 - s) * m.vertex(a) + s * m.vertex(b));
    };
    auto trace = [&](int f0) {
      Piece p;
      p.pts.push_back(point(entry[slot_of(f0)]));
      int f = f0;
      while (f >= 0 && !used[slot_of(f)]) {
        used[slot_of(f)] = 1;
        int e = exit[slot_of(f)];
        Eigen::Vector3d q = point(e);
        if ((q - p.pts.back()).norm() > 1e-12 * spacing) {
          // Postcondition: the orientation contract of warp_curves.hpp, (g x t) . n >= 0. Checked
          // on the segments kept: a level through a vertex (a plate's diagonal source puts
          // vertices at d = 2.0000000000000004 on the level d = 2) enters and leaves the face at
          // that vertex, and the round-off segment between has no direction.
          Eigen::Vector3d g = detail::face_gradient(m, D, f), n = detail::face_normal(m, f), tt = q - p.pts.back();
          WEAVE_ASSERT(g.cross(tt).dot(n) >= -1e-9 * (g.norm() * tt.norm() + 1e-300), "isocurve segment runs against the orientation contract");
          p.length += (q - p.pts.back()).norm();
          p.pts.push_back(q);
        }
        f = t.opposite_face(e, f);
      }
      p.closed = f >= 0;
      return p;
    };
    std::vector<Piece> pieces;
    for (int f : crossing)
      if (!used[slot_of(f)] && t.is_boundary_edge(entry[slot_of(f)])) pieces.push_back(trace(f));
    for (int f : crossing)
      if (!used[slot_of(f)]) pieces.push_back(trace(f));
    std::vector<Piece> real;
    for (auto& p : pieces)
      if (p.length > 1e-9 * spacing) real.push_back(std::move(p));
    if (real.empty()) return;
    // Fragments: when a level has several pieces, those shorter than two stitch widths are dropped
    // with a note (a ripple of the field, a loop around one), except an open one that cuts a corner
    // off the boundary (a vest's waist corner beyond the last warp that reaches the waist): dropped, it
    // left up to a stitch width of field beyond the warp before unwoven (coverage 3.6 mm on
    // vest_back_72). It is kept as a piece of its own, joined to the others by a float as at an
    // armhole, when it is at least a quarter stitch width long (two samples apart) and lies beside the
    // level's whole pieces along their direction. Not on a darted surface: there the short pieces are
    // a dart's lips, and the triple peak's coverage max got worse with them (docs/geometry.md).
    if (real.size() > 1) {
      std::sort(real.begin(), real.end(), [](const Piece& a, const Piece& b) { return a.length > b.length; });
      std::size_t whole = 1;
      while (whole < real.size() && real[whole].length >= 2 * spacing) ++whole;
      Eigen::Vector3d dir = Eigen::Vector3d::Zero();
      for (std::size_t i = 0; i < whole; ++i) dir += real[i].pts.back() - real[i].pts.front();
      dir.normalize();
      std::vector<Piece> kept(std::make_move_iterator(real.begin()), std::make_move_iterator(real.begin() + static_cast<long>(whole)));
      auto beside = [&](const Piece& f) {
        const double fs = dir.dot(f.pts.front()), fe = dir.dot(f.pts.back());
        if (fe < fs) return false;
        for (std::size_t i = 0; i < whole; ++i) {
          const double s = dir.dot(kept[i].pts.front()), e = dir.dot(kept[i].pts.back());
          if (fe > s + 0.5 * spacing && fs < e - 0.5 * spacing) return false;
        }
        return true;
      };
      for (std::size_t i = real.size(); i-- > whole;) {  // the shortest first
        const Piece& f = real[i];
        const bool corner = !allow_fold_back && !f.closed && f.length >= 0.25 * spacing && beside(f);
        if (notes)
          lv.notes.push_back(Diagnostic::at(Severity::note, where,
              corner ? fmt::format("warp isocurve k = {}: kept an open {:.1f} mm piece at {} (a corner of the boundary)", k,
                                   f.length, at(f.pts.front()))
                     : fmt::format("warp isocurve k = {}: dropped {} {:.1f} mm piece at {} (shorter than two stitch widths)",
                                   k, f.closed ? "a closed" : "an open", f.length, at(f.pts.front()))));
        if (corner) kept.push_back(std::move(real[i]));
      }
      real = std::move(kept);
    }
    int loops = 0;
    for (const auto& p : real) loops += p.closed;
    if (loops) {
      const Piece* lp = nullptr;
      for (const auto& p : real)
        if (p.closed) lp = &p;
      throw diag::UserError(Diagnostic::at(Severity::error, where,
          fmt::format("warp isocurve k = {} (distance {:.2f} mm) is a closed loop of length {:.1f} mm through {}: the "
                      "distance has an interior extremum there, so that warp would have no ends; add `darts = auto` "
                      "or a `dart from [x, y, z] to boundary` inside the loop",
                      k, L, lp->length, at(lp->pts.front()))));
    }
    // Several open pieces are one warp with gaps (e.g. a vest's armhole) when they follow each
    // other along the curve direction; pieces that overlap along it mean the level folds back.
    Eigen::Vector3d up = Eigen::Vector3d::Zero();
    for (const auto& p : real) up += p.pts.back() - p.pts.front();
    up.normalize();
    // Pieces follow each other by where they start. Next to a dart, pieces fold back and may start
    // at the same lip (a loop around the dart's extremum and an arc around the cut's end): order them
    // by their middles then, so that a warp's pieces come in the order its neighbours pass them and
    // the strips on both sides can link them all.
    auto key = [&](const Piece& p) {
      return allow_fold_back ? 0.5 * up.dot(p.pts.front() + p.pts.back()) : up.dot(p.pts.front());
    };
    std::sort(real.begin(), real.end(), [&](const Piece& a, const Piece& b) { return key(a) < key(b); });
    for (std::size_t i = 0; i < real.size(); ++i) {
      const double s = up.dot(real[i].pts.front()), e = up.dot(real[i].pts.back());
      const bool backwards = e < s;
      const bool overlaps = i + 1 < real.size() && e > up.dot(real[i + 1].pts.front()) + 0.5 * spacing;
      if ((backwards || overlaps) && !allow_fold_back) {
        std::string where_list;
        for (std::size_t j = 0; j < real.size() && j < 4; ++j)
          where_list += fmt::format("{}{} ({:.1f} mm)", j ? ", " : "", at(real[j].pts[real[j].pts.size() / 2]), real[j].length);
        throw diag::UserError(Diagnostic::at(Severity::error, where,
            fmt::format("warp isocurve k = {} (distance {:.2f} mm) falls apart into {} pieces that fold back over each "
                        "other, near {}: one warp cannot be woven in two places of the same row; cut a dart there "
                        "(`darts = auto` or `dart from ...`) or choose a source across the narrow part",
                        k, L, real.size(), where_list)));
      }
    }
    Isocurve c;
    c.k = k;
    c.distance_mm = L;
    c.piece_begin.clear();
    for (auto& p : real) {
      c.piece_begin.push_back(static_cast<int>(c.points.size()));
      c.points.insert(c.points.end(), p.pts.begin(), p.pts.end());
      c.length_mm += p.length;
    }
    lv.curve = std::move(c);
  };
  tbb::parallel_for(kmin, kmax + 1, [&](int k) {
    Level& lv = levels[static_cast<std::size_t>(k - kmin)];
    try {
      trace_level(k, places.local(), lv);
    } catch (...) {
      lv.error = std::current_exception();
    }
  });
  for (Level& lv : levels) {
    if (notes) notes->insert(notes->end(), std::make_move_iterator(lv.notes.begin()), std::make_move_iterator(lv.notes.end()));
    if (lv.error) std::rethrow_exception(lv.error);
    if (lv.curve) out.push_back(std::move(*lv.curve));
  }
  return out;
}

}  // namespace weave::geom
