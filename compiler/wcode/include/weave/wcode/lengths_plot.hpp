// The lengths plot: per warp, its length on the surface against the length the weaving map weaves (PNG).
#pragma once

#include <string>
#include <vector>

namespace weave::wcode {

/// One warp of the plot, in mm.
struct WarpLength {
  double surface_mm = 0;  ///< the isocurve's length (what the shape demands)
  double woven_mm = 0;    ///< released stitches x s_h (what the W-code weaves)
};

/// PNG bytes of `<piece>.lengths.png`. Top panel: x = warp 1..W (left to right), y = length in
/// mm from 0; a grey band of +-1 stitch height around the surface length (dark line), the woven
/// length as a dot per warp, green when within the band, red outside. Bottom panel: the
/// difference woven - surface in stitch heights, clipped to +-4, with lines at 0 and +-1.
/// Tick labels: mm on the top panel's axis, stitches on the bottom's, every 10th warp below;
/// axis labels with their units (`warp`, `length (mm)`, `stitches`) and a title over each panel.
/// Width grows with the warp count (at least 4 px per warp). Precondition: s_h > 0, >= 1 warp.
std::string lengths_png(const std::vector<WarpLength>& warps, double stitch_height_mm);

}  // namespace weave::wcode
