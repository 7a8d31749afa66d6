// Map pictures: an RGB raster of coloured cells, encoded with libpng into memory.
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

int cell_size(int rows, int cols, const ImageOptions& opt) {
  int side = std::max(rows, cols);
  int cell = std::max(1, opt.cell_px);
  while (cell > 1 && static_cast<long long>(side) * cell + 1 > opt.max_side) --cell;
  return cell;
}

// Draws a rows x cols grid of cells with its bottom-left corner at (x0, bottom y).
template <typename At>
void draw(Raster& r, int x0, int y_bottom, int rows, int cols, int cell, At at) {
  const bool grid = cell >= 3;
  const int h = rows * cell + (grid ? 1 : 0);
  const int w = cols * cell + (grid ? 1 : 0);
  const int y0 = y_bottom - h;
  if (grid) r.fill(x0, y0, w, h, kGridColour);
  const int inner = grid ? cell - 1 : cell;
  const int off = grid ? 1 : 0;
  for (int i = 1; i <= rows; ++i)
    for (int j = 1; j <= cols; ++j) {
      int x = x0 + (j - 1) * cell + off;
      int y = y0 + (rows - i) * cell + off;  // row 1 at the bottom
      r.fill(x, y, inner, inner, at(i, j));
    }
}

int extent(int n, int cell) { return n * cell + (cell >= 3 ? 1 : 0); }

auto knit_at(const KnitMap& k) {
  return [&k](int i, int j) { return colour(k.at(i, j)); };
}
auto weave_at(const WeavingMap& w) {
  return [&w](int i, int j) { return colour(w.at(i, j)); };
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

std::string knit_map_png(const KnitMap& k, const ImageOptions& opt) {
  int cell = cell_size(k.rows(), k.cols(), opt);
  Raster r(extent(k.cols(), cell), extent(k.rows(), cell));
  draw(r, 0, r.height, k.rows(), k.cols(), cell, knit_at(k));
  return encode_png(r);
}

std::string weaving_map_png(const WeavingMap& w, const ImageOptions& opt) {
  int cell = cell_size(w.rows(), w.cols(), opt);
  Raster r(extent(w.cols(), cell), extent(w.rows(), cell));
  draw(r, 0, r.height, w.rows(), w.cols(), cell, weave_at(w));
  return encode_png(r);
}

int map_cell_px(int rows, int cols, const ImageOptions& opt) { return cell_size(rows, cols, opt); }

std::string maps_png(const KnitMap& k, const WeavingMap& w, const ImageOptions& opt) {
  int cell = cell_size(w.rows(), k.cols() + w.cols() + 2, opt);
  const int margin = std::max(2, cell);
  const int gap = std::max(4, 2 * cell);
  const int wk = extent(k.cols(), cell);
  const int ww = extent(w.cols(), cell);
  const int h = extent(w.rows(), cell);
  Raster r(margin + wk + gap + ww + margin, margin + h + margin);
  r.fill(0, 0, r.width, r.height, kBackground);
  draw(r, margin, margin + h, k.rows(), k.cols(), cell, knit_at(k));
  draw(r, margin + wk + gap, margin + h, w.rows(), w.cols(), cell, weave_at(w));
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
