// Pictures of the maps in the paper's colours (PNG): knitting map white/gray/yellow/cyan, weaving map
// green/magenta/blue.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "weave/wcode/knit_map.hpp"
#include "weave/wcode/weaving_map.hpp"

namespace weave::wcode {

/// An 8-bit RGB colour.
struct Rgb {
  std::uint8_t r, g, b;
  bool operator==(const Rgb&) const = default;
};

/// The paper's colours: white/gray/yellow (>)/cyan (<) for K, green/magenta/blue for W.
Rgb colour(Cell c);
Rgb colour(Weave w);
/// A weaving-map cell that releases `releases` stitch heights: colour(w), at half brightness when
/// releases > 1 (its row repeats C, docs/wcode.md), so the picture marks the longer releases.
Rgb colour(Weave w, int releases);
inline constexpr Rgb kGridColour{70, 70, 70};

/// A raw image for encode_png: `height` rows of `stride()` bytes, top row first, packed as
/// libpng takes them (8-bit RGB, or gray with 1 or 8 bits per pixel, 1 bit: most significant first, 0 = black).
struct RawImage {
  int width = 0;
  int height = 0;
  bool rgb = true;
  int bit_depth = 8;
  std::vector<std::uint8_t> data;
  std::size_t stride() const;
};

/// PNG bytes of `image` (in memory, the image data compressed by libdeflate). Precondition: the sizes
/// agree (InternalError otherwise). A picture wider or taller than 1000000 pixels is a diag::UserError.
std::string encode_png(const RawImage& image);

struct ImageOptions {
  /// Side of one cell in pixels, grid line included. Large maps shrink it so the
  /// picture stays within `max_side` pixels (down to 1 px, where the grid is dropped);
  /// a map with more cells than `max_side` is downscaled (one pixel shows one of several
  /// cells), so the picture never exceeds about `max_side` pixels a side.
  int cell_px = 8;
  int max_side = 8192;
};

/// PNG bytes of K: one square per cell, row 1 at the bottom, column 1 at the left, a 1 px grid.
std::string knit_map_png(const KnitMap& k, const ImageOptions& opt = {});

/// PNG bytes of W, drawn the same way.
std::string weaving_map_png(const WeavingMap& w, const ImageOptions& opt = {});

/// True when a rows x cols map drawn with `a` and with `b` gives the same picture (the same cell
/// side and the same downscaling step), so one encoded PNG serves both.
bool same_map_picture(int rows, int cols, const ImageOptions& a, const ImageOptions& b = {});

/// PNG bytes of K (left) and W (right) side by side, bottoms aligned, on a white background.
std::string maps_png(const KnitMap& k, const WeavingMap& w, const ImageOptions& opt = {});

}  // namespace weave::wcode

namespace weave::wcode {

/// One picture to write: where, and its PNG bytes.
struct Picture {
  std::string path;
  std::string png;
};

/// The pictures for `--png PATH`, computed but not written: when PATH is an existing
/// directory or ends in '/', two pictures PATH/<stem>.knit.png and PATH/<stem>.weave.png;
/// otherwise one side-by-side picture at PATH.
std::vector<Picture> map_pictures(const std::string& path, const std::string& stem, const KnitMap& k,
                                  const WeavingMap& w, const ImageOptions& opt = {});

/// Writes map_pictures(...) all or nothing (OutputFiles, creating a missing folder).
/// Returns the paths written. UserError when a file cannot be written (then none is).
std::vector<std::string> write_map_pictures(const std::string& path, const std::string& stem, const KnitMap& k,
                                            const WeavingMap& w, const ImageOptions& opt = {});

}  // namespace weave::wcode
