// The strain map: the knitting-map grid of a piece, each pick coloured by the strain the shape prediction found there (PNG).
#pragma once

#include <string>
#include <vector>

namespace weave::wcode {

/// The strain scale shared by the page and `<piece>.strain.png`: blue at 0 %, white at half of
/// the top, red at the top and above (the top is twice the prediction's warning threshold).
struct StrainScale {
  double top_pct = 8.0;
  const char* low = "#2b6cb0";
  const char* mid = "#ffffff";
  const char* high = "#d62a21";
};

/// PNG bytes of `<piece>.strain.png`. `strain_pct` holds rows x warps values, row-major from
/// row 1 (index (row - 1) * warps + warp - 1), a negative value where the fabric has no pick.
/// The grid is drawn as the knitting map is (warp 1 at the left, row 1 at the bottom), each pick
/// a cell coloured on `scale`, grey where there is none; beside it a colour bar labelled in %,
/// axes labelled `warp` and `row` with ticks. Cells of 1 to 8 px, so that the grid stays within
/// about 1000 px. Precondition: rows, warps >= 1, strain_pct.size() == rows * warps.
std::string strain_png(int rows, int warps, const std::vector<double>& strain_pct, const StrainScale& scale = {});

}  // namespace weave::wcode
