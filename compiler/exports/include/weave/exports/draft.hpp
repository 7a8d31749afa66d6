// A W-code job as the exports see it: per pick the lifted and held warps, the shuttle, the materials.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "weave/wcode/map_image.hpp"
#include "weave/wcode/program.hpp"
#include "weave/wcode/weaving_map.hpp"

namespace weave::exports {

/// One woven pick (= W-code weaving row = one B/C/D row), 1-based in Draft::picks.
struct Pick {
  std::vector<std::uint8_t> lift;     ///< B: 1 = warp lifted, one entry per warp
  std::vector<std::uint8_t> release;  ///< C: stitch heights released (the row's C lines with the bit 1), 0 = held
  int shuttle = 0;                    ///< D: 0 left to right, 1 right to left
  std::string weft;                   ///< the weft material in force ("" unknown)
  std::optional<int> stitches;        ///< @row stitches=
  std::optional<double> length_mm;    ///< @row length_mm= (weft paid out)
  std::vector<std::string> inlays_after;  ///< materials laid in after this pick (@inlay before the next row)
  /// Where the machine stops before this pick, in file order: "lay in MATERIAL" per @inlay,
  /// the message of each @pause (the operator's list on the printed page).
  std::vector<std::string> pauses_before;
  bool short_row() const;             ///< some warp is held (a C bit is 0)
  /// How short the row is: held warps / (held warps + stitches) in [0, 1], 0 for a full row.
  /// Stitches from @row stitches=, else every warp not held counts.
  double shortness() const;
};

/// Everything the WIF, the jacquard image and the page read from one W-code program.
struct Draft {
  std::string piece;   ///< @job piece= (or the caller's fallback name)
  std::string source;  ///< @job source=
  int warps = 0;       ///< bits per B/C line
  std::vector<Pick> picks;
  std::vector<std::string> warp_materials;  ///< per warp, "" when the W-code names none
  std::optional<double> stitch_width_mm;    ///< @stitch width_mm=
  std::optional<double> stitch_height_mm;   ///< @stitch height_mm= (release per C bit)
  std::optional<double> pitch_mm;           ///< @machine pitch_mm=
  /// @inlay directives before the first row (laid in before pick 1).
  std::vector<std::string> inlays_before_first;

  const Pick& pick(int p) const { return picks[static_cast<std::size_t>(p - 1)]; }
  int pick_count() const { return static_cast<int>(picks.size()); }
  /// Releases of warp j (1-based) over the whole job (C bits set, over every C line).
  int releases(int warp) const;
  /// The weaving map the W-code encodes: C 0 -> blue, else B 1 -> magenta, else green, with the
  /// row's release count (WeavingMap::releases); shuttle from D.
  wcode::WeavingMap weaving_map() const;
};

/// The draft of a valid program (check_wcode/check_program passed: InternalError otherwise).
/// `fallback_piece` names it when the program has no @job piece=. O(statements x warps).
Draft draft_of(const wcode::Program& program, const std::string& fallback_piece = "job");

/// What the exports know of one thread material (from the recipe or a compile report).
struct Material {
  wcode::Rgb colour{200, 200, 200};
  bool stiff = false;          ///< a stiff functional thread (fibre, wire): drawn as a tube on the page
  double diameter_mm = 0;      ///< 0 = unknown
  std::string description;
};

/// Materials by name. A name the table does not know gets a stable colour of its own
/// (material_of), so hand-written W-code still draws each material apart.
using Materials = std::map<std::string, Material>;

/// The material `name` from `table`, or a made-up one: a colour hashed from the name,
/// stiff when the name says fibre, fiber or wire.
Material material_of(const Materials& table, const std::string& name);

/// "#rrggbb" -> colour; nullopt when `text` is not of that form.
std::optional<wcode::Rgb> parse_hex_colour(const std::string& text);

}  // namespace weave::exports
