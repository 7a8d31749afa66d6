// The per-warp lengths plot, drawn into a raster with the plots' 3 x 5 font and encoded as PNG.
#include "weave/wcode/lengths_plot.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include <fmt/core.h>

#include "png_raster.hpp"
#include "raster_text.hpp"
#include "weave/diag/diagnostics.hpp"

namespace weave::wcode {
namespace {

constexpr Rgb kAxis{0, 0, 0};
constexpr Rgb kGrid{225, 225, 225};
constexpr Rgb kBand{200, 200, 200};
constexpr Rgb kSurface{30, 60, 160};
constexpr Rgb kGood{20, 150, 40};
constexpr Rgb kBad{220, 30, 30};

void line(Raster& r, int x0, int y0, int x1, int y1, Rgb c) {
  const int n = std::max({std::abs(x1 - x0), std::abs(y1 - y0), 1});
  for (int k = 0; k <= n; ++k)
    r.fill(x0 + (x1 - x0) * k / n, y0 + (y1 - y0) * k / n, 2, 2, c);
}

/// A tick step of 1, 2 or 5 times a power of ten giving about `want` ticks over `range`.
double nice_step(double range, int want) {
  const double raw = range / want;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double f : {1.0, 2.0, 5.0, 10.0})
    if (f * p >= raw) return f * p;
  return 10 * p;
}

}  // namespace

std::string lengths_png(const std::vector<WarpLength>& warps, double s_h) {
  WEAVE_ASSERT(!warps.empty() && s_h > 0, "a lengths plot needs warps and a positive stitch height");
  const int n = static_cast<int>(warps.size());
  const int px = std::max(4, 900 / n);  // per warp
  const int left = 60, right = 20, top = 30, gap = 36, bottom = 46;
  const int plot_w = px * n, top_h = 360, low_h = 160;
  Raster r(left + plot_w + right, top + top_h + gap + low_h + bottom);

  double hi = s_h;
  for (const auto& w : warps) hi = std::max({hi, w.surface_mm + s_h, w.woven_mm});
  const double step = nice_step(hi, 6);
  hi = std::ceil(hi / step) * step;
  auto X = [&](int j) { return left + j * px + px / 2; };  // j 0-based
  auto Y = [&](double mm) { return top + top_h - static_cast<int>(std::lround(mm / hi * top_h)); };
  const int low_top = top + top_h + gap;
  constexpr double kClip = 4.0;
  auto Yd = [&](double st) {
    const double v = std::clamp(st, -kClip, kClip);
    return low_top + low_h / 2 - static_cast<int>(std::lround(v / kClip * (low_h / 2)));
  };

  // Grids and tick labels.
  for (double v = 0; v <= hi + 1e-9; v += step) {
    r.fill(left, Y(v), plot_w, 1, kGrid);
    const std::string s = fmt::format("{:.0f}", v);
    draw_text(r, left - 6 - text_width(s), Y(v) - 5, s, kAxis);
  }
  for (int st = -4; st <= 4; st += 1) {
    r.fill(left, Yd(st), plot_w, 1, st == 0 ? kAxis : std::abs(st) == 1 ? kBand : kGrid);
    if (st % 2 == 0 || std::abs(st) == 1) {
      const std::string s = st > 0 ? fmt::format("+{}", st) : fmt::format("{}", st);
      draw_text(r, left - 6 - text_width(s), Yd(st) - 5, s, kAxis);
    }
  }
  for (int j = 0; j < n; ++j)
    if ((j + 1) % 10 == 0 || j == 0) {
      const std::string s = fmt::format("{}", j + 1);
      r.fill(X(j), low_top + low_h, 1, 6, kAxis);
      draw_text(r, X(j) - text_width(s) / 2, low_top + low_h + 10, s, kAxis);
    }

  // The +-1 stitch band, the surface length, the woven length.
  for (int j = 0; j < n; ++j) {
    const auto& w = warps[static_cast<std::size_t>(j)];
    const int y0 = Y(w.surface_mm + s_h), y1 = Y(std::max(0.0, w.surface_mm - s_h));
    r.fill(left + j * px, y0, px, y1 - y0 + 1, kBand);
  }
  for (int j = 0; j + 1 < n; ++j)
    line(r, X(j), Y(warps[static_cast<std::size_t>(j)].surface_mm), X(j + 1),
         Y(warps[static_cast<std::size_t>(j) + 1].surface_mm), kSurface);
  const int dot = std::clamp(px - 1, 3, 6);
  for (int j = 0; j < n; ++j) {
    const auto& w = warps[static_cast<std::size_t>(j)];
    const double diff = (w.woven_mm - w.surface_mm) / s_h;
    const Rgb c = std::abs(diff) <= 1.0 + 1e-9 ? kGood : kBad;
    r.fill(X(j) - dot / 2, Y(w.woven_mm) - dot / 2, dot, dot, c);
    const int y = Yd(diff);
    r.fill(X(j) - dot / 2, std::min(y, Yd(0)), dot, std::abs(y - Yd(0)) + 1, c);
  }

  // Axis labels and units: the warps along the bottom, mm up the top panel, stitch heights up the
  // lower one, and each panel's title above it.
  draw_text(r, left + (plot_w - text_width("warp")) / 2, low_top + low_h + 28, "warp", kAxis);
  draw_text_up(r, 6, top + (top_h + text_width("length (mm)")) / 2, "length (mm)", kAxis);
  draw_text_up(r, 6, low_top + (low_h + text_width("stitches")) / 2, "stitches", kAxis);
  draw_text(r, left, top - 16, "length on the surface (line, band +-1 stitch) and woven (dots), mm", kAxis);
  draw_text(r, left, low_top - 16, fmt::format("woven - surface, in stitch heights of {:g} mm", s_h), kAxis);

  // Axes.
  r.fill(left - 1, top, 1, top_h + 1, kAxis);
  r.fill(left - 1, top + top_h, plot_w + 1, 1, kAxis);
  r.fill(left - 1, low_top, 1, low_h + 1, kAxis);
  return encode_png(r);
}

}  // namespace weave::wcode
