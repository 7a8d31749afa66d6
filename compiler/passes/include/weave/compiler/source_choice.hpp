// What `source = auto` chose and why: the surface pipeline's record of the choice, for the report.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "weave/geom/choose_source.hpp"

namespace weave::compiler {

/// What `source = auto` chose and why (docs/geometry.md, "Choosing the source").
struct SourceChoice {
  geom::SourceCandidate chosen;               ///< its score finished with the exact pipeline
  std::string recipe;                         ///< the text that pins it: `source = <recipe>`
  std::vector<geom::SourceCandidate> best;    ///< the five best candidates (finished ones exact), best first
  std::vector<geom::SourceCandidate> screened;  ///< every candidate that met the surface, with its screening score, best first
  std::optional<geom::MirrorPlane> mirror;    ///< the surface's mirror plane, when it has one
  int candidates = 0;                         ///< screened
  int coarse_faces = 0;                       ///< faces of the screening mesh
  int rough_faces = 0;                        ///< faces of its rough copy, which screens every candidate first (0: none)
  int fine = 0;                               ///< candidates screened on the screening mesh (the rest only on the rough copy)
  int finished = 0;                           ///< candidates finished with the exact pipeline
  int stopped = 0;                            ///< finalists stopped after a dart round: their darts alone cost more than another's total
};

}  // namespace weave::compiler
