// Tests of the W-code writer, reader and validator: forms, round trips, and one refused example per rule.
#include <catch2/catch.hpp>

#include <sstream>

#include "weave/wcode/knit_text.hpp"
#include "weave/wcode/make_program.hpp"
#include "weave/wcode/wcode_reader.hpp"
#include "weave/wcode/wcode_writer.hpp"

using namespace weave::wcode;
using weave::diag::Severity;
using weave::diag::SourceFile;

namespace {

CheckResult check(const std::string& text, CheckOptions opt = {}) {
  return check_wcode(SourceFile("w.wcode", text), opt);
}

WeavingMap weaving(const std::string& knit_text) {
  return build_weaving_map(parse_knit(std::make_shared<const SourceFile>("t.knit", knit_text)).map);
}

// Lines of `text` that start with A-E: what a strict machine executes.
std::string only_commands(const std::string& text) {
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line))
    if (!line.empty() && find_op(line[0])) out += line + "\n";
  return out;
}

// The one error `text` must produce: its line, column and a piece of its message.
void refuses(const std::string& text, int line, int col, const std::string& says, CheckOptions opt = {}) {
  INFO(text);
  CheckResult r = check(text, opt);
  REQUIRE(r.diagnostics.error_count() == 1);
  const auto& d = *std::find_if(r.diagnostics.items().begin(), r.diagnostics.items().end(),
                                [](const auto& x) { return x.severity == Severity::error; });
  CHECK(d.where.file == "w.wcode");
  CHECK(d.where.line == line);
  CHECK(d.where.column == col);
  CHECK_THAT(d.message, Catch::Contains(says));
  CHECK_THROWS_AS(read_wcode(SourceFile("w.wcode", text), opt), weave::diag::UserError);
}

const std::string kTiny = "A\nB01\nC11\nD1\nB10\nC11\nD0\nE\n";

}  // namespace

TEST_CASE("wcode: the extended form with every directive, for a 1x1 map", "[wcode][writer]") {
  JobInfo job;
  job.piece = "tiny cap";
  job.source = "examples/cap.weave";
  job.machine_warps = 100;
  job.stitch_width_mm = 2;
  job.stitch_height_mm = 1.5;
  job.warp_materials = {"cotton", ""};
  job.weft_material = "wool \"blue\"";
  job.row_weft_length_mm = {4, 4.25};
  job.row_turns = {{1, 2}, {2, 2}};
  job.inlays = {{1, "copper wire"}};
  job.comments = {"compiled by a test"};
  job.header_directives = {Directive{"timing", {{"lift_ms", "120"}}, 0}};
  Program p = make_program(weaving(">\n"), job);
  const std::string text = write_wcode(p);
  CHECK(text ==
        "@wcode version=1\n"
        "; compiled by a test\n"
        "@job piece=\"tiny cap\" source=examples/cap.weave\n"
        "@machine name=prototype warps=100 pitch_mm=2\n"
        "@timing lift_ms=120\n"
        "@stitch width_mm=2 height_mm=1.5\n"
        "@warp index=1 material=cotton\n"
        "@weft material=\"wool \\\"blue\\\"\"\n"
        "; weaving map: 2 rows x 2 warps (knitting map 1 x 1)\n"
        "A\n"
        "@row index=1 length_mm=4 stitches=1 first=1 last=2\n"
        "B01\nC11\nD1\n"
        "@inlay material=\"copper wire\"\n"
        "@row index=2 length_mm=4.25 stitches=1 first=2 last=2\n"
        "B10\nC11\nD0\n"
        "E\n");
  // Dropping every line that does not start with A-E gives the strict form byte for byte.
  CHECK(only_commands(text) == kTiny);
  CHECK(write_strict(p) == kTiny);
  CHECK(write_wcode(lower_to_strict(p)) == kTiny);
  CHECK(check(text).ok());
}

TEST_CASE("wcode: extended write/read/write is lossless, and the reader keeps directives", "[wcode][reader]") {
  JobInfo job;
  job.piece = "a \\ b = c; d";
  job.weft_material = "";
  job.comments = {"two\nlines", ""};
  job.inlays = {{0, "x"}};
  Program p = make_program(weaving("<<\n>>\n"), job);
  const std::string once = write_wcode(p);
  CheckResult r = check(once);
  REQUIRE(r.ok());
  CHECK(write_wcode(r.program) == once);
  CHECK(write_strict(r.program) == write_strict(p));
  const auto* job_line = std::get_if<Directive>(&r.program.statements[4]);
  REQUIRE(job_line);
  CHECK(job_line->name == "job");
  CHECK(job_line->get("piece", "") == "a \\ b = c; d");
  CHECK(job_line->line == 5);
  CHECK(r.summary.rows == 3);
  CHECK(r.summary.warps == 3);
  CHECK(r.summary.machine_warps == 100);
}

TEST_CASE("wcode: value quoting", "[wcode][writer]") {
  CHECK(quote_value("cotton") == "cotton");
  CHECK(quote_value("") == "\"\"");
  CHECK(quote_value("a b") == "\"a b\"");
  CHECK(quote_value("k=v") == "\"k=v\"");
  CHECK(quote_value("say \"hi\"\n") == "\"say \\\"hi\\\"\\n\"");
  Directive d{"pause", {{"message", "tab\there; \\done"}}, 0};
  const std::string line = format_statement(d);
  CheckResult r = check("A\n" + line + "\nB01\nC11\nD0\nE\n");
  REQUIRE(r.ok());
  CHECK(std::get<Directive>(r.program.statements[1]).args[0].second == "tab\there; \\done");
}

TEST_CASE("wcode check: valid inputs", "[wcode][check]") {
  CHECK(check(kTiny).ok());
  CHECK(check("A\r\nB01\r\nC11\r\nD1\r\nE\r\n").ok());
  CHECK(check("; header\n\n@wcode version=1\nA\n; row\nB01\n@row index=1\nC11\nD0\nE\n; trailer\n\n").ok());
  CHECK(check("A\nB01\nC11\nD0\nE").ok());    // no final newline
  CHECK(check("A\nB00\nC00\nD0\nE\n").ok());  // held warps stay down: blue
}

TEST_CASE("wcode check: unknown directives and keys are warnings", "[wcode][check]") {
  CheckResult r = check("@colour name=red\nA\n@row index=1 speed=3\nB01\nC11\nD0\nE\n");
  CHECK(r.ok());
  REQUIRE(r.diagnostics.items().size() == 2);
  CHECK(r.diagnostics.items()[0].severity == Severity::warning);
  CHECK(r.diagnostics.items()[0].where.line == 1);
  CHECK_THAT(r.diagnostics.items()[0].message, Catch::Contains("unknown directive @colour"));
  CHECK(r.diagnostics.items()[1].where.line == 3);
  CHECK(r.diagnostics.items()[1].where.column == 14);
  CHECK_THAT(r.diagnostics.items()[1].message, Catch::Contains("unknown key 'speed'"));
}

TEST_CASE("wcode check: one refused example per rule", "[wcode][check]") {
  refuses("", 1, 0, "empty file");
  refuses("; only a comment\n", 1, 0, "no commands");
  refuses(std::string("A\nB0\x00\x01\n", 8), 2, 3, "not a text file (byte 0x00");
  refuses("B01\nC11\nD0\nE\n", 1, 1, "starts with A");
  refuses("A\nB01\nC11\nD0\n", 4, 0, "does not end with E");
  refuses("A\nB01\nC11\nD0\nE\nB01\n", 6, 1, "after E");
  refuses("A\nB01\nC11\nD0\nE\n@pause message=x\n", 6, 1, "after E");
  refuses("A\nA\nB01\nC11\nD0\nE\n", 2, 1, "second A");
  refuses("A\nB01\nD0\nE\n", 3, 1, "expected C");
  refuses("A\nC11\nD0\nB01\nC11\nD1\nE\n", 2, 1, "C without a B");
  refuses("A\nB01\nC11\nB01\nC11\nD0\nE\n", 4, 1, "expected D");
  refuses("A\nB01\nC11\nE\n", 4, 1, "D is missing");
  refuses("A\nE\n", 2, 1, "at least one row");
  refuses("A\nB0121\nC1111\nD0\nE\n", 2, 4, "'2' in the bits of B");
  refuses("A\nB01\nC1 1\nD0\nE\n", 3, 3, "no blanks");
  refuses("A\nB\nC11\nD0\nE\n", 2, 2, "one bit 0/1 per warp");
  refuses("A\nB01\nC111\nD0\nE\n", 3, 4, "C has 3 bits but the B at line 2 has 2");
  refuses("A\nB01\nC11\nD0\nB1\nC11\nD1\nE\n", 5, 3, "B has 1 bit but");
  refuses("A\nB01\nC11\nD0\nB10\nC11\nD0\nE\n", 7, 2, "D0 repeats the direction of the previous row (line 4)");
  refuses("A\nB01\nC11\nD2\nE\n", 4, 2, "D0 (left to right) or D1");
  refuses("A\nB01\nC11\nD01\nE\n", 4, 3, "D0 (left to right) or D1");
  refuses("A1\nB01\nC11\nD0\nE\n", 1, 2, "takes nothing");
  refuses("A\nB0110\nC1010\nD0\nE\n", 3, 3, "warp 2 lifted by the B at line 2 but held here");
  refuses("A\nX\nB01\nC11\nD0\nE\n", 2, 1, "unknown command 'X'");
  refuses("A\nb01\nB01\nC11\nD0\nE\n", 2, 1, "commands are upper case: 'B'");
  refuses("A\n B01\nB01\nC11\nD0\nE\n", 2, 1, "column 1");
  refuses("@wcode version=2\nA\nB01\nC11\nD0\nE\n", 1, 16, "version 2 is not supported");
  refuses("@machine warps=many\nA\nB01\nC11\nD0\nE\n", 1, 16, "whole number >= 1");
  refuses("@row length_mm=-1\nA\nB01\nC11\nD0\nE\n", 1, 16, "length in millimetres");
  refuses("A\n@row index=1 first=3 last=2\nB0000\nC1111\nD0\nE\n", 2, 22, "last=2 is left of first=3");
  refuses("A\n@row index=1 first=1 last=5\nB0000\nC1111\nD0\nE\n", 2, 22, "last=5 names a warp beyond the 4");
  refuses("A\n@row index=1 first=2\nB0000\nC1111\nD0\nE\n", 2, 14, "gives first= without last=");
  refuses("A\n@row index=1 last=2\nB0000\nC1111\nD0\nE\n", 2, 14, "gives last= without first=");
  refuses("A\n@row index=1 first=0 last=2\nB0000\nC1111\nD0\nE\n", 2, 20, "whole number >= 1");
  refuses("@job piece=\"open\nA\nB01\nC11\nD0\nE\n", 1, 12, "unterminated");
  refuses("@job piece\nA\nB01\nC11\nD0\nE\n", 1, 11, "expected key=value");
  refuses("@job piece=a piece=b\nA\nB01\nC11\nD0\nE\n", 1, 14, "given twice");
  refuses("@Job\nA\nB01\nC11\nD0\nE\n", 1, 2, "lower-case name");
  refuses("@machine warps=2\n@machine warps=3\nA\nB01\nC11\nD0\nE\n", 2, 0, "one job runs on one machine");
}

TEST_CASE("wcode check: width within the machine", "[wcode][check]") {
  auto program = [](int warps, const std::string& head) {
    std::string b(static_cast<std::size_t>(warps), '0'), c(static_cast<std::size_t>(warps), '1');
    return head + "A\nB" + b + "\nC" + c + "\nD0\nE\n";
  };
  CHECK(check(program(100, "")).ok());
  refuses(program(101, ""), 2, 102, "drives 101 warps but the machine has 100 (limit from the prototype's default)");
  CHECK(check(program(101, "@machine warps=144\n")).ok());
  CheckOptions narrow;
  narrow.machine_warps = 50;
  refuses(program(51, "@machine warps=144\n"), 3, 52, "limit from --machine-warps", narrow);
  refuses(program(20, "@machine warps=10\n"), 3, 12, "limit from @machine at line 1");
  CheckOptions wide;
  wide.machine_warps = 144;
  CHECK(check(program(101, ""), wide).ok());
}

TEST_CASE("wcode check: all errors are reported, bounded, in line order", "[wcode][check]") {
  std::string text = "A\n";
  for (int i = 0; i < 30; ++i) text += "B0x\nC11\nD" + std::to_string(i % 2) + "\n";
  text += "Q\n";  // no E: the structural error comes after 30 reader errors
  CheckResult r = check(text);
  CHECK(r.diagnostics.error_count() == 20);
  CHECK(r.diagnostics.items()[0].where.line == 2);
  CHECK(r.diagnostics.items()[19].where.line == 2 + 3 * 19);
  CHECK_THAT(r.diagnostics.items().back().message, Catch::Contains("12 more errors not shown (32 in all)"));
}

TEST_CASE("wcode check: the caret format", "[wcode][check]") {
  CheckResult r = check("A\nB0110\nC1010\nD0\nE\n");
  CHECK(r.diagnostics.str() ==
        "w.wcode:3:3: error: warp 2 lifted by the B at line 2 but held here (C bit 0); a held warp (blue) stays "
        "down, a lifted one (magenta) is released: set its bit to 0 in the B or to 1 in one of the row's C lines\n  C1010\n    ^\n");
}

TEST_CASE("wcode: each directive lists its own keys", "[wcode][isa]") {
  // One table: every directive carries its keys (no key twice, every slot after the last
  // key empty), in the writer's order.
  for (const auto& d : kDirectives) {
    CHECK(!d.keys().empty());
    for (std::size_t i = d.keys().size(); i < d.key_slots.size(); ++i) CHECK(d.key_slots[i].name.empty());
    for (const auto& k : d.keys()) CHECK(d.find_key(k.name) == &k);
  }
  CHECK(find_directive_key("row", "stitches")->kind == ValueKind::natural);
  CHECK(find_directive_key("row", "colour") == nullptr);
  CHECK(find_directive_key("nope", "index") == nullptr);
  CHECK(directive_key_list("machine", " ") == "name warps pitch_mm height_min_mm height_max_mm");
  CHECK(directive_key_list("timing", " ") ==
        "init_ms lift_ms release_ms_per_mm shuttle_ms beat_ms end_ms inlay_ms");
  CHECK(directive_key_list("wcode", " ") == "version");
  for (const auto& o : kOps) CHECK(find_op(o.letter) == &spec(o.op));
}

TEST_CASE("wcode: row views, header directives and descriptions for the runtime", "[wcode][program]") {
  JobInfo job;
  job.inlays = {{1, "wire"}};
  Program p = make_program(weaving("<<\n>>\n"), job);
  auto rows = rows_of(p);
  REQUIRE(rows.size() == 3);
  CHECK(rows[0].index == 1);
  CHECK(rows[0].shuttle->direction == 1);
  CHECK(rows[1].directives.size() == 2);  // @inlay, @row
  CHECK(rows[1].directives[0]->name == "inlay");
  CHECK(rows[2].lift->bits == std::vector<std::uint8_t>{0, 1, 0});
  const Directive* m = header_directive(p, "machine");
  REQUIRE(m);
  CHECK(m->get("warps", "") == "100");
  CHECK(header_directive(p, "row") == nullptr);
  CHECK(describe(*rows[1].lift) == "B lift: warps 1, 3 of 3 up");
  CHECK(describe(*rows[0].releases.front()) == "C release: warps 1, 2, 3 of 3 released");
  CHECK(describe(*rows[0].shuttle) == "D shuttle: right to left");
  Instruction e;
  e.op = Op::end;
  CHECK(describe(e) == "E end");
  CHECK_THROWS_AS(rows_of(Program{}), weave::diag::InternalError);
}

TEST_CASE("wcode writer: a directive the reader could not read back is a bug", "[wcode][writer]") {
  CHECK_THROWS_AS(format_statement(Directive{"Bad name", {}, 0}), weave::diag::InternalError);
  CHECK_THROWS_AS(format_statement(Directive{"job", {{"my key", "x"}}, 0}), weave::diag::InternalError);
  Instruction b;
  b.op = Op::lift;
  b.bits = {0, 2};
  CHECK_THROWS_AS(format_statement(b), weave::diag::InternalError);
}

TEST_CASE("wcode check: @row and @warp indices that do not fit are warnings", "[wcode][check]") {
  CheckResult r = check("@warp index=3 material=x\nA\n@row index=2\nB01\nC11\nD0\n@row index=2\nB10\nC11\nD1\nE\n");
  CHECK(r.ok());
  REQUIRE(r.diagnostics.items().size() == 2);
  CHECK(r.diagnostics.items()[0].where.line == 1);
  CHECK_THAT(r.diagnostics.items()[0].message, Catch::Contains("beyond the 2 this program drives"));
  CHECK(r.diagnostics.items()[1].where.line == 3);
  CHECK_THAT(r.diagnostics.items()[1].message, Catch::Contains("@row index=2 stands before row 1"));
  CHECK(check("A\nB01\n@row index=1\nC11\nD0\nE\n").diagnostics.items().size() == 1);
}

TEST_CASE("wcode: a job without machine or metadata writes only the version, sizes and rows", "[wcode][writer]") {
  JobInfo job;
  job.machine_name.clear();
  job.machine_warps = 0;
  CHECK(write_wcode(make_program(weaving(">\n"), job)) ==
        "@wcode version=1\n; weaving map: 2 rows x 2 warps (knitting map 1 x 1)\nA\n@row index=1 stitches=1\nB01\nC11\nD1\n"
        "@row index=2 stitches=1\nB10\nC11\nD0\nE\n");
}

TEST_CASE("wcode check: one slip, one diagnostic (no follow-on errors or shifted @row warnings)", "[wcode][check]") {
  // Twelve rows with their @row indices; each case damages one line of row 3.
  std::string good = "A\n";
  for (int r = 1; r <= 12; ++r)
    good += "@row index=" + std::to_string(r) + "\n" + (r % 2 ? "B01\nC11\nD0\n" : "B10\nC11\nD1\n");
  good += "E\n";
  REQUIRE(check(good).diagnostics.items().empty());
  const std::size_t row3_b = good.find("B01", good.find("@row index=3"));
  const std::size_t row3_c = good.find("C11", row3_b);
  struct Case {
    std::size_t at;
    char letter;
    const char* says;
  };
  for (const Case& c : {Case{row3_b, 'b', "commands are upper case: 'B'"}, Case{row3_b, 'X', "unknown command 'X'"},
                        Case{row3_c, 'c', "commands are upper case: 'C'"}, Case{row3_c, 'Q', "unknown command 'Q'"}}) {
    std::string text = good;
    text[c.at] = c.letter;
    const CheckResult r = check(text);
    INFO(text);
    CHECK_FALSE(r.ok());
    REQUIRE(r.diagnostics.items().size() == 1);
    CHECK(r.diagnostics.items()[0].where.line == 11 + (c.at == row3_c ? 1 : 0));
    CHECK_THAT(r.diagnostics.items()[0].message, Catch::Contains(c.says));
  }
  // Two rows cut out keep the rows' structure but shift the indices: one warning, not one per row.
  std::string missing = good;
  const std::size_t row3 = missing.find("@row index=3");
  missing.erase(row3, missing.find("@row index=5") - row3);
  const CheckResult m = check(missing);
  CHECK(m.ok());
  REQUIRE(m.diagnostics.items().size() == 1);
  CHECK_THAT(m.diagnostics.items()[0].message, Catch::Contains("@row index=5 stands before row 3"));
}

TEST_CASE("wcode check: a whole number too large says so", "[wcode][check]") {
  const CheckResult r = check("@timing shuttle_ms=99999999999999\nA\nB01\nC11\nD0\nE\n");
  REQUIRE(r.diagnostics.items().size() == 1);
  CHECK_THAT(r.diagnostics.items()[0].message, Catch::Contains("shuttle_ms = 99999999999999 is too large: at most 1000000000"));
  const CheckResult s = check("@timing shuttle_ms=12a\nA\nB01\nC11\nD0\nE\n");
  REQUIRE(s.diagnostics.items().size() == 1);
  CHECK_THAT(s.diagnostics.items()[0].message, Catch::Contains("must be a whole number >= 0, not \"12a\""));
}

TEST_CASE("wcode check: a row may repeat C to release more stitch heights (mrel11)", "[wcode][check][releases]") {
  // Two and three C lines read, count per warp, and round-trip byte for byte.
  const std::string two = "@machine warps=3 height_max_mm=4\n@stitch width_mm=2 height_mm=2\nA\nB010\nC111\nC101\nD0\n"
                          "B101\nC111\nD1\nE\n";
  CheckResult r = check(two);
  REQUIRE(r.ok());
  CHECK(r.summary.rows == 2);
  CHECK(write_wcode(r.program) == two);
  const auto rows = rows_of(r.program);
  REQUIRE(rows.size() == 2);
  CHECK(rows[0].releases.size() == 2);
  CHECK(rows[0].releases[1]->line == 6);
  CHECK(rows[0].release_counts() == std::vector<int>{2, 1, 2});
  CHECK(rows[0].released(2) == 1);
  CHECK(rows[1].release_counts() == std::vector<int>{1, 1, 1});
  CHECK(check("A\nB01\nC11\nC01\nC01\nD0\nE\n").ok());  // no height limit in the header: only the count's
  // The count limit: 8 C lines are fine, a 9th is an error at that line.
  auto cs = [](int n) {
    std::string t = "A\nB01\n";
    for (int k = 0; k < n; ++k) t += "C11\n";
    return t + "D0\nE\n";
  };
  CHECK(check(cs(kMaxReleasesPerRow)).ok());
  refuses(cs(kMaxReleasesPerRow + 1), 3 + kMaxReleasesPerRow, 1, "a row has at most 8 C lines");
  refuses(cs(kMaxReleasesPerRow + 3), 3 + kMaxReleasesPerRow, 1, "spread the release over more rows");
  // The height limit: C lines x height_mm within height_max_mm, the first line beyond it named.
  const std::string head = "@machine warps=2 height_max_mm=5\n@stitch width_mm=2 height_mm=2.5\n";
  CHECK(check(head + "A\nB01\nC11\nC11\nD0\nE\n").ok());  // 5 mm: at the limit
  refuses(head + "A\nB01\nC11\nC11\nC01\nC01\nD0\nE\n", 7, 1,
          "3 C lines in the row that starts at line 4 release 3 x 2.5 mm = 7.5 mm a row, beyond the machine's "
          "height_max_mm=5 (@machine at line 1)");
  refuses(head + "A\nB01\nC11\nC11\nC01\nD0\nE\n", 7, 1, "use at most 2 C lines a row at this stitch height");
  // A C outside a row is still an error.
  refuses("A\nB01\nC11\nD0\nC11\nD1\nE\n", 5, 1, "C without a B");
  refuses("A\nC11\nC11\nD0\nE\n", 2, 1, "C without a B");
  // A lifted warp must be released in its row, by any of its C lines (review14: not only the first).
  CHECK(check("A\nB01\nC10\nC11\nD0\nE\n").ok());
  CHECK(check("A\nB01\nC11\nC01\nD0\nE\n").ok());
  // A row cut short (by E, or by the next B) still has its lifted warps judged.
  CHECK(check("A\nB01\nC10\nC10\nE\n").diagnostics.error_count() == 2);
  CHECK(check("A\nB01\nC10\nC10\n").diagnostics.error_count() == 2);
  CHECK(check("A\nB01\nC10\nB01\nC11\nD0\nE\n").diagnostics.error_count() == 2);
  // A further C line that releases nothing is refused, located (review14); an all-0 first C holds every warp.
  refuses("A\nB01\nC11\nC00\nD0\nE\n", 4, 1, "C line 2 of the row that starts at line 2 releases no warp");
  CHECK(check("A\nB00\nC00\nC01\nD0\nE\n").ok());
  // Held by every C line of the row: one error, at the first C, the others counted.
  refuses("A\nB011\nC100\nC001\nC001\nD0\nE\n", 3, 3,
          "warp 2 lifted by the B at line 2 but held here (C bit 0) and in the row's 2 other C lines; a held warp "
          "(blue) stays down, a lifted one (magenta) is released: set its bit to 0 in the B or to 1 in one of the "
          "row's C lines");
}

TEST_CASE("wcode check: a row that repeats C where the header gives no height range is judged against the given "
          "defaults, and a note says so (tidy12)",
          "[wcode][check][releases]") {
  CheckOptions opt;
  opt.release_defaults = CheckOptions::ReleaseDefaults{4.0, 2.0, "the prototype's default"};
  // Two C lines of the default 2 mm: at the limit, accepted, with the note at the row's second C.
  const CheckResult two = check("A\nB01\nC11\nC01\nD0\nE\n", opt);
  REQUIRE(two.ok());
  REQUIRE(two.diagnostics.items().size() == 1);
  const weave::diag::Diagnostic& note = two.diagnostics.items().front();
  CHECK(note.severity == Severity::note);
  CHECK(note.where.line == 4);
  CHECK(note.message ==
        "the row that starts at line 2 repeats C and the file gives no @machine height_max_mm= and @stitch height_mm=: "
        "it is judged as `weave run` without --profile judges it, with the prototype's default for that: C lines x 2 mm "
        "within height_max_mm=4; give @machine height_max_mm= and @stitch height_mm= in the header for another machine");
  // One note a file, however many rows repeat C; none for a file whose rows have one C each.
  CHECK(check("A\nB01\nC11\nC01\nD0\nB01\nC11\nC01\nD1\nE\n", opt).diagnostics.items().size() == 1);
  CHECK(check("A\nB01\nC11\nD0\nE\n", opt).diagnostics.empty());
  // Three: 6 mm, over; the error at the third C, naming where each value came from.
  refuses("A\nB01\nC11\nC01\nC01\nD0\nE\n", 5, 1,
          "3 C lines in the row that starts at line 2 release 3 x 2 mm = 6 mm a row, beyond the machine's "
          "height_max_mm=4 (the prototype's default; the file has no @machine height_max_mm): the beams lose the "
          "tension; use at most 2 C lines a row at this stitch height (the prototype's default; the file has no "
          "@stitch height_mm)",
          opt);
  // The header's @stitch with the default maximum, and the header's maximum with the default s_h.
  refuses("@stitch width_mm=2 height_mm=1.5\nA\nB01\nC11\nC01\nC01\nD0\nE\n", 6, 1,
          "3 x 1.5 mm = 4.5 mm a row, beyond the machine's height_max_mm=4 (the prototype's default; the file has no "
          "@machine height_max_mm): the beams lose the tension; use at most 2 C lines a row at this stitch height "
          "(@stitch at line 1)",
          opt);
  const CheckResult one = check("@stitch width_mm=2 height_mm=1\nA\nB01\nC11\nC01\nC01\nD0\nE\n", opt);
  CHECK(one.ok());
  REQUIRE(one.diagnostics.items().size() == 1);
  CHECK_THAT(one.diagnostics.items().front().message,
             Catch::Contains("the file gives no @machine height_max_mm=: it is judged as `weave run` without --profile "
                             "judges it, with the prototype's default for that: C lines x 1 mm within height_max_mm=4; "
                             "give @machine height_max_mm= in the header"));
  refuses("@machine warps=2 height_max_mm=7\nA\nB01\nC11\nC01\nC01\nC01\nD0\nE\n", 7, 1,
          "4 C lines in the row that starts at line 3 release 4 x 2 mm = 8 mm a row, beyond the machine's "
          "height_max_mm=7 (@machine at line 1)",
          opt);
  // A header that gives both: no note, its own values (as before).
  const CheckResult own = check("@machine warps=2 height_max_mm=6\n@stitch width_mm=2 height_mm=2\nA\nB01\nC11\nC01\nC01\nD0\nE\n", opt);
  CHECK(own.ok());
  CHECK(own.diagnostics.empty());
  // No defaults given (the library's default options): only the header's values are judged.
  CHECK(check("A\nB01\nC11\nC01\nC01\nD0\nE\n").diagnostics.empty());
}

TEST_CASE("wcode: make_program writes one C line per stitch height a row releases (mrel11)", "[wcode][writer][releases]") {
  WeavingMap w = weaving("<<\n>>\n");
  REQUIRE(w.rows() == 3);
  REQUIRE(w.cols() == 3);
  w.set(2, 1, Weave::blue);
  w.set_releases(2, 2, 3);
  w.set_releases(2, 3, 2);
  JobInfo job;
  job.machine_name.clear();
  job.machine_warps = 0;
  const std::string text = write_wcode(make_program(w, job));
  // Row 2: warp 1 held, warp 2 three stitch heights, warp 3 two; nested C lines (line k: releases >= k).
  CHECK(only_commands(text) == "A\nB010\nC111\nD1\nB001\nC011\nC011\nC010\nD0\nB010\nC111\nD1\nE\n");
  CHECK(check(text).ok());
  // Nothing set: one C a row, as always.
  CHECK(only_commands(write_wcode(make_program(weaving("<<\n>>\n"), job))) ==
        "A\nB010\nC111\nD1\nB101\nC111\nD0\nB010\nC111\nD1\nE\n");
}
