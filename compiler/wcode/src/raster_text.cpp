// The plots' 3 x 5 dot font and the two ways it is drawn (along a row, and up a column).
#include "raster_text.hpp"

#include <array>
#include <cctype>

namespace weave::wcode {
namespace {

// One glyph: five rows of three dots, top first, the left dot the 4 bit.
using Glyph = std::array<int, 5>;

Glyph glyph(char ch) {
  switch (std::toupper(static_cast<unsigned char>(ch))) {
    case '0': return {7, 5, 5, 5, 7};
    case '1': return {2, 6, 2, 2, 7};
    case '2': return {7, 1, 7, 4, 7};
    case '3': return {7, 1, 7, 1, 7};
    case '4': return {5, 5, 7, 1, 1};
    case '5': return {7, 4, 7, 1, 7};
    case '6': return {7, 4, 7, 5, 7};
    case '7': return {7, 1, 1, 1, 1};
    case '8': return {7, 5, 7, 5, 7};
    case '9': return {7, 5, 7, 1, 7};
    case 'A': return {2, 5, 7, 5, 5};
    case 'B': return {6, 5, 6, 5, 6};
    case 'C': return {3, 4, 4, 4, 3};
    case 'D': return {6, 5, 5, 5, 6};
    case 'E': return {7, 4, 6, 4, 7};
    case 'F': return {7, 4, 6, 4, 4};
    case 'G': return {3, 4, 5, 5, 3};
    case 'H': return {5, 5, 7, 5, 5};
    case 'I': return {7, 2, 2, 2, 7};
    case 'J': return {1, 1, 1, 5, 2};
    case 'K': return {5, 5, 6, 5, 5};
    case 'L': return {4, 4, 4, 4, 7};
    case 'M': return {5, 7, 7, 5, 5};
    case 'N': return {6, 5, 5, 5, 5};
    case 'O': return {2, 5, 5, 5, 2};
    case 'P': return {6, 5, 6, 4, 4};
    case 'Q': return {2, 5, 5, 6, 3};
    case 'R': return {6, 5, 6, 5, 5};
    case 'S': return {3, 4, 2, 1, 6};
    case 'T': return {7, 2, 2, 2, 2};
    case 'U': return {5, 5, 5, 5, 7};
    case 'V': return {5, 5, 5, 5, 2};
    case 'W': return {5, 5, 7, 7, 5};
    case 'X': return {5, 5, 2, 5, 5};
    case 'Y': return {5, 5, 2, 2, 2};
    case 'Z': return {7, 1, 2, 4, 7};
    case '-': return {0, 0, 7, 0, 0};
    case '+': return {0, 2, 7, 2, 0};
    case '.': return {0, 0, 0, 0, 2};
    case ',': return {0, 0, 0, 2, 4};
    case ':': return {0, 2, 0, 2, 0};
    case '%': return {5, 1, 2, 4, 5};
    case '(': return {2, 4, 4, 4, 2};
    case ')': return {2, 1, 1, 1, 2};
    case '/': return {1, 1, 2, 4, 4};
    case '=': return {0, 7, 0, 7, 0};
    default: return {0, 0, 0, 0, 0};
  }
}

}  // namespace

int text_width(const std::string& s, int scale) { return s.empty() ? 0 : static_cast<int>(s.size()) * 4 * scale - scale; }

void draw_text(Raster& r, int x, int y, const std::string& s, Rgb c, int scale) {
  for (char ch : s) {
    const Glyph g = glyph(ch);
    for (int row = 0; row < 5; ++row)
      for (int col = 0; col < 3; ++col)
        if (g[static_cast<std::size_t>(row)] & (4 >> col)) r.fill(x + col * scale, y + row * scale, scale, scale, c);
    x += 4 * scale;
  }
}

void draw_text_up(Raster& r, int x, int y, const std::string& s, Rgb c, int scale) {
  // Turned left: the glyph's row becomes the column (top row at the left), its column the height.
  for (char ch : s) {
    const Glyph g = glyph(ch);
    for (int row = 0; row < 5; ++row)
      for (int col = 0; col < 3; ++col)
        if (g[static_cast<std::size_t>(row)] & (4 >> col)) r.fill(x + row * scale, y - (col + 1) * scale, scale, scale, c);
    y -= 4 * scale;
  }
}

}  // namespace weave::wcode
