// Tests of the knitting rules: one failing map per rule, with the rule, the paper's row/column and the file position.
#include <catch2/catch.hpp>

#include <random>

#include <fmt/core.h>

#include "random_map.hpp"
#include "weave/wcode/knit_rules.hpp"

using namespace weave::wcode;
using weave::diag::SourceFile;

namespace {

KnitFile parse(const std::string& text) { return parse_knit(std::make_shared<const SourceFile>("r.knit", text)); }

struct Expect {
  KnitRule rule;
  int row, col, line;
};

// Checks that `text` breaks exactly the listed rules at the listed places, in that order.
void expect_violations(const std::string& text, const std::vector<Expect>& want) {
  INFO(text);
  KnitFile k = parse(text);
  KnitCheck c = check_knit(k.map);
  REQUIRE(c.total == want.size());
  weave::diag::Diagnostics d = knit_diagnostics(c, k);
  REQUIRE(d.items().size() == want.size());
  for (std::size_t n = 0; n < want.size(); ++n) {
    CHECK(c.violations[n].rule == want[n].rule);
    CHECK(c.violations[n].row == want[n].row);
    CHECK(c.violations[n].col == want[n].col);
    CHECK(d.items()[n].where.line == want[n].line);
    CHECK(d.items()[n].where.column == want[n].col);
    CHECK_THAT(d.items()[n].message, Catch::StartsWith(std::string(spec(want[n].rule).name) + " ("));
    CHECK_THAT(d.items()[n].message, Catch::Contains(fmt::format("row {}", want[n].row)));
  }
}

}  // namespace

TEST_CASE("knit rules: the acceptance maps and a tiny map pass", "[knit][rules]") {
  for (const char* name : {"sample1", "sample2", "sample3"})
    CHECK(check_knit(load_knit(std::string(WEAVE_TEST_DATA_DIR) + "/acceptance/knit/" + name + ".knit").map).ok());
  CHECK(check_knit(parse(">\n").map).ok());
}

TEST_CASE("knit rules: rule 1, a row without stitches", "[knit][rules]") {
  // Row 2 (file line 2) is all white; also a white gap in column 1 between rows 1 and 3.
  expect_violations(
      "<<\n..\n>>\n",
      {{KnitRule::one_direction, 2, 1, 2}, {KnitRule::white_gray, 2, 1, 2}, {KnitRule::white_gray, 2, 2, 2}});
}

TEST_CASE("knit rules: rule 1, a row with both directions", "[knit][rules]") {
  expect_violations("<<<\n>><\n", {{KnitRule::one_direction, 1, 3, 2}});
}

TEST_CASE("knit rules: rule 2, a gap inside a row", "[knit][rules]") {
  // Row 1 has stitches in columns 1 and 4 with gray 2-3 between them: one gap, at column 2.
  expect_violations(
      "<<<<\n>##>\n",
      {{KnitRule::contiguous, 1, 2, 2}, {KnitRule::white_gray, 1, 2, 2}, {KnitRule::white_gray, 1, 3, 2}});
}

TEST_CASE("knit rules: rule 3, two rows in the same direction", "[knit][rules]") {
  // Row 2 '>' starts at column 1, row 1 '>' ended at column 3: rule 4 breaks as well.
  expect_violations(">>>\n>>>\n", {{KnitRule::alternating, 2, 1, 1}, {KnitRule::neighbouring, 2, 1, 1}});
}

TEST_CASE("knit rules: rule 4, the next row starts too far away", "[knit][rules]") {
  // Row 1 '>' ends at column 2; row 2 '<' starts at its rightmost stitch, column 4.
  expect_violations("<<<<\n>>..\n", {{KnitRule::neighbouring, 2, 4, 1}});
  // Row 1 '<' ends at column 3 (its leftmost); row 2 '>' starts at column 1.
  expect_violations(">>>>\n..<<\n", {{KnitRule::neighbouring, 2, 1, 1}});
  // One column away in both senses is allowed.
  CHECK(check_knit(parse("<<<.\n>>..\n").map).ok());
  CHECK(check_knit(parse(".>>\n<<.\n").map).ok());
}

TEST_CASE("knit rules: white/gray rule, gray outside and white inside a column's stitches", "[knit][rules]") {
  // Column 3: gray below the column's only stitch (row 2).
  expect_violations("<<<\n>>#\n", {{KnitRule::white_gray, 1, 3, 2}});
  // Column 2 has no stitch at all: its gray cell is outside every span.
  expect_violations(">.\n<#\n>.\n", {{KnitRule::white_gray, 2, 2, 2}});
  // Column 1: white between the stitches of rows 1 and 3.
  expect_violations(">>\n.<\n>>\n", {{KnitRule::white_gray, 2, 1, 2}});
}

TEST_CASE("knit rules: messages read well", "[knit][rules]") {
  KnitFile k = parse("<<<<\n>>..\n");
  auto d = knit_diagnostics(check_knit(k.map), k);
  REQUIRE(d.items().size() == 1);
  CHECK(format(d.items()[0]) ==
        "r.knit:1:4: error: rule 4 (the last stitch of a row and the first stitch of the next are in the same or a "
        "neighbouring column): row 2 (from the bottom) starts at column 4 but row 1 below it ends at column 2, 2 "
        "columns away\n  <<<<\n     ^\n");
}

TEST_CASE("knit rules: a span of one row says 'row N', not 'rows N-N'", "[knit][rules]") {
  // Column 3's only stitch is in row 2; the gray cell below it is outside that one row.
  KnitFile one = parse("<<<\n>>#\n");
  auto d1 = knit_diagnostics(check_knit(one.map), one);
  REQUIRE(d1.items().size() == 1);
  CHECK_THAT(d1.items()[0].message,
             Catch::EndsWith("row 1, column 3 is gray '#' but lies below column 3's stitch in row 2; cells outside "
                             "that row must be white '.'"));
  CHECK_THAT(d1.items()[0].message, !Catch::Contains("rows 2-2"));
  // A real span keeps the range.
  KnitFile two = parse("<<.\n>>>\n<<#\n");
  auto d2 = knit_diagnostics(check_knit(two.map), two);
  REQUIRE(d2.items().size() == 1);
  CHECK_THAT(d2.items()[0].message, Catch::Contains("column 3's stitch in row 2; cells outside that row"));
  KnitFile three = parse(">>\n.<\n>>\n");
  auto d3 = knit_diagnostics(check_knit(three.map), three);
  REQUIRE(d3.items().size() == 1);
  CHECK_THAT(d3.items()[0].message, Catch::Contains("between column 1's stitches in rows 1-3;"));
  KnitFile gap = parse("<<#<\n>..>\n");
  auto dg = knit_diagnostics(check_knit(gap.map), gap);
  REQUIRE(dg.items().size() == 3);
  CHECK_THAT(dg.items()[0].message, Catch::Contains("has a gap at column 3 between"));
  CHECK_THAT(dg.items()[2].message, Catch::Contains("has a gap at columns 2-3 between"));
}

TEST_CASE("knit rules: all violations are counted, the first ones kept, in file order", "[knit][rules]") {
  std::string text;
  for (int i = 0; i < 40; ++i) text += ">>>\n";  // 39 x (rule 3 + rule 4)
  KnitFile k = parse(text);
  KnitCheck c = check_knit(k.map, 20);
  CHECK(c.total == 78);
  REQUIRE(c.violations.size() == 20);
  CHECK(c.violations.front().row == 40);
  CHECK(c.violations.back().row == 31);
  auto d = knit_diagnostics(c, k);
  CHECK(d.error_count() == 20);
  CHECK_THAT(d.items().back().message, Catch::Contains("58 more rule violations not shown (78 in all)"));
  CHECK_THROWS_AS(require_valid(k), weave::diag::UserError);
}

TEST_CASE("knit rules: every generated map is valid, and breaking one cell is caught", "[knit][rules][property]") {
  std::mt19937 rng(11);
  int caught = 0;
  for (int t = 0; t < 2000; ++t) {
    int rows = std::uniform_int_distribution<int>(1, 30)(rng);
    int cols = std::uniform_int_distribution<int>(1, 30)(rng);
    KnitMap k = weave::test::random_valid_map(rng, rows, cols, (t % 5) / 4.0);
    REQUIRE(check_knit(k).ok());
    // A stitch turned white or gray inside a row's run breaks rule 2 or rule 1 or the white/gray rule.
    int i = std::uniform_int_distribution<int>(1, rows)(rng);
    int j = std::uniform_int_distribution<int>(1, cols)(rng);
    if (!is_stitch(k.at(i, j))) continue;
    KnitMap bad = k;
    bad.set(i, j, Cell::white);
    KnitCheck c = check_knit(bad);
    // Removing the only stitch of a row, an inner stitch, or an end stitch that others depend on
    // must all be reported; removing an end stitch may legally give a shorter valid row.
    int left = j, right = j;
    while (left > 1 && is_stitch(k.at(i, left - 1))) --left;
    while (right < cols && is_stitch(k.at(i, right + 1))) ++right;
    if (left < j && j < right) {
      CHECK(!c.ok());
      ++caught;
    }
    if (left == right) CHECK(!c.ok());
  }
  CHECK(caught > 100);
}

TEST_CASE("knit rules: the rule table names the five rules", "[knit][rules]") {
  CHECK(spec(KnitRule::one_direction).name == "rule 1");
  CHECK(spec(KnitRule::neighbouring).name == "rule 4");
  CHECK(spec(KnitRule::white_gray).name == "white/gray rule");
  for (std::size_t n = 0; n < kKnitRules.size(); ++n) CHECK(static_cast<std::size_t>(kKnitRules[n].rule) == n);
}
