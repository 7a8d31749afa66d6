// `source = auto`: candidate sources, their score, and the cheap screening on a coarse mesh.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "weave/geom/job.hpp"
#include "weave/geom/mesh.hpp"

namespace weave::geom {

/// What a source does to a piece, the terms of its score (docs/geometry.md, "Choosing the source").
struct SourceScore {
  bool fits = true;          ///< the hard constraints hold: warps <= the machine's, rows in bounds, ...
  std::string why_not;       ///< when !fits: the first constraint it breaks
  int warps = 0;             ///< isocurves (warp threads)
  int rows = 0;              ///< estimated weft rows: the longest warp / s_h
  int darts = 0;             ///< interior extrema of the field (each needs a dart)
  double distortion = 0;     ///< stitch distortion (stats.stitch_distortion; screening: an estimate)
  int splits = 0;            ///< warps split into pieces: sum over warps of (pieces - 1)
  double short_rows = 0;     ///< short-row turns (stitch triangles; screening: sum |L_k+1 - L_k| / s_h)
  double fidelity = 0;       ///< worst per-warp length error in stitches (exact finish only)
  double asymmetry = 0;      ///< 0 when the map is mirror-symmetric, up to 1 (no mirror plane: 0)
  double total = 0;          ///< the weighted sum (lower is better); meaningful only when fits
  bool exact = false;        ///< finished with the exact pipeline (else the coarse screening's estimate)
  bool rough = false;        ///< screened only on the rough copy (Screening::rough_faces): an estimate below the coarse one
};

/// Sums the weighted terms into score.total (the weights are documented in docs/geometry.md).
void total_score(SourceScore& score);

/// True when a ranks before b: fitting first, then lower total, then the candidate order.
bool better(const SourceScore& a, const SourceScore& b);

struct SourceCandidate {
  SourceSpec spec;           ///< plane, boundary or point (never automatic)
  std::string family;        ///< "planes", "boundary", "points"
  SourceScore score;
};

/// A mirror plane of the surface: reflecting through it maps the surface onto itself.
struct MirrorPlane {
  Eigen::Vector3d normal;    ///< unit
  Eigen::Vector3d point;     ///< the surface's area centroid (on the plane)
  double rms_mm = 0;         ///< RMS distance of the reflected vertices to the surface's vertices
};

struct Screening {
  std::vector<SourceCandidate> ranked;  ///< every candidate that meets the surface, best first
  std::optional<MirrorPlane> mirror;
  int coarse_faces = 0;
  int rough_faces = 0;                  ///< faces of the rough copy that screens every candidate first (0: none)
  int fine = 0;                         ///< the first `fine` of `ranked` are screened on the coarse mesh (the rest rough)
  int candidates = 0;                   ///< generated (some may miss the surface: not ranked)
};

/// Finds a mirror plane of m (area-weighted principal axes through the area centroid; the one
/// whose reflection maps the vertices closest onto the vertices, accepted below 0.75 x the mean
/// edge length RMS; never a plane that maps most vertices onto themselves: it holds a flat surface).
/// Deterministic. O(V) per axis with a grid.
std::optional<MirrorPlane> find_mirror_plane(const Mesh& m);

/// Generates the candidates of `spec.families` for m (mm; prepared: checked, remeshed, darted):
///  - planes: normals on a Fibonacci hemisphere (n and -n give the same isocurves), the
///    principal axes and the mirror normal, through the area centroid and at +-1/4 of the
///    extent along the normal;
///  - boundary: arcs between 8 points evenly spaced along the longest boundary loop (each arc
///    spans a quarter of the loop);
///  - points: the surface's extreme vertices along +- each principal axis.
/// Every candidate is scored with one first-order fast-marching solve, coarse to fine: on a rough
/// copy of m (about 350 faces), then the best by the rough score again on the coarse copy (about 2000
/// faces: shortest-edge collapses), where the priors (principal axes, mirror normal) go directly; stage 2 refines
/// the best normals likewise. `ranked`: the coarse-screened best first, then the rough-only ones
/// (SourceScore::rough). Deterministic.
Screening screen_sources(const Mesh& m, const SurfaceJob& job);

/// The coarse copy of m that screen_sources screens on (about 2000 faces, by shortest-edge
/// collapses; m itself up to 4000 faces). Depends on m only, not on the job: `source = auto` makes
/// it beside the surface's checks (prepare_surface's task). Deterministic; O(F log F) on one core.
Mesh screening_mesh(const Mesh& m);

/// screen_sources with m's screening mesh given (`coarse`: screening_mesh(m)); the same screening.
Screening screen_sources(const Mesh& m, const SurfaceJob& job, const Mesh& coarse);

/// Screens the given candidates (specs: plane, boundary or point) as screen_sources does; for
/// comparisons such as an exhaustive sweep of planes.
Screening screen_candidates(const Mesh& m, const SurfaceJob& job, std::vector<SourceCandidate> list);

/// For every vertex of m, the vertex nearest its mirror image across `mirror` (-1 when the image
/// lies off the surface): computed once per surface and shared by its candidates' asymmetry.
std::vector<int> mirror_partners(const Mesh& m, const MirrorPlane& mirror);

/// Mirror asymmetry of a field D (its first partners.size() values: the surface's vertices, those
/// a source cut adds come after them): RMS of D(v) + D(mirror(v)) over the vertices whose mirror
/// image lies on the surface, over the range of D. `partners` from mirror_partners.
double field_asymmetry(const Eigen::VectorXd& D, const std::vector<int>& partners);

/// The recipe text that pins a source: `plane(normal = [...], point = [...])` etc. (mm).
std::string recipe_text(const SourceSpec& s);

}  // namespace weave::geom
