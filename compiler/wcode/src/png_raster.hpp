// An RGB raster in memory and its PNG encoding (libpng), shared by the map pictures and the lengths plot.
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "weave/wcode/map_image.hpp"

namespace weave::wcode {

/// width x height RGB pixels, row 0 at the top, initially white.
struct Raster {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> px;
  Raster(int w, int h) : width(w), height(h), px(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3, 255) {}
  /// Fills the rectangle [x0, x0 + w) x [y0, y0 + h), clipped to the raster.
  void fill(int x0, int y0, int w, int h, Rgb c) {
    for (int y = std::max(0, y0); y < std::min(height, y0 + h); ++y)
      for (int x = std::max(0, x0); x < std::min(width, x0 + w); ++x) {
        std::size_t o =
            (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 3;
        px[o] = c.r;
        px[o + 1] = c.g;
        px[o + 2] = c.b;
      }
  }
};

/// The widest and tallest picture written (libpng's own default user limit): a larger one is
/// refused with a UserError that names it.
inline constexpr int kMaxPngSide = 1'000'000;

/// PNG bytes of `r` (8-bit RGB). A picture libpng refuses is a diag::UserError with its reason
/// (libpng's messages never reach stderr).
std::string encode_png(const Raster& r);

}  // namespace weave::wcode
