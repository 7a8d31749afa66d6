// The W-code instruction set, declared once: the writer, reader, validator, printer and runtime all use this table.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace weave::wcode {

/// The paper's five commands (Sec. 4.2), in the order a row uses them: a row is B, then one or
/// more C (each releases one stitch height of the warps whose bit is 1), then D.
enum class Op : std::uint8_t { init, lift, release, shuttle, end };

/// What follows the command letter on its line.
enum class Payload : std::uint8_t {
  none,       ///< nothing (A, E)
  warp_bits,  ///< one '0'/'1' per warp thread, warp 1 first (B, C)
  direction,  ///< a single '0' (left to right) or '1' (right to left) (D)
};

struct OpSpec {
  Op op;
  char letter;
  std::string_view name;
  Payload payload;
  std::string_view summary;
};

inline constexpr std::array<OpSpec, 5> kOps{{
    {Op::init, 'A', "init", Payload::none, "reset and home the machine for a new job"},
    {Op::lift, 'B', "lift", Payload::warp_bits, "jacquard: lift the warps whose bit is 1, drop the others"},
    {Op::release, 'C', "release", Payload::warp_bits,
     "warp beams: release one stitch height of the warps whose bit is 1; 0 holds; a row may repeat C to release "
     "more"},
    {Op::shuttle, 'D', "shuttle", Payload::direction,
     "weave one row: D0 shuttle left to right, D1 right to left"},
    {Op::end, 'E', "end", Payload::none, "park the machine and end the job"},
}};

/// The most C lines one row may have, so the most stitch heights one warp pays out in one row;
/// the machine's stitch height maximum bounds it further: C lines x s_h <= height_max_mm (docs/wcode.md).
inline constexpr int kMaxReleasesPerRow = 8;

/// The beams' limit on a row that repeats C: n C lines release n x `stitch_height_mm`, and above
/// `height_max_mm` a row the release loses the tension. One C line is never refused here (s_h alone
/// is the @stitch range's check). The W-code check, the dry run's plan and the compiler's floats all
/// judge by these two, so that what the compiler writes the check and the runtime accept.
constexpr bool releases_exceed(int c_lines, double stitch_height_mm, double height_max_mm) {
  return c_lines > 1 && c_lines * stitch_height_mm > height_max_mm + 1e-9;
}

/// The most C lines a row may have at this stitch height: the most n with n x s_h <= height_max_mm
/// + 1e-9 mm (a tolerance on the length, not the ratio: 2 x 2.00000000075 mm is past 4 mm), before
/// kMaxReleasesPerRow; 0 when s_h alone is beyond the maximum. Precondition: stitch_height_mm > 0.
inline int releases_fitting(double stitch_height_mm, double height_max_mm) {
  const double n = (height_max_mm + 1e-9) / stitch_height_mm;
  return n >= kMaxReleasesPerRow ? kMaxReleasesPerRow : n < 0 ? 0 : static_cast<int>(n);
}

constexpr const OpSpec& spec(Op op) { return kOps[static_cast<std::size_t>(op)]; }

/// The command for a line's first character, or nullptr when it is not one of A-E.
constexpr const OpSpec* find_op(char letter) {
  for (const auto& s : kOps)
    if (s.letter == letter) return &s;
  return nullptr;
}

}  // namespace weave::wcode

namespace weave::wcode {

/// What a directive value must look like (checked by the reader).
enum class ValueKind : std::uint8_t {
  text,       ///< any text (written "quoted" when it has blanks, quotes, '=' or ';')
  positive,   ///< a whole number >= 1
  natural,    ///< a whole number >= 0
  length_mm,  ///< a decimal number >= 0 (millimetres)
};

/// One key of a directive and the kind of its value.
struct DirectiveKey {
  std::string_view name;
  ValueKind kind = ValueKind::text;
};

/// The most keys a directive has (@timing's seven).
inline constexpr std::size_t kMaxDirectiveKeys = 7;

/// Extended W-code annotations: lines `@name key=value ...`. A strict machine skips
/// every line that does not start with A-E, so these never change what it does.
/// The runtime honours the ones marked `runtime`. Each directive lists its keys, in the
/// order the writer puts them: the reader checks values by them, the runtime reads them
/// through Directive's typed accessors.
struct DirectiveSpec {
  std::string_view name;
  bool runtime;  ///< the runtime acts on it (others are metadata)
  std::string_view summary;
  std::array<DirectiveKey, kMaxDirectiveKeys> key_slots{};  ///< the keys, then empty slots

  /// The directive's keys in the writer's order.
  constexpr std::span<const DirectiveKey> keys() const {
    std::size_t n = 0;
    while (n < key_slots.size() && !key_slots[n].name.empty()) ++n;
    return {key_slots.data(), n};
  }
  /// The key called `key`, or nullptr when the directive has none such.
  constexpr const DirectiveKey* find_key(std::string_view key) const {
    for (const auto& k : keys())
      if (k.name == key) return &k;
    return nullptr;
  }
};

inline constexpr std::array<DirectiveSpec, 10> kDirectives{{
    {"wcode", false, "format version of the extended W-code (first line)", {{{"version", ValueKind::positive}}}},
    {"job", false, "the piece's name and the recipe or chart it came from",
     {{{"piece", ValueKind::text}, {"source", ValueKind::text}}}},
    {"machine", true, "the machine profile the job was compiled for",
     {{{"name", ValueKind::text},
       {"warps", ValueKind::positive},
       {"pitch_mm", ValueKind::length_mm},
       {"height_min_mm", ValueKind::length_mm},
       {"height_max_mm", ValueKind::length_mm}}}},
    {"stitch", true, "stitch width (reed pitch) and height (release per C bit)",
     {{{"width_mm", ValueKind::length_mm}, {"height_mm", ValueKind::length_mm}}}},
    {"warp", false, "material of one warp thread (1-based index)",
     {{{"index", ValueKind::positive}, {"material", ValueKind::text}}}},
    {"weft", false, "the weft material from here on", {{{"material", ValueKind::text}}}},
    {"row", false, "annotates the next B/C/D row: weft length, stitch count, the warps its weft turns at",
     {{{"index", ValueKind::positive},
       {"length_mm", ValueKind::length_mm},
       {"stitches", ValueKind::natural},
       {"first", ValueKind::positive},
       {"last", ValueKind::positive}}}},
    {"inlay", true, "pause before the next row so the operator lays in a thread", {{{"material", ValueKind::text}}}},
    {"pause", true, "pause before the next row and show the message to the operator", {{{"message", ValueKind::text}}}},
    {"timing", true, "the machine's per-motion durations (whole ms; release per mm of stitch height) for time estimates",
     {{{"init_ms", ValueKind::natural},
       {"lift_ms", ValueKind::natural},
       {"release_ms_per_mm", ValueKind::natural},
       {"shuttle_ms", ValueKind::natural},
       {"beat_ms", ValueKind::natural},
       {"end_ms", ValueKind::natural},
       {"inlay_ms", ValueKind::natural}}}},
}};

constexpr const DirectiveSpec* find_directive(std::string_view name) {
  for (const auto& d : kDirectives)
    if (d.name == name) return &d;
  return nullptr;
}

/// Key `key` of directive `directive`, or nullptr when either is unknown.
constexpr const DirectiveKey* find_directive_key(std::string_view directive, std::string_view key) {
  const DirectiveSpec* d = find_directive(directive);
  return d ? d->find_key(key) : nullptr;
}

/// The keys of directive `name` in table order, joined by `sep` ("" when it has none).
inline std::string directive_key_list(std::string_view name, std::string_view sep) {
  std::string out;
  if (const DirectiveSpec* d = find_directive(name))
    for (const auto& k : d->keys()) {
      if (!out.empty()) out += sep;
      out += k.name;
    }
  return out;
}

/// The extended W-code version this build writes and reads (`@wcode version=1`).
inline constexpr int kWcodeVersion = 1;

/// Warps of the paper's prototype machine (Sec. 3: 100 warps at 2 mm), the default width limit.
inline constexpr int kPrototypeWarps = 100;
inline constexpr double kPrototypePitchMm = 2.0;

}  // namespace weave::wcode
