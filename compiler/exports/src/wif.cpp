// The WIF 1.1 writer: a liftplan draft with one shaft per warp, and private sections for holds and in-lays.
#include "weave/exports/wif.hpp"

#include <iterator>

#include <fmt/format.h>

#include "weave/diag/diagnostics.hpp"

namespace weave::exports {
namespace {

// WIF lengths are in centimetres (its units are decipoints, inches or centimetres).
std::string cm(double mm) { return fmt::format("{:g}", mm / 10.0); }

// A WIF value is the rest of the line: keep it on one line.
std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

template <typename Pred>
std::string warp_list(const std::vector<std::uint8_t>& bits, Pred pick) {
  std::string out;
  for (std::size_t j = 0; j < bits.size(); ++j)
    if (pick(bits[j])) fmt::format_to(std::back_inserter(out), "{}{}", out.empty() ? "" : ",", j + 1);
  return out;
}

}  // namespace

std::string write_wif(const Draft& d, const Materials& materials) {
  WEAVE_ASSERT(d.warps >= 1 && !d.picks.empty(), "a draft has warps and picks");
  // The colour table: every material in order of first use (warps, then wefts, then in-lays), then "none".
  std::vector<std::string> names;
  auto use = [&names](const std::string& n) {
    for (const auto& x : names)
      if (x == n) return;
    names.push_back(n);
  };
  for (const auto& m : d.warp_materials) use(m);
  for (const auto& p : d.picks) use(p.weft);
  auto index_of = [&names](const std::string& n) {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == n) return static_cast<int>(i) + 1;
    return 0;
  };
  auto colour_of = [&materials](const std::string& n) {
    return n.empty() ? wcode::Rgb{255, 255, 255} : material_of(materials, n).colour;
  };
  auto thickness = [&materials](const std::string& n) {
    return n.empty() ? 0.0 : material_of(materials, n).diameter_mm;
  };
  // The most common warp material is the [WARP] default.
  std::string warp_default = d.warp_materials.front();
  {
    int best = 0;
    for (const auto& m : d.warp_materials) {
      int n = 0;
      for (const auto& x : d.warp_materials) n += x == m;
      if (n > best) best = n, warp_default = m;
    }
  }
  const std::string& weft_default = d.picks.front().weft;
  const double spacing_w = d.stitch_width_mm.value_or(d.pitch_mm.value_or(wcode::kPrototypePitchMm));

  std::string o;
  auto line = [&o](const std::string& s) {
    o += s;
    o += '\n';
  };
  line("[WIF]");
  line("Version=1.1");
  line("Date=April 20, 1997");
  line("Developers=wif@mhsoft.com");
  line("Source Program=weave");
  line("Source Version=" WEAVE_VERSION);
  line("");
  line("[CONTENTS]");
  for (const char* s : {"COLOR PALETTE", "TEXT", "WEAVING", "WARP", "WEFT", "COLOR TABLE", "THREADING", "LIFTPLAN",
                        "WARP COLORS", "WEFT COLORS"})
    line(fmt::format("{}=true", s));
  line("");
  // A pick that releases a warp more than one stitch height (its row repeats C): WIF cannot say it.
  bool repeats_c = false;
  for (const Pick& p : d.picks)
    for (auto r : p.release) repeats_c = repeats_c || r > 1;
  line("[TEXT]");
  line("Title=" + one_line(d.piece));
  if (!d.source.empty()) line("Source=" + one_line(d.source));
  if (repeats_c)
    line("Notes=some picks release a warp more than one stitch height (the W-code repeats C); WIF has no place for "
         "that: [PRIVATE WEAVE RELEASES] lists them");
  line("");
  line("[WEAVING]");
  line(fmt::format("Shafts={}", d.warps));
  line(fmt::format("Treadles={}", d.warps));
  line("Rising Shed=true");
  line("");
  line("[WARP]");
  line(fmt::format("Threads={}", d.warps));
  line("Units=Centimeters");
  line("Spacing=" + cm(spacing_w));
  if (double t = thickness(warp_default); t > 0) line("Thickness=" + cm(t));
  line(fmt::format("Color={}", index_of(warp_default)));
  line("");
  line("[WEFT]");
  line(fmt::format("Threads={}", d.pick_count()));
  line("Units=Centimeters");
  if (d.stitch_height_mm) line("Spacing=" + cm(*d.stitch_height_mm));
  if (double t = thickness(weft_default); t > 0) line("Thickness=" + cm(t));
  line(fmt::format("Color={}", index_of(weft_default)));
  line("");
  line("[COLOR PALETTE]");
  line("Range=0,255");
  line(fmt::format("Entries={}", names.size()));
  line("");
  line("[COLOR TABLE]");
  for (std::size_t i = 0; i < names.size(); ++i) {
    const wcode::Rgb c = colour_of(names[i]);
    line(fmt::format("; {}", names[i].empty() ? "(no material named)" : one_line(names[i])));
    line(fmt::format("{}={},{},{}", i + 1, c.r, c.g, c.b));
  }
  line("");
  line("[THREADING]");
  for (int j = 1; j <= d.warps; ++j) line(fmt::format("{}={}", j, j));
  line("");
  line("[LIFTPLAN]");
  for (int p = 1; p <= d.pick_count(); ++p)
    if (std::string lifted = warp_list(d.pick(p).lift, [](auto b) { return b != 0; }); !lifted.empty())
      line(fmt::format("{}={}", p, lifted));
  line("");
  line("[WARP COLORS]");
  for (int j = 1; j <= d.warps; ++j) line(fmt::format("{}={}", j, index_of(d.warp_materials[static_cast<std::size_t>(j - 1)])));
  line("");
  line("[WEFT COLORS]");
  for (int p = 1; p <= d.pick_count(); ++p) line(fmt::format("{}={}", p, index_of(d.pick(p).weft)));
  line("");
  line("[PRIVATE WEAVE JOB]");
  line("; weave's W-code facts that WIF has no place for; lengths in millimetres");
  line("Piece=" + one_line(d.piece));
  if (!d.source.empty()) line("Source=" + one_line(d.source));
  if (d.stitch_width_mm) line(fmt::format("Stitch Width={:g}", *d.stitch_width_mm));
  if (d.stitch_height_mm) line(fmt::format("Stitch Height={:g}", *d.stitch_height_mm));
  line(fmt::format("Picks={}", d.pick_count()));
  line("");
  line("[PRIVATE WEAVE HELD]");
  line("; pick=warps held by their beams while it is woven; every other warp releases one stitch height");
  for (int p = 1; p <= d.pick_count(); ++p)
    if (std::string held = warp_list(d.pick(p).release, [](auto b) { return b == 0; }); !held.empty())
      line(fmt::format("{}={}", p, held));
  line("");
  if (repeats_c) {
    line("[PRIVATE WEAVE RELEASES]");
    line("; pick=warp:stitch heights, for each warp that pick releases more than once (its C lines)");
    for (int p = 1; p <= d.pick_count(); ++p) {
      std::string list;
      const auto& r = d.pick(p).release;
      for (std::size_t j = 0; j < r.size(); ++j)
        if (r[j] > 1) list += fmt::format("{}{}:{}", list.empty() ? "" : ",", j + 1, static_cast<int>(r[j]));
      if (!list.empty()) line(fmt::format("{}={}", p, list));
    }
    line("");
  }
  line("[PRIVATE WEAVE SHUTTLE]");
  line("; pick=shuttle direction: 0 left to right, 1 right to left");
  for (int p = 1; p <= d.pick_count(); ++p) line(fmt::format("{}={}", p, d.pick(p).shuttle));
  line("");
  line("[PRIVATE WEAVE INLAY]");
  line("; pick=material laid in by hand after that pick (0: before pick 1)");
  auto inlay_line = [&line](int p, const std::vector<std::string>& ms) {
    if (ms.empty()) return;
    std::string list;
    for (const auto& m : ms) {
      if (!list.empty()) list += ',';
      list += one_line(m);
    }
    line(fmt::format("{}={}", p, list));
  };
  inlay_line(0, d.inlays_before_first);
  for (int p = 1; p <= d.pick_count(); ++p) inlay_line(p, d.pick(p).inlays_after);
  return o;
}

}  // namespace weave::exports
