// Text on a Raster: a 3 x 5 dot font (capitals, digits, a few signs) for the plots' ticks and axis labels.
#pragma once

#include <string>

#include "png_raster.hpp"

namespace weave::wcode {

/// Width in pixels of `s` drawn at `scale` pixels per dot (4 dots per character, the last gap dropped).
int text_width(const std::string& s, int scale = 2);

/// Draws `s` with its top-left corner at (x, y). Letters are drawn as capitals; a character the
/// font lacks is left blank.
void draw_text(Raster& r, int x, int y, const std::string& s, Rgb c, int scale = 2);

/// Draws `s` turned a quarter to the left (read from bottom to top), its first character's
/// bottom-left corner at (x, y): a vertical axis's label.
void draw_text_up(Raster& r, int x, int y, const std::string& s, Rgb c, int scale = 2);

}  // namespace weave::wcode
