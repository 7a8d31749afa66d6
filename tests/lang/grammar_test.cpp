// Grammar tests: what the parser accepts, what it refuses, and where it says so.
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>
#include <tao/pegtl.hpp>
#include <tao/pegtl/contrib/analyze.hpp>

#include "data_path.hpp"
#include "weave/lang/grammar.hpp"
#include "weave/lang/parse.hpp"
#include "slurp.hpp"

using namespace weave::lang;
using namespace weave::diag;
namespace pegtl = tao::pegtl;

namespace {
struct Parsed {
  ast::File file;
  Diagnostics diags;
};

Parsed parse_text(const std::string& text, const std::string& name = "t.weave") {
  Parsed p;
  p.file = parse(std::make_shared<const SourceFile>(name, text), p.diags);
  return p;
}

// The first error as "LINE:COL: message".
std::string first_error(const Parsed& p) {
  for (const auto& d : p.diags.items())
    if (d.severity == Severity::error)
      return std::to_string(d.where.line) + ":" + std::to_string(d.where.column) + ": " + d.message;
  return "";
}

// Local (false) vs global (exception) failure of one rule on a whole input.
template <typename Rule>
int match_rule(const std::string& text) {
  pegtl::memory_input<> in(text, "rule");
  try {
    return pegtl::parse<pegtl::seq<Rule, pegtl::eof>>(in) ? 1 : 0;
  } catch (const pegtl::parse_error&) {
    return -1;
  }
}

using weave::test::slurp;
}  // namespace

TEST_CASE("grammar: has no rule that can loop without consuming input", "[grammar]") {
  CHECK(pegtl::analyze<grammar::file>(false) == 0);
}

TEST_CASE("grammar: the normative core syntax is accepted as written", "[grammar]") {
  auto p = parse_text(slurp(weave::test::data_path("lang/good/core.weave")), "core.weave");
  INFO(p.diags.str());
  REQUIRE(!p.diags.has_errors());
  REQUIRE(p.file.decls.size() == 6);
  const auto& dome = p.file.decls[4];
  CHECK(dome.kind == ast::Decl::Kind::piece);
  CHECK(dome.name == "dome");
  REQUIRE(dome.body.size() == 8);
  const auto& surface = dome.body[0];
  CHECK(surface.key == "surface");
  CHECK(surface.value.kind == ast::Value::Kind::call);
  CHECK(surface.value.text == "hemisphere");
  REQUIRE(surface.value.args.size() == 1);
  CHECK(surface.value.args[0].key == "radius");
  CHECK(surface.value.args[0].value.number == 46);
  CHECK(surface.value.args[0].value.unit == "mm");
  const auto& stitch = dome.body[2];
  CHECK(stitch.value.kind == ast::Value::Kind::pair);
  CHECK(stitch.value.items[1].number == Approx(1.04));
  const auto& sel = dome.body[5];
  CHECK(sel.kind == ast::Statement::Kind::warp_select);
  CHECK(sel.selector.every == 7);
  CHECK(sel.selector.from == "center");
  CHECK(sel.value.text == "optical_fibre");
  const auto& inlay = dome.body[7];
  CHECK(inlay.kind == ast::Statement::Kind::inlay);
  CHECK(inlay.key == "optical_fibre");
  REQUIRE(inlay.rows.size() == 2);
  CHECK(inlay.rows[1].first == 80);
  const auto& wide = p.file.decls[2];
  CHECK(wide.kind == ast::Decl::Kind::machine);
  CHECK(wide.base == "prototype");
  CHECK(wide.has_body);
  CHECK_FALSE(p.file.decls[1].has_body);
}

TEST_CASE("grammar: the other constructs", "[grammar]") {
  auto p = parse_text(
      "builtin surface cap(radius: length, angle: angle = 90 deg)\n"
      "piece p { dart from [10, 20, 30] cm to [1, 2, 3]; warp[3, 5, 10..20] = x\n"
      "  surface = mesh(\"a.obj\", units = cm, scale = 0.65)\n"
      "  source = polyline(points = [\n    [0, 0, 0],  # first\n    [1, 2, 3]\n  ])\n}\n");
  INFO(p.diags.str());
  REQUIRE(!p.diags.has_errors());
  REQUIRE(p.file.decls.size() == 2);
  const auto& cap = p.file.decls[0];
  CHECK(cap.kind == ast::Decl::Kind::function);
  CHECK(cap.keyword == "surface");
  REQUIRE(cap.params.size() == 2);
  CHECK(cap.params[1].has_default);
  CHECK(cap.params[1].fallback.unit == "deg");
  const auto& body = p.file.decls[1].body;
  REQUIRE(body.size() == 4);
  CHECK(body[0].kind == ast::Statement::Kind::dart);
  CHECK(body[0].value.unit == "cm");
  CHECK_FALSE(body[0].to_boundary);
  CHECK(body[1].selector.items.size() == 3);
  CHECK(body[1].selector.items[2].last == 20);
  CHECK(body[2].value.args[0].key.empty());
  CHECK(body[3].value.args[0].value.items.size() == 2);
}

TEST_CASE("grammar: single rules fail locally or globally", "[grammar]") {
  CHECK(match_rule<grammar::number>("-1.5e3") == 1);
  CHECK(match_rule<grammar::number>("1.") == 0);           // local: `.` needs digits
  CHECK(match_rule<grammar::string_literal>("\"ab\"") == 1);
  CHECK(match_rule<grammar::string_literal>("ab") == 0);    // local: not a string at all
  CHECK(match_rule<grammar::string_literal>("\"ab") == -1);  // global: committed at the quote
  CHECK(match_rule<grammar::list>("[1, [2, 3]]") == 1);
  CHECK(match_rule<grammar::list>("[1, ]") == -1);
  CHECK(match_rule<grammar::kw_piece>("pieces") == 0);
  CHECK(match_rule<grammar::select_item>("10..20") == 1);
  CHECK(match_rule<grammar::select_item>("10..") == -1);
}

TEST_CASE("grammar: refused input is reported where it is wrong", "[grammar][diag]") {
  CHECK(first_error(parse_text("piece p {\n  knitmap = \"a.knit\n}\n")) ==
        "2:13: unterminated string: close it with `\"` on the same line");
  CHECK(first_error(parse_text("piece p {\n  warp = cotton\n")) ==
        "3:1: missing `}` at the end of the file: the `{` of piece `p` at line 1 is never closed");
  CHECK(first_error(parse_text("pice p {\n}\n")) ==
        "1:1: unknown declaration `pice`: expected `import`, `machine`, `material` or `piece`; did you mean `piece`?");
  CHECK(first_error(parse_text("piece p {\n  stitch 2 mm\n}\n")) ==
        "2:10: expected `=` after the key (write `key = value`)");
  CHECK(first_error(parse_text("piece p {\n  stitch = 2 mm by\n}\n")) ==
        "2:19: expected a value after `by` (e.g. `2 mm by 1 mm`)");
  CHECK(first_error(parse_text("piece p {\n  source = plane(normal = [1, 0 0])\n}\n")) ==
        "2:33: expected `,` or `]` to continue or close the list");
  CHECK(first_error(parse_text("piece p {\n  stitch = 2 mm by 1 mm mm\n}\n")) ==
        "2:25: unexpected text after the statement: put one statement per line");
  CHECK(first_error(parse_text("piece p {\n  inlay fibre rows 4\n}\n")) ==
        "2:15: expected `after rows ...` after the in-lay material");
  CHECK(first_error(parse_text("piece p {\n  warp[every x] = a\n}\n")) ==
        "2:14: expected a count after `every` (e.g. `every 7 from center`)");
  CHECK(first_error(parse_text("material m : { }\n")) == "1:14: expected the name of the base after `:`");
  CHECK(first_error(parse_text("machine m : base\n")) ==
        "1:17: expected `{` after the base machine: a derived machine needs a body");
}

TEST_CASE("grammar: errors in actions are located parse errors", "[grammar][diag]") {
  CHECK(first_error(parse_text("piece p {\n  x = 1e999 mm\n}\n")) ==
        "2:7: number `1e999` is too large: weave accepts numbers up to 1e+09 in size");
  // A too-large warp or row number is a semantic error (analysis reports it at 2:8 with
  // "`99999999999` is too large for a warp or row number (at most 1000000)", see the corpus's
  // huge_index and huge_range_other_errors), so the parser keeps it as written and the file's
  // other errors are still found.
  {
    Parsed big = parse_text("piece p {\n  warp[99999999999] = a\n}\n");
    CHECK(first_error(big) == "");
    REQUIRE(big.file.decls.size() == 1);
    REQUIRE(big.file.decls[0].body.size() == 1);
    const auto& item = big.file.decls[0].body[0].selector.items.at(0);
    CHECK(item.too_large == "99999999999");
    CHECK(item.too_large_pos.line == 2);
    CHECK(item.too_large_pos.column == 8);
    CHECK(item.first == kMaxIndex + 1);
  }
  std::string deep = "piece p {\n  x = " + std::string(100000, '[') + "\n}\n";
  CHECK(first_error(parse_text(deep)) ==
        "2:" + std::to_string(7 + kMaxNesting) +
            ": values are nested too deeply (more than 32 brackets or calls inside one another)");
}

TEST_CASE("grammar: several independent errors are all reported", "[grammar][diag]") {
  auto p = parse_text(
      "piece a {\n  stitch = \n  warp = [1,\n  weft = cotton\n}\n"
      "pice b {\n}\n"
      "material m { x = \"open\n}\n");
  std::vector<int> lines;
  for (const auto& d : p.diags.items()) lines.push_back(d.where.line);
  CHECK(lines == std::vector<int>{2, 4, 6, 8});
}

TEST_CASE("grammar: binary garbage and empty input", "[grammar][diag]") {
  CHECK(first_error(parse_text(std::string("\x7f" "ELF\x02\x01\x01\0\0\0", 10))) ==
        "1:1: unexpected control byte: this does not look like a text recipe");
  auto empty = parse_text("");
  CHECK(empty.diags.empty());
  CHECK(empty.file.decls.empty());
  auto comments = parse_text("# only a comment\n\n   # another");
  CHECK(comments.diags.empty());
}

TEST_CASE("grammar: long decimals draw a warning", "[grammar][diag]") {
  auto p = parse_text("piece p {\n  stitch = 2 mm by 1.0400000001 mm\n}\n");
  REQUIRE(p.diags.items().size() == 1);
  CHECK(p.diags.items()[0].severity == Severity::warning);
  CHECK(p.diags.items()[0].where.column == 20);
}

TEST_CASE("grammar: recovery skips a whole multi-line statement, but not past the next one", "[grammar][diag]") {
  auto multi = parse_text(
      "piece p {\n  source = polyline(points = [\n    [0, 0 0],\n    [1, 2, 3]\n  ])\n  weft = x y\n}\n");
  std::vector<std::string> got;
  for (const auto& d : multi.diags.items()) got.push_back(std::to_string(d.where.line) + ":" + std::to_string(d.where.column));
  CHECK(got == std::vector<std::string>{"3:11", "6:12"});
  auto unclosed = parse_text("piece p {\n  warp = [1,\n  weft = cotton\n  stitch = 2 mm 1 mm\n}\n");
  got.clear();
  for (const auto& d : unclosed.diags.items()) got.push_back(std::to_string(d.where.line) + ":" + std::to_string(d.where.column));
  CHECK(got == std::vector<std::string>{"3:8", "4:17"});
}

TEST_CASE("parse_shared: a clean file is parsed once per text, a file with diagnostics every time", "[grammar][cache]") {
  using weave::diag::Diagnostics;
  using weave::diag::SourceFile;
  const std::string path = "/nonexistent/parse-shared-test.weave";
  const std::string text = "material m : cotton { color = \"#c0392b\" }\n";
  Diagnostics d;
  const auto a = weave::lang::parse_shared(std::make_shared<const SourceFile>(path, text), d, true);
  const auto b = weave::lang::parse_shared(std::make_shared<const SourceFile>(path, text), d, true);
  CHECK(d.empty());
  CHECK(a == b);  // the same tree
  REQUIRE(a->decls.size() == 1);
  // Another text under the same name is parsed anew (an edited file), and replaces the entry.
  const auto c = weave::lang::parse_shared(std::make_shared<const SourceFile>(path, text + "material n : m {}\n"), d, true);
  CHECK(c != a);
  CHECK(c->decls.size() == 2);
  // Without reuse, always a new parse; a file with diagnostics is never kept.
  CHECK(weave::lang::parse_shared(std::make_shared<const SourceFile>(path, text), d, false) != a);
  const std::string bad = "material m : cotton { color = }\n";
  Diagnostics e1, e2;
  const auto x = weave::lang::parse_shared(std::make_shared<const SourceFile>(path, bad), e1, true);
  const auto y = weave::lang::parse_shared(std::make_shared<const SourceFile>(path, bad), e2, true);
  CHECK(x != y);
  CHECK(!e1.empty());
  CHECK(e1.items().size() == e2.items().size());  // its diagnostics are reported every time
}
