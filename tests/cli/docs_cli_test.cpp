// Man pages and bash completion against `--help`: every subcommand and every option of each is in its page and in the completion.
#include <catch2/catch.hpp>

#include <filesystem>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "../runtime/process.hpp"
#include "../runtime/temp_dir.hpp"
#include "data_path.hpp"
#include "slurp.hpp"

using namespace weave;
using test::ProcessResult;
using test::TempDir;
using test::slurp;
namespace fs = std::filesystem;

namespace {

std::string help(const TempDir& dir, std::vector<std::string> args) {
  args.insert(args.begin(), test::weave_exe());
  args.push_back("--help");
  const ProcessResult r = test::run(args, dir.path().string());
  REQUIRE(r.exit_code == 0);
  return r.out;
}

/// The lines of a CLI11 help section ("Subcommands:", "Options:", "Positionals:") until a blank line.
std::vector<std::string> section(const std::string& text, const std::string& title) {
  std::vector<std::string> lines;
  auto at = text.find("\n" + title + "\n");
  if (at == std::string::npos) return lines;
  at += title.size() + 2;
  while (at < text.size()) {
    const auto end = text.find('\n', at);
    const std::string line = text.substr(at, end - at);
    if (line.empty() || line[0] != ' ') break;
    lines.push_back(line);
    at = end == std::string::npos ? text.size() : end + 1;
  }
  return lines;
}

/// The first word of each line of a section that matches `word` (its group 1).
std::set<std::string> first_words(const std::string& text, const std::string& title, const std::regex& word) {
  std::set<std::string> out;
  for (const auto& line : section(text, title))
    if (std::smatch m; std::regex_search(line, m, word)) out.insert(m[1]);
  return out;
}

/// What --help shows: the subcommands' names, or one command's option names (-o, --output, ...) and positionals.
std::set<std::string> subcommand_names(const std::string& text) {
  return first_words(text, "Subcommands:", std::regex(R"(^  ([a-z][a-z0-9-]*))"));
}

std::set<std::string> option_names(const std::string& text) {
  std::set<std::string> out;
  static const std::regex name(R"((?:^ +|,)(--?[A-Za-z][A-Za-z0-9-]*))");
  for (const auto& line : section(text, "Options:"))
    for (auto it = std::sregex_iterator(line.begin(), line.end(), name); it != std::sregex_iterator(); ++it)
      out.insert((*it)[1]);
  return out;
}

std::set<std::string> positional_names(const std::string& text) {
  return first_words(text, "Positionals:", std::regex(R"(^  ([A-Za-z][A-Za-z0-9_.-]*))"));
}

/// How roff writes a word: hyphens as \-.
std::string roff(std::string s) {
  std::string out;
  for (char c : s) out += c == '-' ? std::string("\\-") : std::string(1, c);
  return out;
}

}  // namespace

TEST_CASE("docs cli: --help lists the subcommands this test walks", "[cli][docs]") {
  TempDir dir("docs-help");
  const std::set<std::string> subs = subcommand_names(help(dir, {}));
  CHECK(subs.count("compile") == 1);
  CHECK(subs.count("mcu-emulator") == 1);
  CHECK(option_names(help(dir, {"compile"})).count("--stdlib") == 1);
  CHECK(positional_names(help(dir, {"compile"})).size() >= 1);
}

TEST_CASE("docs cli: every subcommand has a page, and weave(1) names it", "[cli][docs]") {
  TempDir dir("docs-pages");
  const std::string top = slurp(fs::path(WEAVE_MAN_DIR) / "weave.1");
  REQUIRE(!top.empty());
  for (const std::string& sub : subcommand_names(help(dir, {}))) {
    INFO("subcommand " << sub);
    CHECK_THAT(top, Catch::Contains("\\fB" + roff(sub) + "\\fR"));
    CHECK(fs::is_regular_file(fs::path(WEAVE_MAN_DIR) / ("weave-" + sub + ".1")));
  }
}

TEST_CASE("docs cli: every option and argument of --help is in the subcommand's page", "[cli][docs]") {
  TempDir dir("docs-options");
  for (const std::string& sub : subcommand_names(help(dir, {}))) {
    const std::string text = help(dir, {sub});
    const std::string page = slurp(fs::path(WEAVE_MAN_DIR) / ("weave-" + sub + ".1"));
    REQUIRE(!page.empty());
    for (const std::string& opt : option_names(text)) {
      INFO("weave " << sub << " " << opt);
      CHECK(std::regex_search(page, std::regex("\\\\fB([^\\n]*, )?" + std::regex_replace(roff(opt), std::regex(R"(\\)"), R"(\\)") + "(,|\\\\fR)")));
    }
    for (const std::string& arg : positional_names(text)) {
      INFO("weave " << sub << " " << arg);
      CHECK_THAT(page, Catch::Contains("\\fI" + roff(arg) + "\\fR"));
    }
  }
}

TEST_CASE("docs cli: the completion offers every subcommand and, after it, every option", "[cli][docs]") {
  TempDir dir("docs-completion");
  const std::string script = slurp(WEAVE_COMPLETION);
  REQUIRE(!script.empty());
  const std::set<std::string> subs = subcommand_names(help(dir, {}));
  for (const std::string& sub : subs) {
    // The subcommand's own case: `    sub)` up to its `;;`.
    const auto at = script.find("\n    " + sub + ")\n");
    INFO("subcommand " << sub);
    REQUIRE(at != std::string::npos);
    const std::string body = script.substr(at, script.find(";;\n", script.find("opts=", at)) - at);
    for (const std::string& opt : option_names(help(dir, {sub}))) {
      INFO("weave " << sub << " " << opt);
      CHECK(std::regex_search(body, std::regex("[\" ]" + opt + "[\" ]")));
    }
  }
}

TEST_CASE("docs cli: the built pages and completion are what the binary generates now", "[cli][docs]") {
  TempDir dir("docs-fresh");
  const ProcessResult man = test::run({test::weave_exe(), "--generate-man", dir.file("man")}, dir.path().string());
  REQUIRE(man.exit_code == 0);
  std::size_t pages = 0;
  for (const auto& e : fs::directory_iterator(dir.file("man"))) {
    ++pages;
    INFO(e.path().filename());
    CHECK(slurp(e.path()) == slurp(fs::path(WEAVE_MAN_DIR) / e.path().filename()));
  }
  CHECK(pages == subcommand_names(help(dir, {})).size() + 1);
  const ProcessResult comp = test::run({test::weave_exe(), "--generate-completion", dir.file("c")}, dir.path().string());
  REQUIRE(comp.exit_code == 0);
  CHECK(slurp(dir.file("c")) == slurp(WEAVE_COMPLETION));
}

TEST_CASE("docs cli: --version prints project(VERSION), with the checkout's git description when there is one", "[cli][docs]") {
  TempDir dir("docs-version");
  const ProcessResult r = test::run({test::weave_exe(), "--version"}, dir.path().string());
  CHECK(r.exit_code == 0);
  CHECK(std::regex_match(r.out, std::regex("weave " + std::regex_replace(std::string(WEAVE_PROJECT_VERSION), std::regex(R"(\.)"), R"(\.)") +
                                           "( \\(git [0-9A-Za-z._-]+\\))?\n")));
  CHECK_THAT(slurp(fs::path(WEAVE_MAN_DIR) / "weave.1"), Catch::Contains("\"weave " WEAVE_PROJECT_VERSION "\""));
}
