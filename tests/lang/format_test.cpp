// `weave fmt`'s layout: every .weave file in the repository keeps its meaning and its comments, and formats once.
#include <catch2/catch.hpp>

#include <filesystem>
#include <map>
#include <memory>
#include <regex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../runtime/temp_dir.hpp"
#include "data_path.hpp"
#include "slurp.hpp"
#include "weave/lang/format.hpp"
#include "weave/lang/front_end.hpp"
#include "weave/lang/parse.hpp"
#include "weave/pipeline/compile.hpp"

using namespace weave;
namespace fs = std::filesystem;

namespace {

// Every .weave file under the source root, build folders (any with a CMakeCache.txt) and
// hidden ones left out.
std::vector<std::string> repository_recipes() {
  std::vector<std::string> out;
  const fs::path root = test::source_path("");
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator(); ++it) {
    const fs::path& p = it->path();
    if (it->is_directory() && (p.filename().string()[0] == '.' || fs::exists(p / "CMakeCache.txt"))) {
      it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file() && p.extension() == ".weave") out.push_back(p.string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

diag::SourcePtr source(const std::string& path, const std::string& text) {
  return std::make_shared<const diag::SourceFile>(path, text);
}

std::string tree(const diag::SourcePtr& src) {
  diag::Diagnostics d;
  return lang::syntax_tree_text(lang::parse(src, d));
}

struct Comment {
  std::string text;
  bool own_line;
  bool after_comma;  // the line holds only a `,` before it
};

// The comments of a file in order, and whether each is alone on its line (a `#` in a string is text).
std::vector<Comment> comments(const std::string& text) {
  std::vector<Comment> out;
  std::size_t line_start = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      line_start = i + 1;
      in_string = false;
    } else if (c == '"') {
      in_string = !in_string;
    } else if (c == '#' && !in_string) {
      const std::size_t end = text.find('\n', i);
      std::string body = text.substr(i, end == std::string::npos ? std::string::npos : end - i);
      while (!body.empty() && (body.back() == ' ' || body.back() == '\r' || body.back() == '\t')) body.pop_back();
      const std::size_t code = text.find_first_not_of(" \t\xEF\xBB\xBF", line_start);
      const bool comma = text[code] == ',' && text.find_first_not_of(" \t", code + 1) == i;
      out.push_back({body, code == i, comma});
      i = end == std::string::npos ? text.size() : end - 1;
    }
  }
  return out;
}

// What a recipe compiles to: each output file's bytes, or the refusal's messages (no positions).
// A report's `timings_ms` (the passes' wall-clock times) is left out: it differs from run to run.
std::map<std::string, std::string> compiled(const std::string& path, const std::string* text, const fs::path& dir) {
  std::map<std::string, std::string> out;
  try {
    const lang::Recipe r = text ? lang::analyze_text(path, *text) : lang::load_recipe(path);
    pipeline::CompileOptions o;
    o.output_dir = dir.string();
    const pipeline::CompileResult c = pipeline::compile(r, o);
    for (const auto& p : c.pieces)
      for (const auto& f : p.files) {
        std::string bytes = test::slurp(f);
        if (f.size() > 12 && f.compare(f.size() - 12, 12, ".report.json") == 0) {
          auto j = nlohmann::ordered_json::parse(bytes);
          REQUIRE(j.erase("timings_ms") == 1);
          bytes = j.dump(2);
        }
        out[fs::path(f).filename().string()] = bytes;
      }
    for (const auto& w : c.warnings.items()) out["warning " + std::to_string(out.size())] = w.message;
  } catch (const diag::UserError& e) {
    for (const auto& d : e.diagnostics().items()) out["refused " + std::to_string(out.size())] = d.message;
  }
  return out;
}

}  // namespace

TEST_CASE("format: every .weave file in the repository formats once, to the same syntax tree, its comments kept", "[format]") {
  const auto files = repository_recipes();
  REQUIRE(files.size() >= 90);
  int formatted = 0, refused = 0;
  for (const std::string& path : files) {
    INFO(path);
    const auto src = diag::SourceFile::load(path);
    diag::Diagnostics diags;
    lang::parse(src, diags);
    if (diags.has_errors()) {
      // Refused with the parser's own located diagnostics.
      try {
        lang::format_recipe(src);
        FAIL("a file with a syntax error was formatted");
      } catch (const diag::UserError& e) {
        CHECK(e.diagnostics().str() == diags.str());
      }
      ++refused;
      continue;
    }
    const std::string once = lang::format_recipe(src);
    const std::string twice = lang::format_recipe(source(path, once));
    CHECK(twice == once);
    CHECK(tree(source(path, once)) == tree(src));
    const auto before = comments(src->text()), after = comments(once);
    REQUIRE(after.size() == before.size());
    for (std::size_t k = 0; k < before.size(); ++k) {
      INFO(before[k].text);
      CHECK(after[k].text == before[k].text);
      // Alone on its line or after code, as written; a comment after a comma that begins a
      // line is alone once the comma has moved up to its element.
      if (!before[k].after_comma) CHECK(after[k].own_line == before[k].own_line);
      else CHECK(after[k].own_line);
    }
    ++formatted;
  }
  CHECK(formatted >= 60);
  CHECK(refused >= 10);
}

TEST_CASE("format: every recipe in the repository compiles to the same bytes before and after formatting", "[format][compile]") {
  int compared = 0, outputs = 0;
  for (const std::string& path : repository_recipes()) {
    INFO(path);
    const auto src = diag::SourceFile::load(path);
    diag::Diagnostics diags;
    lang::parse(src, diags);
    if (diags.has_errors()) continue;  // refused by fmt: the test above
    const std::string text = lang::format_recipe(src);
    test::TempDir a("fmt-before"), b("fmt-after");
    const auto before = compiled(path, nullptr, a.path());
    const auto after = compiled(path, &text, b.path());
    CHECK(before.size() == after.size());
    for (const auto& [name, bytes] : before) {
      INFO(name);
      CHECK(after.count(name) == 1);
      if (after.count(name)) CHECK(after.at(name) == bytes);
    }
    ++compared;
    for (const auto& [name, bytes] : before) outputs += name.find(".wcode") != std::string::npos;
  }
  CHECK(compared >= 60);
  CHECK(outputs >= 20);  // the examples, the good corpus: real W-code compared, not only refusals
}

TEST_CASE("format: the examples and the standard library are in weave fmt's layout", "[format]") {
  // What users copy from is what `weave fmt` would write (test data elsewhere keeps its own layouts on purpose).
  int checked = 0;
  for (const std::string& path : repository_recipes()) {
    const std::string rel = fs::relative(path, test::source_path("")).generic_string();
    if (rel.rfind("examples/", 0) != 0 && rel.rfind("stdlib/", 0) != 0) continue;
    INFO(rel << ": run `weave fmt " << rel << "`");
    const auto src = diag::SourceFile::load(path);
    CHECK(lang::format_recipe(src) == src->text());
    ++checked;
  }
  CHECK(checked >= 20);
}

TEST_CASE("format: comments in every place they may stand are kept where they were", "[format][comments]") {
  const std::string in = test::data_path("lang/format/comments.weave");
  const std::string expected = test::slurp(test::data_path("lang/format/comments.formatted.weave"));
  const std::string got = lang::format_recipe(diag::SourceFile::load(in));
  CHECK(got == expected);
  // Spot checks of the golden file's promises.
  CHECK_THAT(got, Catch::Contains("machine wide : prototype {  # after open brace\n  # first in block\n"));
  CHECK_THAT(got, Catch::Contains("  uses = [  # after list open\n    warp,  # after first element\n"
                                  "    # own line inside a list\n    weft,  # before comma\n    inlay\n"
                                  "    # before list close\n  ]  # after list close\n"));
  CHECK_THAT(got, Catch::Contains("}  # after close brace\n"));
  CHECK_THAT(got, Catch::Contains("  description = \"x # not a comment\"  # after second on a line\n"));
  CHECK_THAT(got, Catch::Contains("\n# trailing file comment\n"));
  // One statement a line, `2 mm`, ranges without spaces.
  CHECK_THAT(got, Catch::Contains("  reed_pitch = 2 mm\n  description ="));
  CHECK_THAT(got, Catch::Contains("  inlay red after rows 40, 80..90\n"));
  CHECK_THAT(got, Catch::Contains("piece empty {}\n"));
  // Between an argument's `=` and its value: the value continues on the next line.
  CHECK_THAT(got, Catch::Contains("    radius =  # between key and value\n      46 mm\n"));
  CHECK_THAT(got, Catch::Contains("    radius =\n      # own line between key and value\n      46 mm\n"));
  CHECK_THAT(got, Catch::Contains("    normal = [1, 0, 0],  # after a value\n    # after a comma that begins a line\n"));
}

TEST_CASE("format: long calls and lists break one element a line, inner ones only when they must", "[format]") {
  const std::string got = lang::format_recipe(diag::SourceFile::load(test::data_path("lang/format/long_lines.weave")));
  CHECK(got == test::slurp(test::data_path("lang/format/long_lines.formatted.weave")));
  std::istringstream lines(got);
  for (std::string l; std::getline(lines, l);) {
    INFO(l);
    CHECK(l.size() <= static_cast<std::size_t>(lang::kFormatWidth));
  }
  CHECK_THAT(got, Catch::Contains("  source = plane(\n    normal = [1, 0, 0],\n"));
  CHECK_THAT(got, Catch::Contains("  stitch = [2 mm, 1 mm] by [3 mm, 4 mm]\n"));
  // Plain numbers fill their lines.
  CHECK_THAT(got, Catch::Contains("  warp[\n    1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12,"));
  CHECK_THAT(got, Catch::Contains("      [1000.5, 2000.5, 3000.5],\n      [4000.5, 5000.5, 6000.5],\n"));
}

TEST_CASE("format: trailing comments line up within a run of one-line statements", "[format]") {
  const std::string got = lang::format_recipe(source("run.weave",
                                                     "machine m {\n  a = 1 # one\n  longer_key = 2 # two\n  b = 3\n"
                                                     "  c = 4 # three\n\n  d = 5 # alone\n}\n"));
  CHECK(got == "machine m {\n  a = 1           # one\n  longer_key = 2  # two\n  b = 3\n  c = 4           # three\n\n"
               "  d = 5  # alone\n}\n");
}

TEST_CASE("format: blank lines: one around each block, at most one kept elsewhere, none at the ends", "[format]") {
  const std::string got = lang::format_recipe(source("blank.weave",
                                                     "\n\n# header\nimport \"materials\"\n\n\n\nimport \"machines\"\n"
                                                     "# about p\npiece p {\n\n  warp = cotton\n\n\n  weft = cotton\n\n}\n"
                                                     "machine prototype\n\n\n"));
  CHECK(got == "# header\nimport \"materials\"\n\nimport \"machines\"\n\n# about p\npiece p {\n  warp = cotton\n\n"
               "  weft = cotton\n}\n\nmachine prototype\n");
}

TEST_CASE("format: a file with a syntax error is refused at the error's place, nothing formatted", "[format][diag]") {
  const auto src = source("broken.weave", "piece p {\n  stitch = 2 mm x 1 mm\n}\n");
  try {
    lang::format_recipe(src);
    FAIL("formatted a broken file");
  } catch (const diag::UserError& e) {
    const std::string msg = e.diagnostics().str();
    CHECK_THAT(msg, Catch::StartsWith("broken.weave:2:17: error: unexpected `x` after the value"));
  }
  // Empty and comment-only files are fine.
  CHECK(lang::format_recipe(source("empty.weave", "")) == "");
  CHECK(lang::format_recipe(source("c.weave", "\xEF\xBB\xBF  # only a comment  \r\n\r\n")) == "# only a comment\n");
}

TEST_CASE("format: the examples in docs/language.md's Style section are laid out as weave fmt lays them out", "[format][docs]") {
  const std::string doc = test::slurp(test::source_path("docs/language.md"));
  const std::size_t from = doc.find("\n## Style\n");
  REQUIRE(from != std::string::npos);
  const std::string section = doc.substr(from, doc.find("\n## ", from + 1) - from);
  int examples = 0;
  for (std::size_t at = 0; (at = section.find("```weave\n", at)) != std::string::npos; ++examples) {
    at += 9;
    const std::string text = section.substr(at, section.find("```\n", at) - at);
    CHECK(lang::format_recipe(source("docs/language.md", text)) == text);
  }
  CHECK(examples >= 1);
}
