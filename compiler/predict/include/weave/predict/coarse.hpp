// A fabric on every other row and warp, its rest lengths summed from the fine one: for the coarse figures.
#pragma once

#include <vector>

#include "weave/predict/fabric.hpp"
#include "weave/predict/lay_fabric.hpp"

namespace weave::predict {

/// The coarse fabric and, per coarse node, the fine node it is.
struct CoarseFabric {
  Fabric fabric;
  std::vector<int> fine;
};

/// Every other row and warp of `f` (rows and warps 1, 3, 5, ... and the last), each row's woven
/// range shrunk to the kept warps inside it. A coarse segment's rest is the sum of the fine
/// segments it spans (warp: along the warp between the two kept picks; weft: the columns between
/// the two kept warps); cells as in fabric_of, between consecutive rows that weave a column. The
/// stitch sizes stay the thread's (s_w, s_h of the fine fabric). Complexity O(rows x warps).
CoarseFabric coarsened(const Fabric& f);

/// The weights that give the coarse fabric the fine one's energy balance: with the spacing
/// doubled the stretch and lock terms' sum halves by itself, so the shear weight halves, the
/// bending weight (its sum grows as the spacing squared) is divided by 8 and the pull (one term
/// per node: a quarter of them) doubles, and so
/// does the edge's (one term per edge node: half of them).
Weights coarse_weights(const Weights& w);

/// The rows of X (fine nodes x 3) at the coarse fabric's nodes.
Eigen::MatrixXd restrict_to(const CoarseFabric& c, const Eigen::MatrixXd& X);

/// The fine positions from coarse ones: X0 (fine nodes x 3) moved by the coarse nodes'
/// displacements Xc - restrict_to(c, X0), each fine node's interpolated linearly from the nearest
/// coarse-moved nodes along its row (kept rows), then along its warp, then along its row again;
/// a node none reaches keeps X0. Moving X0 instead of interpolating Xc keeps the fine start's
/// detail between the coarse nodes. Complexity O(rows x warps).
Eigen::MatrixXd prolongate(const CoarseFabric& c, const Fabric& f, const Eigen::MatrixXd& Xc, const Eigen::MatrixXd& X0);

}  // namespace weave::predict
