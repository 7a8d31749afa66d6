// LSP positions over UTF-8 text (UTF-16 code units, clamping) and incremental edits.
#include <catch2/catch.hpp>

#include "weave/lsp/text.hpp"

using weave::lsp::apply_change;
using weave::lsp::Lines;
using weave::lsp::offset_of;
using weave::lsp::Position;
using weave::lsp::position_of;

TEST_CASE("lsp text: UTF-16 code units map to UTF-8 bytes", "[lsp]") {
  // a (1 byte, 1 unit), é (2 bytes, 1 unit), 😀 (4 bytes, 2 units: a surrogate pair), b.
  const std::string text = "a\xC3\xA9\xF0\x9F\x98\x80" "b\nsecond";
  CHECK(offset_of(text, {0, 0}) == 0);
  CHECK(offset_of(text, {0, 1}) == 1);
  CHECK(offset_of(text, {0, 2}) == 3);
  CHECK(offset_of(text, {0, 4}) == 7);
  CHECK(offset_of(text, {0, 5}) == 8);  // the new line: the end of line 0
  CHECK(offset_of(text, {0, 3}) == 3);  // inside the surrogate pair: the emoji's start
  CHECK(position_of(text, 7) == Position{0, 4});
  CHECK(position_of(text, 9) == Position{1, 0});
  CHECK(position_of(text, 5) == Position{0, 2});  // inside the emoji's bytes: its start
}

TEST_CASE("lsp text: positions past a line or the text are clamped", "[lsp]") {
  const std::string text = "ab\ncd";
  CHECK(offset_of(text, {0, 99}) == 2);
  CHECK(offset_of(text, {5, 0}) == text.size());
  CHECK(offset_of(text, {-1, 3}) == 0);
  CHECK(position_of(text, 1000) == Position{1, 2});
  CHECK(Lines(text).end() == Position{1, 2});
}

TEST_CASE("lsp text: invalid UTF-8 counts one unit a byte", "[lsp]") {
  const std::string text = "\xFF\xC3x";  // a stray byte, a truncated sequence, then x
  CHECK(offset_of(text, {0, 2}) == 2);
  CHECK(position_of(text, 3) == Position{0, 3});
}

TEST_CASE("lsp text: a diagnostic's byte column becomes UTF-16", "[lsp]") {
  const std::string text = "# \xC3\xA9t\xC3\xA9\nwarp = coton";
  CHECK(Lines(text).position_of_column(1, 6) == Position{0, 4});  // byte column 6 = after "# ét"
  CHECK(Lines(text).position_of_column(2, 8) == Position{1, 7});
  CHECK(Lines(text).position_of_column(2, 99) == Position{1, 12});
}

TEST_CASE("lsp text: incremental changes insert, delete and replace across lines", "[lsp]") {
  std::string text = "piece a {\n  warp = coton\n}\n";
  apply_change(text, {{1, 9}, {1, 14}}, "cotton");
  CHECK(text == "piece a {\n  warp = cotton\n}\n");
  apply_change(text, {{0, 9}, {2, 0}}, "");  // delete across lines
  CHECK(text == "piece a {}\n");
  apply_change(text, {{0, 8}, {0, 8}}, "\n  weft = x\n");
  CHECK(text == "piece a \n  weft = x\n{}\n");
  apply_change(text, {{1, 5}, {0, 2}}, "!");  // end before start: an insertion at the start
  CHECK(text == "piece a \n  wef!t = x\n{}\n");
  std::string emoji = "\xF0\x9F\x98\x80x";
  apply_change(emoji, {{0, 2}, {0, 3}}, "y");
  CHECK(emoji == "\xF0\x9F\x98\x80y");
}
