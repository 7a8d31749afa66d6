// Map pictures: a raster of coloured cells, encoded with libpng into memory.
#include "weave/wcode/map_image.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "weave/diag/diagnostics.hpp"
#include "weave/diag/atomic_file.hpp"
#include "png_raster.hpp"

namespace weave::wcode {

namespace {

// The paper's colours (Fig. software (c), (d)).
constexpr Rgb kWhite{255, 255, 255};
constexpr Rgb kGray{160, 160, 160};
constexpr Rgb kYellow{255, 215, 0};
constexpr Rgb kCyan{0, 200, 235};
constexpr Rgb kGreen{40, 170, 60};
constexpr Rgb kMagenta{215, 0, 215};
constexpr Rgb kBlue{40, 80, 220};
constexpr Rgb kBackground{255, 255, 255};

// How a map is drawn: `cell` pixels per drawn cell, and `step` map cells per drawn cell
// along each axis (1, unless the map has more cells than `max_side` pixels: then it is
// downscaled, each pixel showing one of its cells, so the picture always fits).
struct Scale {
  int cell = 1;
  int step = 1;
};

Scale scale_for(int rows, int cols, const ImageOptions& opt) {
  const long long side = std::max(rows, cols);
  const long long max_side = std::max(16, opt.max_side);
  Scale s;
  s.cell = std::max(1, opt.cell_px);
  while (s.cell > 1 && side * s.cell + 1 > max_side) --s.cell;
  if (side > max_side) s.step = static_cast<int>((side + max_side - 1) / max_side);
  return s;
}

int extent(int n, const Scale& s) { return (n + s.step - 1) / s.step * s.cell + (s.cell >= 3 ? 1 : 0); }

// Draws a rows x cols grid of cells with its bottom-left corner at (x0, bottom y). A downscaled
// pixel shows the last of its cells (highest row, then highest column). Each row of cells is
// drawn one pixel high and then repeated down the cell: the picture's rows come in runs.
template <typename At>
void draw(Raster& r, int x0, int y_bottom, int rows, int cols, const Scale& s, At at) {
  const int cell = s.cell;
  const bool grid = cell >= 3;
  const int h = extent(rows, s);
  const int w = extent(cols, s);
  const int y0 = y_bottom - h;
  if (grid) r.fill(x0, y0, w, h, kGridColour);
  const int inner = grid ? cell - 1 : cell;
  const int off = grid ? 1 : 0;
  const int drawn_rows = (rows + s.step - 1) / s.step;
  const int drawn_cols = (cols + s.step - 1) / s.step;
  for (int b = 0; b < drawn_rows; ++b) {
    const int i = std::min(rows, (b + 1) * s.step);
    const int y = y0 + (drawn_rows - 1 - b) * cell + off;  // row 1 at the bottom
    for (int c = 0; c < drawn_cols; ++c) r.fill(x0 + c * cell + off, y, inner, 1, at(i, std::min(cols, (c + 1) * s.step)));
    r.repeat_row(x0, w, y, inner - 1);
  }
}

auto knit_at(const KnitMap& k) {
  return [&k](int i, int j) { return colour(k.at(i, j)); };
}
auto weave_at(const WeavingMap& w) {
  return [&w](int i, int j) { return colour(w.at(i, j), w.releases(i, j)); };
}

}  // namespace

Rgb colour(Cell c) {
  switch (c) {
    case Cell::white: return kWhite;
    case Cell::gray: return kGray;
    case Cell::ltr: return kYellow;
    case Cell::rtl: return kCyan;
  }
  return kWhite;
}

Rgb colour(Weave w) {
  switch (w) {
    case Weave::green: return kGreen;
    case Weave::magenta: return kMagenta;
    case Weave::blue: return kBlue;
  }
  return kGreen;
}

Rgb colour(Weave w, int releases) {
  const Rgb c = colour(w);
  if (releases <= 1) return c;
  return {static_cast<std::uint8_t>(c.r / 2), static_cast<std::uint8_t>(c.g / 2), static_cast<std::uint8_t>(c.b / 2)};
}

std::string knit_map_png(const KnitMap& k, const ImageOptions& opt) {
  const Scale s = scale_for(k.rows(), k.cols(), opt);
  Raster r(extent(k.cols(), s), extent(k.rows(), s));
  draw(r, 0, r.height(), k.rows(), k.cols(), s, knit_at(k));
  return encode_png(r);
}

std::string weaving_map_png(const WeavingMap& w, const ImageOptions& opt) {
  const Scale s = scale_for(w.rows(), w.cols(), opt);
  Raster r(extent(w.cols(), s), extent(w.rows(), s));
  draw(r, 0, r.height(), w.rows(), w.cols(), s, weave_at(w));
  return encode_png(r);
}

bool same_map_picture(int rows, int cols, const ImageOptions& a, const ImageOptions& b) {
  const Scale x = scale_for(rows, cols, a), y = scale_for(rows, cols, b);
  return x.cell == y.cell && x.step == y.step;
}

std::string maps_png(const KnitMap& k, const WeavingMap& w, const ImageOptions& opt) {
  const Scale s = scale_for(w.rows(), k.cols() + w.cols() + 2, opt);
  const int margin = std::max(2, s.cell);
  const int gap = std::max(4, 2 * s.cell);
  const int wk = extent(k.cols(), s);
  const int ww = extent(w.cols(), s);
  const int h = extent(w.rows(), s);
  Raster r(margin + wk + gap + ww + margin, margin + h + margin);
  r.fill(0, 0, r.width(), r.height(), kBackground);
  draw(r, margin, margin + h, k.rows(), k.cols(), s, knit_at(k));
  draw(r, margin + wk + gap, margin + h, w.rows(), w.cols(), s, weave_at(w));
  return encode_png(r);
}

}  // namespace weave::wcode

namespace weave::wcode {

std::vector<Picture> map_pictures(const std::string& path, const std::string& stem, const KnitMap& k,
                                  const WeavingMap& w, const ImageOptions& opt) {
  std::error_code ec;
  const bool dir = (!path.empty() && path.back() == '/') || std::filesystem::is_directory(path, ec);
  if (!dir) return {{path, maps_png(k, w, opt)}};
  std::string base = path;
  if (base.back() != '/') base.push_back('/');
  return {{base + stem + ".knit.png", knit_map_png(k, opt)}, {base + stem + ".weave.png", weaving_map_png(w, opt)}};
}

std::vector<std::string> write_map_pictures(const std::string& path, const std::string& stem, const KnitMap& k,
                                            const WeavingMap& w, const ImageOptions& opt) {
  diag::OutputFiles files(true);
  std::vector<std::string> out;
  for (const Picture& p : map_pictures(path, stem, k, w, opt)) {
    files.stage(p.path, p.png);
    out.push_back(p.path);
  }
  files.commit();
  return out;
}

}  // namespace weave::wcode
