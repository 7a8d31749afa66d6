// A raster in memory and its PNG encoding (libdeflate), shared by the map pictures and the lengths plot.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "weave/wcode/map_image.hpp"

namespace weave::wcode {

/// width x height pixels, row 0 at the top, initially white. The pictures are drawn from a few
/// named colours, so a pixel is one byte, an index into `palette` (the colours in the order they
/// were first drawn); a 257th colour turns the raster into 3 bytes of RGB per pixel.
class Raster {
 public:
  Raster(int w, int h);
  int width() const { return width_; }
  int height() const { return height_; }
  /// Fills the rectangle [x0, x0 + w) x [y0, y0 + h), clipped to the raster.
  void fill(int x0, int y0, int w, int h, Rgb c);
  /// Copies the pixels [x0, x0 + w) of row `from` to rows from + 1 .. from + n, clipped to the raster.
  void repeat_row(int x0, int w, int from, int n);
  /// The colour of pixel (x, y), inside the raster.
  Rgb at(int x, int y) const;

  /// The palette (at most 256 colours) while the pixels are indices; empty once they are RGB.
  const std::vector<Rgb>& palette() const { return palette_; }
  /// Row y: width() indices into palette(), or 3 * width() bytes of RGB when palette() is empty.
  const std::uint8_t* row(int y) const { return px_.data() + static_cast<std::size_t>(y) * stride(); }

 private:
  std::size_t stride() const { return static_cast<std::size_t>(width_) * (palette_.empty() ? 3 : 1); }
  /// The index of `c`, added to the palette when new; -1 when the raster has become RGB.
  int slot(Rgb c);
  int width_ = 0;
  int height_ = 0;
  std::vector<Rgb> palette_;
  int last_slot_ = -1;  // the index slot() gave last, -1 for none
  std::vector<std::uint8_t> px_;
};

/// The widest and tallest picture written (libpng's default user limit, so every reader built
/// on it opens what weave writes): a larger one is refused with a UserError that names it.
inline constexpr int kMaxPngSide = 1'000'000;

/// PNG bytes of `r`: indexed colour (PLTE, 1, 2, 4 or 8 bits per pixel, the fewest that hold
/// its palette), or 8-bit RGB past 256 colours; rows unfiltered, the image data one zlib stream
/// (libdeflate, level 1). A picture over kMaxPngSide is a diag::UserError that says so.
std::string encode_png(const Raster& r);

}  // namespace weave::wcode
