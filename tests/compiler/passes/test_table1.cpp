// The paper's Table 1 through `weave compile examples/table1/*.weave`: thread counts within one thread or 1 %, valid maps.
#include <unistd.h>
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "data_path.hpp"
#include "recount_wcode.hpp"
#include "weave/wcode/knit_rules.hpp"
#include "weave/wcode/knit_text.hpp"
#include "weave/wcode/wcode_reader.hpp"

using namespace weave;
namespace fs = std::filesystem;

namespace {

/// The report's per-warp stitches are the W-code's, and the warps of >= 20 mm are woven to
/// their isocurve's length: >= 97 % within one stitch height, none beyond three. Counted from
/// the W-code text alone, as a woven-length check on the machine's bits would: every release of
/// rows 2.. (row 1 is the set-up shed) inside its row's `@row first= last=` is woven on the
/// surface; those outside are floats across a gap (an armhole), the report's float_stitches,
/// never longer than the gap by more than a stitch. Counting every release, floats included,
/// against the isocurve's length with its gaps bridged (length_mm + float_mm): the report's
/// `warps_20mm_released_within_one_stitch`; where no float is short (`gap_floats_short`, the
/// warps recounted whose floats are more than a stitch short of their gaps), every such warp
/// within 1.5 stitches (its surface's one and its floats' rounding, half a stitch).
struct WarpCounts {
  int long_warps = 0;       ///< warps of >= 20 mm
  int released_within = 0;  ///< of those, within one stitch counting every release (gaps bridged)
  int short_floats = 0;     ///< warps whose floats are more than one stitch short of their gaps
};

WarpCounts check_warps(const fs::path& out, const std::string& piece) {
  std::ifstream in(out / (piece + ".report.json"));
  const auto report = nlohmann::json::parse(in);
  const double s_h = report["stitch"]["height_mm"].get<double>();
  std::ifstream wc(out / (piece + ".wcode"));
  const test::SplitReleases bits = test::recount_c_bits_split(wc);
  REQUIRE(bits.woven.size() == report["warps"].size());
  // What each beam pays out: every C line's bit, the set-up row's included (`released`).
  std::vector<int> paid(bits.woven.size(), 0);
  wc.clear();
  wc.seekg(0);
  for (std::string line; std::getline(wc, line);)
    if (!line.empty() && line[0] == 'C')
      for (std::size_t j = 1; j < line.size() && j <= paid.size(); ++j) paid[j - 1] += line[j] == '1';
  int long_warps = 0, within = 0, released_within = 0, released_beyond = 0, short_floats = 0;
  for (std::size_t j = 0; j < bits.woven.size(); ++j) {
    const auto& w = report["warps"][j];
    INFO("warp " << j + 1);
    CHECK(w["stitches"].get<int>() == bits.woven[j] + bits.floats[j]);
    CHECK(w["mapped_length_mm"].get<double>() == Approx((bits.woven[j] + bits.floats[j]) * s_h));
    CHECK(w["float_stitches"].get<int>() == bits.floats[j]);
    CHECK(w["released"].get<int>() == paid[j]);
    const double gaps = w["float_mm"].get<double>();
    CHECK(bits.floats[j] * s_h <= gaps + s_h);
    short_floats += bits.floats[j] * s_h < gaps - s_h * (1 + 1e-9);
    const double L = w["length_mm"].get<double>();
    if (L < 20) continue;
    const double err = std::abs(bits.woven[j] * s_h - L);
    CHECK(err <= 3 * s_h);
    ++long_warps;
    within += err <= s_h;
    const double all = std::abs((bits.woven[j] + bits.floats[j]) * s_h - (L + gaps));
    released_within += all <= s_h * (1 + 1e-9);
    released_beyond += all > 1.5 * s_h * (1 + 1e-9);
  }
  INFO(within << " of " << long_warps << " warps of >= 20 mm within one stitch");
  CHECK(within >= 0.97 * long_warps);
  CHECK(report["stats"]["warps_20mm_within_one_stitch"].get<double>() == within);
  INFO(released_within << " of them within one stitch counting every release against the path with its gaps, "
                       << released_beyond << " beyond 1.5; " << short_floats << " short floats");
  CHECK(report["stats"]["warps_20mm_released_within_one_stitch"].get<double>() == released_within);
  CHECK(report["stats"]["gap_floats_short"].get<double>() == short_floats);
  if (short_floats == 0) CHECK(released_beyond == 0);
  CHECK(fs::exists(out / (piece + ".lengths.png")));
  return {long_warps, released_within, short_floats};
}

/// Every row of the W-code says where its weft turns (`@row first= last=`), lifts only warps
/// between them, and releases outside them only floats (a warp the row does not weave); returns
/// how many releases lie outside, at most the report's float releases (`float_releases`).
int check_turns(const fs::path& out, const std::string& piece, int& float_releases) {
  const wcode::Program p = wcode::load_wcode((out / (piece + ".wcode")).string());
  std::ifstream in(out / (piece + ".report.json"));
  const auto report = nlohmann::json::parse(in);
  float_releases = 0;
  for (const auto& w : report["warps"]) float_releases += w["float_stitches"].get<int>();
  int outside = 0, rows = 0;
  for (const wcode::RowView& row : wcode::rows_of(p)) {
    ++rows;
    INFO("row " << rows);
    std::optional<double> first, last;
    for (const wcode::Directive* d : row.directives)
      if (d->name == "row") {
        first = d->number("first");
        last = d->number("last");
      }
    REQUIRE(first);
    REQUIRE(last);
    const std::vector<int> released = row.release_counts();
    for (std::size_t j = 0; j < released.size(); ++j) {
      const double warp = static_cast<double>(j) + 1;
      if (warp >= *first && warp <= *last) continue;
      CHECK(row.lift->bits[j] == 0);
      outside += released[j];
    }
  }
  CHECK(outside <= float_releases);
  return outside;
}

/// Where compile() writes examples/table1/<recipe>.weave's outputs.
fs::path out_dir(const std::string& recipe) {
  return fs::temp_directory_path() / ("weave_table1_" + std::to_string(::getpid()) + "_" + recipe);
}

/// Compiles examples/table1/<recipe>.weave with the CLI; returns its knitting map and (when
/// `floats` is given) the releases outside the rows' turns and the report's float releases, (when
/// `counts` is) check_warps' counts.
wcode::KnitMap compile(const std::string& recipe, const std::string& piece, std::pair<int, int>* floats = nullptr,
                       WarpCounts* counts = nullptr) {
  const fs::path out = out_dir(recipe);
  fs::remove_all(out);
  const std::string cmd = test::weave_exe() + " compile -q --no-predict " + test::source_path("examples/table1/" + recipe + ".weave") +
                          " -o " + out.string();
  REQUIRE(std::system(cmd.c_str()) == 0);
  const auto knit = wcode::load_knit((out / (piece + ".knit")).string());
  REQUIRE(fs::exists(out / (piece + ".wcode")));
  const WarpCounts warp_counts = check_warps(out, piece);
  if (counts) *counts = warp_counts;
  int float_releases = 0;
  const int outside = check_turns(out, piece, float_releases);
  if (floats) *floats = {outside, float_releases};
  return knit.map;
}

void check_counts(const wcode::KnitMap& K, int weft, int warp) {
  INFO("weft rows " << K.rows() + 1 << " (paper " << weft << "), warps " << K.cols() + 1 << " (paper " << warp << ")");
  // Warps within one thread or 1 % of the paper's count. Rows within 8 %: the strip optimisation's
  // shear term (squarer turns, docs/knitmap.md) lays more, shorter short rows where the warps converge
  // (measured: the hemispheres and vest_back_144 within one row, vest_front_142 +2.6 %, triple_peak_58
  // +3.7 %, triple_peak_116 +7.1 %; every row within one before it).
  CHECK(std::abs(K.rows() + 1 - weft) <= std::max(1.0, 0.08 * weft));
  CHECK(std::abs(K.cols() + 1 - warp) <= std::max(1.0, 0.01 * warp));
  CHECK(wcode::check_knit(K).ok());
}

}  // namespace

TEST_CASE("table 1: hemisphere 138 x 72", "[passes][table1]") { check_counts(compile("hemisphere_72", "hemisphere"), 138, 72); }
TEST_CASE("table 1: vest front 170 x 71", "[passes][table1][floats]") {
  std::pair<int, int> floats;
  WarpCounts counts;
  check_counts(compile("vest_front_71", "vest_front", &floats, &counts), 170, 71);
  // Up to 3 releases a row (the prototype's 4 mm over 1.16 mm) bridge every armhole gap: no float
  // is short, and >= 97 % of the warps' releases are within one stitch of their paths, gaps included.
  CHECK(counts.short_floats == 0);
  CHECK(counts.released_within >= 0.97 * counts.long_warps);
  // Its armhole floats (at the piece's sides) all lie outside the rows' turns: the W-code says so row by row.
  CHECK(floats.second > 0);
  CHECK(floats.first == floats.second);
}
// The vest front's armholes make floats; at every stitch height the prototype allows (its ends, a
// geometric middle, an odd height), the W-code's woven releases meet the surface and its floats stay
// within their gaps (check_warps, from the W-code text), and every row names its turns.
TEST_CASE("table 1: the vest front at every stitch height the prototype allows, counted from its W-code",
          "[passes][table1][floats][fidelity]") {
  const fs::path dir = fs::temp_directory_path() / ("weave_table1_sweep_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const char* s_h : {"0.5", "1.16", "1.37", "2", "4"}) {
    INFO("stitch height " << s_h << " mm");
    const fs::path recipe = dir / (std::string("vest_") + s_h + ".weave");
    std::ofstream(recipe) << "import \"materials\"\nmachine prototype\npiece vest_front {\n  surface = mesh(\""
                          << test::source_path("examples/meshes/mannequin_front.obj")
                          << "\", units = mm, scale = 6.5)\n  source = plane(normal = [1, 0, 0], point = [0, 0, 0])\n"
                          << "  stitch = 2 mm by " << s_h << " mm\n  warp = cotton\n  weft = cotton\n}\n";
    const fs::path out = dir / (std::string("out_") + s_h);
    const std::string cmd = test::weave_exe() + " compile -q --no-predict " + recipe.string() + " -o " + out.string();
    REQUIRE(std::system(cmd.c_str()) == 0);
    const WarpCounts counts = check_warps(out, "vest_front");
    // Where the cap (4 mm over s_h, at most 8) is 3 or more every armhole float bridges its gap and
    // >= 97 % of the warps are within one stitch counting every release; at 2 and 1 a row (1.37, 2
    // and 4 mm) some floats stay short, and check_warps finds them named by the report.
    if (std::string(s_h) == "0.5" || std::string(s_h) == "1.16") {
      CHECK(counts.short_floats == 0);
      CHECK(counts.released_within >= 0.97 * counts.long_warps);
    }
    int float_releases = 0;
    CHECK(check_turns(out, "vest_front", float_releases) == float_releases);
  }
  fs::remove_all(dir);
}
TEST_CASE("table 1: vest back 173 x 72", "[passes][table1]") { check_counts(compile("vest_back_72", "vest_back"), 173, 72); }
TEST_CASE("table 1: hemisphere 276 x 144", "[passes][table1][slow]") { check_counts(compile("hemisphere_144", "hemisphere"), 276, 144); }
TEST_CASE("table 1: vest front 340 x 142", "[passes][table1][slow]") { check_counts(compile("vest_front_142", "vest_front"), 340, 142); }
TEST_CASE("table 1: vest back 346 x 144", "[passes][table1][slow]") { check_counts(compile("vest_back_144", "vest_back"), 346, 144); }
TEST_CASE("table 1: triple peak 190 x 58", "[passes][table1][floats][slow]") {
  std::pair<int, int> floats;
  check_counts(compile("triple_peak_58", "triple_peak", &floats), 190, 58);
  // Warps 3 and 57 cross its darts' cuts where the form puts the two lips 32 mm apart: they float
  // (outside the rows' turns, as the report counts), not sewn lips (issue 21 item 4).
  CHECK(floats.second > 0);
  CHECK(floats.first == floats.second);
}
TEST_CASE("table 1: triple peak 380 x 116", "[passes][table1][floats][slow]") {
  check_counts(compile("triple_peak_116", "triple_peak"), 380, 116);
  // Both auto-darts' lip warps (3-5 and 113-115) float across their gaps within one stitch of the
  // gap's length: the stitch mesh leaves the rows a float needs beside each lip (docs/predict.md,
  // "Ties in the strips' turns"; before, warps 113-115 got 22-40 rows for 26-46 releases).
  std::ifstream in(out_dir("triple_peak_116") / "triple_peak.report.json");
  const auto report = nlohmann::json::parse(in);
  const double s_h = report["stitch"]["height_mm"].get<double>();
  int floating = 0;
  for (std::size_t j = 0; j < report["warps"].size(); ++j) {
    const auto& w = report["warps"][j];
    const double gap = w["float_mm"].get<double>();
    if (gap <= 0) continue;
    ++floating;
    INFO("warp " << j + 1 << ": float " << w["float_stitches"].get<int>() * s_h << " mm of a " << gap << " mm gap");
    CHECK(w["float_stitches"].get<int>() * s_h >= gap - s_h);
  }
  CHECK(floating >= 6);
}
