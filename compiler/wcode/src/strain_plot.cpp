// The strain map drawn into a raster (cells, colour bar, labelled axes) and encoded as PNG.
#include "weave/wcode/strain_plot.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/core.h>

#include "png_raster.hpp"
#include "raster_text.hpp"
#include "weave/diag/diagnostics.hpp"

namespace weave::wcode {
namespace {

constexpr Rgb kAxis{0, 0, 0};
constexpr Rgb kNone{215, 215, 215};
constexpr int kBands = 32;  // the colour scale in as many steps: a few colours, a small PNG

Rgb parse(const char* hex) {
  auto h = [&](int i) {
    auto d = [](char c) { return c <= '9' ? c - '0' : (c | 0x20) - 'a' + 10; };
    return static_cast<std::uint8_t>(d(hex[i]) * 16 + d(hex[i + 1]));
  };
  return {h(1), h(3), h(5)};
}

Rgb colour(double pct, const StrainScale& s) {
  const double t = std::clamp(std::floor(pct / s.top_pct * kBands) / kBands, 0.0, 1.0);
  const Rgb a = t < 0.5 ? parse(s.low) : parse(s.mid), b = t < 0.5 ? parse(s.mid) : parse(s.high);
  const double u = t < 0.5 ? 2 * t : 2 * t - 1;
  auto mix = [u](std::uint8_t x, std::uint8_t y) { return static_cast<std::uint8_t>(std::lround(x + (y - x) * u)); };
  return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b)};
}

int tick_every(int n) {
  for (int step : {1, 2, 5, 10, 20, 50, 100, 200, 500, 1000})
    if (n / step <= 12) return step;
  return 2000;
}

}  // namespace

std::string strain_png(int rows, int warps, const std::vector<double>& strain_pct, const StrainScale& scale) {
  WEAVE_ASSERT(rows >= 1 && warps >= 1 && strain_pct.size() == static_cast<std::size_t>(rows) * static_cast<std::size_t>(warps),
               "a strain map needs rows x warps values");
  const int cell = std::clamp(1000 / std::max(rows, warps), 1, 8);
  const int left = 56, top = 30, bottom = 46, bar = 16, bar_gap = 24, bar_text = 56;
  const int gw = cell * warps, gh = cell * rows;
  const int bar_h = std::max(gh, 160);
  Raster r(left + gw + bar_gap + bar + bar_text, top + std::max(gh, bar_h) + bottom);
  for (int row = 1; row <= rows; ++row)
    for (int w = 1; w <= warps; ++w) {
      const double v = strain_pct[static_cast<std::size_t>(row - 1) * static_cast<std::size_t>(warps) + static_cast<std::size_t>(w - 1)];
      r.fill(left + (w - 1) * cell, top + gh - row * cell, cell, cell, v < 0 ? kNone : colour(v, scale));
    }
  // Axes: warps along the bottom, rows up the left, row 1 at the bottom as on the knitting map.
  r.fill(left - 1, top, 1, gh + 1, kAxis);
  r.fill(left - 1, top + gh, gw + 1, 1, kAxis);
  const int wstep = tick_every(warps), rstep = tick_every(rows);
  for (int w = 1; w <= warps; w += (w == 1 && wstep > 1 ? wstep - 1 : wstep)) {
    const std::string s = fmt::format("{}", w);
    const int x = left + (w - 1) * cell + cell / 2;
    r.fill(x, top + gh, 1, 5, kAxis);
    draw_text(r, x - text_width(s) / 2, top + gh + 8, s, kAxis);
  }
  for (int row = 1; row <= rows; row += (row == 1 && rstep > 1 ? rstep - 1 : rstep)) {
    const std::string s = fmt::format("{}", row);
    const int y = top + gh - row * cell + cell / 2;
    r.fill(left - 6, y, 5, 1, kAxis);
    draw_text(r, left - 9 - text_width(s), y - 5, s, kAxis);
  }
  draw_text(r, left + (gw - text_width("warp")) / 2, top + gh + 26, "warp", kAxis);
  draw_text_up(r, 4, top + (gh + text_width("row")) / 2, "row", kAxis);
  draw_text(r, left, top - 18, "strain of the fabric laid on its form, %", kAxis);
  // The colour bar: 0 % at the bottom, the top of the scale (and above) at the top.
  const int bx = left + gw + bar_gap;
  for (int y = 0; y < bar_h; ++y) r.fill(bx, top + bar_h - 1 - y, bar, 1, colour((y + 1.0) / bar_h * scale.top_pct, scale));
  for (int k = 0; k <= 4; ++k) {
    const double v = scale.top_pct * k / 4;
    const int y = top + bar_h - 1 - static_cast<int>(std::lround(static_cast<double>(k) / 4 * (bar_h - 1)));
    r.fill(bx + bar, y, 4, 1, kAxis);
    draw_text(r, bx + bar + 7, y - 5, k == 4 ? fmt::format("{:g}+", v) : fmt::format("{:g}", v), kAxis);
  }
  draw_text(r, bx + bar + 7, top + bar_h + 8, "%", kAxis);
  return encode_png(r);
}

}  // namespace weave::wcode
