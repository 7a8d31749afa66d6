// Test helper: the checks every export is held to, against the W-code's own rows (read by weave::wcode, not weave::exports).
#pragma once

#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "ini_reader.hpp"
#include "png_decode.hpp"
#include "weave/wcode/program.hpp"

namespace weave::test {

/// The B, C and D rows of a valid program, straight from rows_of (release: per warp, the row's C lines with its bit 1).
struct Rows {
  std::vector<std::vector<std::uint8_t>> lift, release;
  std::vector<int> shuttle;
  int warps() const { return lift.empty() ? 0 : static_cast<int>(lift.front().size()); }
  int picks() const { return static_cast<int>(lift.size()); }
};

inline Rows rows_from(const wcode::Program& p) {
  Rows r;
  for (const auto& row : wcode::rows_of(p)) {
    r.lift.push_back(row.lift->bits);
    std::vector<std::uint8_t> counts;
    for (int n : row.release_counts()) counts.push_back(static_cast<std::uint8_t>(n));
    r.release.push_back(std::move(counts));
    r.shuttle.push_back(row.shuttle->direction);
  }
  return r;
}

inline std::vector<int> ones(const std::vector<std::uint8_t>& bits, bool want) {
  std::vector<int> out;
  for (std::size_t j = 0; j < bits.size(); ++j)
    if ((bits[j] != 0) == want) out.push_back(static_cast<int>(j) + 1);
  return out;
}

/// The WIF `text` describes the rows `r`: the required sections are there and listed,
/// one shaft per warp in a straight draw, the liftplan is the B rows, the private
/// sections are the C and D rows, and every thread has a colour in the table.
inline Ini check_wif(const std::string& text, const Rows& r) {
  const Ini ini = parse_ini(text);
  CHECK(ini.order.front() == "WIF");
  CHECK(ini.at("WIF", "Version") == "1.1");
  for (const char* s : {"WEAVING", "WARP", "WEFT", "THREADING", "LIFTPLAN", "COLOR PALETTE", "COLOR TABLE", "WARP COLORS",
                        "WEFT COLORS", "TEXT"}) {
    INFO(s);
    CHECK(ini.has(s));
    CHECK(ini.at("CONTENTS", s) == "true");
  }
  for (const auto& [key, value] : ini.sections.at("CONTENTS")) {
    INFO("CONTENTS lists " << key);
    CHECK(ini.has(key));
    CHECK(value == "true");
  }
  const int W = r.warps(), R = r.picks();
  CHECK(ini.at("WEAVING", "Shafts") == std::to_string(W));
  CHECK(ini.at("WEAVING", "Rising Shed") == "true");
  CHECK(!ini.at("WEAVING", "Treadles").empty());
  CHECK(ini.at("WARP", "Threads") == std::to_string(W));
  CHECK(ini.at("WEFT", "Threads") == std::to_string(R));
  CHECK(ini.at("WARP", "Units") == "Centimeters");
  CHECK(std::stod(ini.at("WARP", "Spacing")) > 0);
  REQUIRE(ini.sections.at("THREADING").size() == static_cast<std::size_t>(W));
  for (int j = 1; j <= W; ++j) CHECK(int_list(ini.at("THREADING", std::to_string(j))) == std::vector<int>{j});
  // The liftplan: pick p lifts exactly B row p's warps (a pick lifting none may be left out).
  for (const auto& [key, value] : ini.sections.at("LIFTPLAN")) {
    const int p = std::stoi(key);
    CHECK(p >= 1);
    CHECK(p <= R);
  }
  for (int p = 1; p <= R; ++p) {
    INFO("pick " << p);
    const std::string* v = ini.get("LIFTPLAN", std::to_string(p));
    const std::vector<int> lifted = v ? int_list(*v) : std::vector<int>{};
    CHECK(lifted == ones(r.lift[static_cast<std::size_t>(p - 1)], true));
    const std::string* held = ini.get("PRIVATE WEAVE HELD", std::to_string(p));
    CHECK((held ? int_list(*held) : std::vector<int>{}) == ones(r.release[static_cast<std::size_t>(p - 1)], false));
    CHECK(ini.at("PRIVATE WEAVE SHUTTLE", std::to_string(p)) == std::to_string(r.shuttle[static_cast<std::size_t>(p - 1)]));
    const int c = std::stoi(ini.at("WEFT COLORS", std::to_string(p)));
    CHECK(ini.get("COLOR TABLE", std::to_string(c)) != nullptr);
  }
  const int entries = std::stoi(ini.at("COLOR PALETTE", "Entries"));
  CHECK(ini.sections.at("COLOR TABLE").size() == static_cast<std::size_t>(entries));
  CHECK(ini.at("COLOR PALETTE", "Range") == "0,255");
  for (int j = 1; j <= W; ++j) {
    const int c = std::stoi(ini.at("WARP COLORS", std::to_string(j)));
    CHECK(c >= 1);
    CHECK(c <= entries);
  }
  for (const auto& [key, value] : ini.sections.at("COLOR TABLE")) {
    const auto rgb = int_list(value);
    REQUIRE(rgb.size() == 3);
    for (int v : rgb) CHECK(v <= 255);
  }
  return ini;
}

/// The jacquard PNG `bytes` is the B rows of `r`: 1-bit gray, warps x picks, black = lifted, pick 1 at the bottom.
inline void check_jacquard(const std::string& bytes, const Rows& r) {
  const Decoded d = decode_png(bytes, false);
  CHECK(d.bit_depth == 1);
  CHECK(d.colour_type == 0);  // grayscale
  REQUIRE(d.width == r.warps());
  REQUIRE(d.height == r.picks());
  long wrong = 0;
  for (int p = 1; p <= r.picks(); ++p)
    for (int j = 1; j <= r.warps(); ++j) {
      const bool black = d.at(j - 1, r.picks() - p) == 0;
      const bool white = d.at(j - 1, r.picks() - p) == 255;
      wrong += !(black || white) || black != (r.lift[static_cast<std::size_t>(p - 1)][static_cast<std::size_t>(j - 1)] != 0);
    }
  CHECK(wrong == 0);
}

}  // namespace weave::test
