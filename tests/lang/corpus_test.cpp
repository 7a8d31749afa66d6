// The golden corpus: every broken recipe is refused with its expected located diagnostics, without a crash or hang.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <cstdint>
#include <fstream>
#include <sstream>

#include "corpus.hpp"
#include "data_path.hpp"
#include "weave/lang/front_end.hpp"
#ifndef WEAVE_CORPUS_FRONT_END_ONLY
#include "weave/pipeline/compile.hpp"
#endif

using namespace weave;

namespace {
// Runs the front end (and, in the full suite, the compile step) and returns the
// diagnostics' headlines, or nothing when the recipe was accepted.
std::vector<std::string> refuse(const test::CorpusCase& c, const std::string& dir, bool& front_end_passed) {
  front_end_passed = false;
  try {
    lang::Recipe r = lang::load_recipe(c.weave);
    front_end_passed = true;
#ifndef WEAVE_CORPUS_FRONT_END_ONLY
    pipeline::CompileOptions o;
    pipeline::compile(r, o, /*write=*/false);
#endif
  } catch (const diag::UserError& e) {
    return test::headlines(e.diagnostics(), dir);
  }
  return {};
}
}  // namespace

TEST_CASE("corpus: every broken recipe is refused where it is wrong", "[corpus]") {
  const std::string dir = test::data_path("lang/bad");
  auto cases = test::load_corpus(dir);
  REQUIRE(cases.size() >= 30);
  // WEAVE_UPDATE_GOLDEN=1 rewrites the expectations that differ, but the run still
  // compares with the old ones and fails: review `git diff tests/data/lang/bad`, then
  // run again without it.
  const bool update = std::getenv("WEAVE_UPDATE_GOLDEN") != nullptr;
  int rewritten = 0;
  for (const auto& c : cases) {
    INFO("corpus case " << c.name);
    bool passed = false;
    auto got = refuse(c, dir, passed);
    CHECK_FALSE(c.expected.empty());
#ifdef WEAVE_CORPUS_FRONT_END_ONLY
    if (c.compile_stage) {
      CHECK(passed);  // the front end accepts it; the compile step (not in this build) refuses it
      continue;
    }
#endif
    CHECK(passed == c.compile_stage);
    CHECK(got == c.expected);
    if (update && (got != c.expected || passed != c.compile_stage)) {
      std::ofstream out(c.expected_path);
      out << "# " << c.name << ".weave is refused with these diagnostics (errors and notes, in order).\n";
      if (passed && !got.empty()) out << "# stage: compile\n";
      for (const auto& l : got) out << l << "\n";
      ++rewritten;
    }
  }
  if (rewritten > 0)
    FAIL("WEAVE_UPDATE_GOLDEN: rewrote " << rewritten << " .expected file(s) in " << dir
                                          << "; review the diff, then run again without WEAVE_UPDATE_GOLDEN");
}

#ifndef WEAVE_CORPUS_FRONT_END_ONLY
TEST_CASE("corpus: compile-stage errors in a recipe show its source line and a caret", "[corpus][diag]") {
  const std::string dir = test::data_path("lang/bad");
  int checked = 0;
  for (const auto& c : test::load_corpus(dir)) {
    if (!c.compile_stage) continue;
    INFO("corpus case " << c.name);
    lang::Recipe r = lang::load_recipe(c.weave);
    try {
      pipeline::compile(r, {}, /*write=*/false);
      FAIL("accepted");
    } catch (const diag::UserError& e) {
      for (const auto& d : e.diagnostics().items()) {
        if (d.where.file != c.weave || d.where.line < 1) continue;
        ++checked;
        auto src = diag::SourceFile::load(c.weave);
        CHECK(d.snippet == std::string(src->line(d.where.line)));
        if (d.where.column > 0) CHECK_THAT(diag::format(d), Catch::EndsWith("^\n"));
      }
    }
  }
  CHECK(checked >= 4);
}
#endif

TEST_CASE("corpus: every truncation and byte mutation of a good recipe is accepted or refused with a location", "[corpus][robust]") {
  std::ifstream in(test::data_path("lang/good/core.weave"), std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string good = ss.str();
  const std::string name = test::data_path("lang/good/mutated.weave");  // charts resolve next to core.weave
  auto check = [&](const std::string& text) {
    try {
      lang::analyze_text(name, text);
    } catch (const diag::UserError& e) {
      REQUIRE(e.diagnostics().has_errors());
      for (const auto& d : e.diagnostics().items()) {
        CHECK(d.where.file == name);
        CHECK(d.where.line >= 1);
      }
    }
  };
  for (std::size_t n = 0; n <= good.size(); n += 2) check(good.substr(0, n));
  std::uint32_t seed = 12345;
  auto next = [&] { return seed = seed * 1664525u + 1013904223u; };
  const char bytes[] = {'\0', '"', '[', ']', '{', '}', '(', ')', '=', '#', '\n', ',', '9', 'x', '\xff', '.'};
  for (int i = 0; i < 300; ++i) {
    std::string text = good;
    for (int k = 0; k < 3; ++k) text[next() % text.size()] = bytes[next() % sizeof(bytes)];
    check(text);
  }
}
