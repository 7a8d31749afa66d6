// Value types shared by every HAL capability: warp selections, positions, sides.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace weave::hal {

/// One 0/1 per warp thread, warp 1 first (the B/C payload of W-code). A selection
/// shorter than the machine leaves the remaining warps unselected.
using WarpBits = std::vector<std::uint8_t>;

/// "0101..." for messages and logs.
std::string bits_text(const WarpBits& bits);
/// Number of selected (1) entries.
int count_selected(const WarpBits& bits);

/// Height of the jacquard's lifting platform (paper Sec. 3.1). `down` is the level
/// where hooks can hang over the knives; `up` lifts the caught hooks and forms the shed.
enum class Platform : std::uint8_t { up, down };

/// The reed's three stops along the warps (Sec. 3.3), from the heddle board towards
/// the fabric: near the heddles (its rest position, "back"), the middle position just
/// past the limiters, and under the fabric clamp (beat-up).
enum class ReedPos : std::uint8_t { near_heddle, middle, under_clamp };

/// A side of the loom. The shuttle rests on one side; D0 carries it left to right.
enum class Side : std::uint8_t { left, right };

std::string_view name(Platform p);
std::string_view name(ReedPos p);
std::string_view name(Side s);
constexpr Side opposite(Side s) { return s == Side::left ? Side::right : Side::left; }

}  // namespace weave::hal
