// One warp thread's result: its isocurve's distance, demanded and mapped lengths, released stitches.
#pragma once

namespace weave::compiler {

/// One warp thread = one isocurve, numbered left to right by increasing signed distance.
struct WarpResult {
  int index = 0;               ///< 1-based
  double distance_mm = 0;      ///< signed geodesic distance of its isocurve
  double length_mm = 0;        ///< its isocurve's length on the surface (gaps excluded)
  double float_mm = 0;         ///< the length its floats must bridge across the isocurve's gaps (lip to lip)
  int float_stitches = 0;      ///< of `stitches`, the float releases across those gaps (each s_h)
  double mapped_length_mm = 0; ///< stitches x s_h, floats included
  int stitches = 0;            ///< releases the final weaving map gives this warp in rows 2..N+1, floats included
};

}  // namespace weave::compiler
