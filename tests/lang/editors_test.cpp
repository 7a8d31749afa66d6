// The editor files under editors/ agree with the grammar: the same keywords, the same words that end a value.
#include <catch2/catch.hpp>

#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "data_path.hpp"
#include "slurp.hpp"

namespace {

using Words = std::set<std::string>;

std::string read(const std::string& rel) {
  const std::string text = weave::test::slurp(weave::test::source_path(rel));
  REQUIRE_FALSE(text.empty());
  return text;
}

// The grammar's keywords: kw_NAME -> its word, from `struct kw_x : keyword<TAO_PEGTL_STRING("x")>`.
std::map<std::string, std::string> grammar_keywords() {
  const std::string g = read("lang/include/weave/lang/grammar.hpp");
  std::map<std::string, std::string> out;
  const std::regex kw(R"re(struct (kw_\w+) : keyword<TAO_PEGTL_STRING\("(\w+)"\)>)re");
  for (auto it = std::sregex_iterator(g.begin(), g.end(), kw); it != std::sregex_iterator(); ++it)
    out[(*it)[1]] = (*it)[2];
  return out;
}

// The words of the kw_* rules listed in grammar rule `rule` (`struct rule ... pegtl::sor<kw_a, kw_b>`).
Words grammar_rule_words(const std::string& rule) {
  const std::string g = read("lang/include/weave/lang/grammar.hpp");
  const auto kws = grammar_keywords();
  std::smatch m;
  REQUIRE(std::regex_search(g, m, std::regex("struct " + rule + R"(\s*:[^;]*?pegtl::sor<([^>]*)>)")));
  Words out;
  const std::string list = m[1];
  const std::regex name(R"(kw_\w+)");
  for (auto it = std::sregex_iterator(list.begin(), list.end(), name); it != std::sregex_iterator(); ++it)
    out.insert(kws.at(it->str()));
  return out;
}

Words words_in(const std::string& text, const std::regex& separator = std::regex(R"(\s+)")) {
  Words out;
  for (auto it = std::sregex_token_iterator(text.begin(), text.end(), separator, -1); it != std::sregex_token_iterator(); ++it)
    if (!it->str().empty()) out.insert(it->str());
  return out;
}

// The words of `syn keyword GROUP ...` in the Vim syntax file.
Words vim_keywords(const std::string& group) {
  const std::string vim = read("editors/vim/syntax/weave.vim");
  std::smatch m;
  REQUIRE(std::regex_search(vim, m, std::regex("\\nsyn keyword " + group + " ([^\\n]*)")));
  Words w = words_in(m[1]);
  w.erase("contained");
  return w;
}

// The alternatives of the first `\b(a|b|c)\b` group in a TextMate regex.
Words alternatives(const std::string& pattern, const std::string& open = "(") {
  const auto from = pattern.find(open);
  REQUIRE(from != std::string::npos);
  const auto to = pattern.find(')', from);
  return words_in(pattern.substr(from + open.size(), to - from - open.size()), std::regex(R"(\|)"));
}

nlohmann::json textmate() { return nlohmann::json::parse(read("editors/weave.tmLanguage.json")); }

}  // namespace

TEST_CASE("editors: the Vim syntax file's keywords are the grammar's", "[editors]") {
  const auto kws = grammar_keywords();
  REQUIRE(kws.size() >= 17);
  Words all;
  for (const auto& [rule, word] : kws) all.insert(word);
  const Words declarations = grammar_rule_words("declaration_keyword");
  CHECK(declarations == Words{"import", "machine", "material", "piece", "builtin"});
  CHECK(vim_keywords("weaveDeclaration") == declarations);
  Words rest;
  for (const auto& w : all)
    if (!declarations.count(w)) rest.insert(w);
  CHECK(vim_keywords("weaveKeyword") == rest);
  // A unit is any name but the words that end a value (grammar::reserved_word).
  const std::string vim = read("editors/vim/syntax/weave.vim");
  std::smatch m;
  REQUIRE(std::regex_search(vim, m, std::regex(R"re(syn match weaveUnit "\\<\\\(([^)]*)\\\)\\@!)re")));
  CHECK(words_in(m[1], std::regex(R"(\\\|)")) == grammar_rule_words("reserved_word"));
}

TEST_CASE("editors: the TextMate grammar's keywords are the grammar's, and its patterns match what they should", "[editors]") {
  const auto j = textmate();
  CHECK(j.at("scopeName") == "source.weave");
  const auto& kw = j.at("repository").at("keyword").at("patterns");
  REQUIRE(kw.size() == 2);
  CHECK(alternatives(kw[0].at("match")) == grammar_rule_words("declaration_keyword"));
  Words all;
  for (const auto& [rule, word] : grammar_keywords()) all.insert(word);
  Words rest;
  for (const auto& w : all)
    if (!grammar_rule_words("declaration_keyword").count(w)) rest.insert(w);
  CHECK(alternatives(kw[1].at("match")) == rest);
  const std::string number = j.at("repository").at("number").at("match");
  CHECK(alternatives(number, "(?!(?:") == grammar_rule_words("reserved_word"));

  // The patterns use what Oniguruma and ECMAScript share, so std::regex can try them.
  std::smatch m;
  const std::regex num(number);
  const std::string stitch = "2 mm by 1.04 mm";
  REQUIRE(std::regex_search(stitch, m, num));
  CHECK(m[1] == "2");
  CHECK(m[2] == "mm");
  const std::string every = "warp[every 7 from center]";
  REQUIRE(std::regex_search(every, m, num));
  CHECK(m[1] == "7");
  CHECK(m[2] == "");
  const std::string range = "after rows 80..90";
  REQUIRE(std::regex_search(range, m, num));
  CHECK(m[1] == "80");
  const std::regex kw1(kw[1].at("match").get<std::string>());
  CHECK_FALSE(std::regex_search(std::string("warps = 200"), kw1));
  CHECK(std::regex_search(std::string("warp[3] = cotton"), kw1));
  const std::regex decl(j.at("repository").at("declaration").at("match").get<std::string>());
  const std::string head = "machine wide : prototype {";
  REQUIRE(std::regex_search(head, m, decl));
  CHECK(m[2] == "wide");
  CHECK(m[4] == "prototype");
  const std::string comment = "  warp = cotton  # a comment";
  REQUIRE(std::regex_search(comment, m, std::regex(j.at("repository").at("comment").at("match").get<std::string>())));
  CHECK(m[0] == "# a comment");
}

TEST_CASE("editors: the VS Code manifest and the Vim filetype files point at the grammar and at .weave", "[editors]") {
  const auto pkg = nlohmann::json::parse(read("editors/package.json"));
  const auto& g = pkg.at("contributes").at("grammars").at(0);
  CHECK(g.at("scopeName") == textmate().at("scopeName"));
  CHECK(std::filesystem::exists(weave::test::source_path("editors/" + g.at("path").get<std::string>())));
  const auto& lang = pkg.at("contributes").at("languages").at(0);
  CHECK(lang.at("extensions") == nlohmann::json::array({".weave"}));
  CHECK(std::filesystem::exists(weave::test::source_path("editors/" + lang.at("configuration").get<std::string>())));
  CHECK(nlohmann::json::parse(read("editors/language-configuration.json")).at("comments").at("lineComment") == "#");
  CHECK_THAT(read("editors/vim/ftdetect/weave.vim"), Catch::Contains("*.weave setfiletype weave"));
  CHECK_THAT(read("editors/vim/syntax/weave.vim"), Catch::Contains("let b:current_syntax = \"weave\""));
  CHECK_THAT(read("editors/vim/ftplugin/weave.vim"), Catch::Contains("systemlist(\"weave fmt - 2>\""));
}
