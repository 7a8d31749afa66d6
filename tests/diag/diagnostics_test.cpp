// Tests of the shared diagnostic format.
#include <catch2/catch.hpp>

#include "weave/diag/diagnostics.hpp"

using namespace weave::diag;

TEST_CASE("diagnostics: file:line:col, source line and caret", "[diag]") {
  SourceFile src("r.weave", "piece a {\n  stitch = 2 by 1 mm\n}\n");
  auto d = Diagnostic::at(Severity::error, src, 2, 12, "a length needs a unit");
  CHECK(format(d) == "r.weave:2:12: error: a length needs a unit\n"
                     "    stitch = 2 by 1 mm\n"
                     "             ^\n");
}

TEST_CASE("diagnostics: line without column and binary bytes", "[diag]") {
  SourceFile src("x.wcode", std::string("A\n\x01\x02Z\n", 6));
  auto d = Diagnostic::at(Severity::error, src, 2, 0, "unknown command");
  CHECK(format(d) == "x.wcode:2: error: unknown command\n  \\x01\\x02Z\n");
  Diagnostics ds;
  ds.error(src, 1, 1, "one");
  ds.warning(src, 2, 1, "two");
  CHECK(ds.error_count() == 1);
  CHECK(ds.has_errors());
}

TEST_CASE("diagnostics: positions from offsets", "[diag]") {
  SourceFile src("f", "ab\ncd\n\nx");
  CHECK(src.line_count() == 4);
  CHECK(src.position(0) == std::pair{1, 1});
  CHECK(src.position(4) == std::pair{2, 2});
  CHECK(src.position(7) == std::pair{4, 1});
  CHECK(src.line(4) == "x");
  CHECK(src.line(5).empty());
}

TEST_CASE("diagnostics: invalid UTF-8 shown escaped, caret counts characters", "[diag]") {
  SourceFile src("g.wcode", std::string("A\xff\xfe" "B\n"));
  auto d = Diagnostic::at(Severity::error, src, 1, 4, "bad");
  CHECK(format(d) == "g.wcode:1:4: error: bad\n  A\\xff\\xfeB\n           ^\n");
  SourceFile utf("u.weave", "x = \"\xc3\xa9t\xc3\xa9\" !\n");
  auto e = Diagnostic::at(Severity::error, utf, 1, 13, "here");
  CHECK(format(e) == "u.weave:1:13: error: here\n  x = \"\xc3\xa9t\xc3\xa9\" !\n            ^\n");
}
