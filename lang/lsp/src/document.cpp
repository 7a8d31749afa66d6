// Documents: analysis through the front end, LSP diagnostics with ranges and related notes, the shared lexer.
#include "document.hpp"

#include <algorithm>
#include <filesystem>
#include <regex>

#include <fmt/core.h>

#include "weave/lang/parse.hpp"
#include "weave/lang/vocabulary.hpp"

namespace weave::lsp {

namespace fs = std::filesystem;

namespace {

bool ident_char(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_'; }
bool digit(char c) { return c >= '0' && c <= '9'; }

// The end of the token that starts at `at` (the range a diagnostic underlines): a word, a
// number, a string, else one character; nothing at the end of a line.
std::size_t token_end(std::string_view text, std::size_t at) {
  if (at >= text.size() || text[at] == '\n') return at;
  std::size_t i = at;
  if (text[i] == '"') {
    ++i;
    while (i < text.size() && text[i] != '"' && text[i] != '\n') ++i;
    return i < text.size() && text[i] == '"' ? i + 1 : i;
  }
  if (digit(text[i]) || (text[i] == '-' && i + 1 < text.size() && digit(text[i + 1]))) {
    ++i;
    while (i < text.size() && (digit(text[i]) || text[i] == '.' || text[i] == 'e' || text[i] == 'E')) ++i;
    return i;
  }
  if (ident_char(text[i])) {
    while (i < text.size() && ident_char(text[i])) ++i;
    return i;
  }
  return i + 1;
}

Range range_at(const Document& doc, const Lines& lines, int line, int column) {
  if (column < 1) {
    const Position start{std::max(line - 1, 0), 0};
    const std::size_t off = lines.offset_of(start);
    const std::size_t eol = std::min(doc.text.find('\n', off), doc.text.size());
    return {start, lines.position_of(eol)};
  }
  const Position start = lines.position_of_column(line, column);
  return {start, lines.position_of(token_end(doc.text, lines.offset_of(start)))};
}

// A range in another file, whose text the server does not hold: columns are taken as they are
// (the standard library is ASCII).
Range range_elsewhere(const diag::Location& where) {
  const Position p{std::max(where.line - 1, 0), std::max(where.column - 1, 0)};
  return {p, p};
}

int severity_code(diag::Severity s) { return s == diag::Severity::error ? 1 : s == diag::Severity::warning ? 2 : 3; }

std::shared_ptr<const lang::Recipe> baseline(const Document& doc, const Library& lib) {
  diag::Diagnostics ignored;
  const lang::ast::File file = lang::parse(std::make_shared<const diag::SourceFile>(doc.path, doc.text), ignored);
  std::string imports;
  for (const auto& d : file.decls)
    if (d.kind == lang::ast::Decl::Kind::import) imports += "import \"" + d.name + "\"\n";
  for (const std::string& text : {imports, std::string()}) {
    try {
      return std::make_shared<const lang::Recipe>(lang::analyze_text(doc.path, text, lib.load));
    } catch (const diag::UserError&) {
    }
  }
  return nullptr;
}

}  // namespace

Library::Library(const lang::LoadOptions& options) : stdlib(lang::stdlib_dir(options)), load(options) {
  load.stdlib_dir = stdlib;  // found once, not at each analysis (it probes the file system)
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(stdlib, ec))
    if (e.path().extension() == ".weave" && e.path().stem() != "prelude") modules.push_back(e.path().stem().string());
  std::sort(modules.begin(), modules.end());
  try {
    diag::Diagnostics diags;
    prelude = lang::parse_shared(diag::SourceFile::load((fs::path(stdlib) / "prelude.weave").string()), diags, true);
  } catch (const diag::UserError&) {
    prelude = std::make_shared<const lang::ast::File>();  // no stdlib: every recipe says so in its diagnostics
  }
}

const lang::ast::Decl* Library::function(std::string_view name) const {
  for (const auto& d : prelude->decls)
    if (d.kind == lang::ast::Decl::Kind::function && d.name == name) return &d;
  return nullptr;
}

std::string uri_to_path(const std::string& uri) {
  std::string rest = uri;
  if (rest.rfind("file://", 0) == 0) rest = rest.substr(7);
  else if (const auto colon = rest.find(':'); colon != std::string::npos) rest = rest.substr(colon + 1);
  std::string out;
  for (std::size_t i = 0; i < rest.size(); ++i) {
    auto hex = [](char c) { return c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : c >= 'A' && c <= 'F' ? c - 'A' + 10 : -1; };
    if (rest[i] == '%' && i + 2 < rest.size() && hex(rest[i + 1]) >= 0 && hex(rest[i + 2]) >= 0) {
      out += static_cast<char>(hex(rest[i + 1]) * 16 + hex(rest[i + 2]));
      i += 2;
    } else {
      out += rest[i];
    }
  }
  // A NUL would cut the path short for the system: spell it as the URI did.
  if (out.empty() || out.find('\0') != std::string::npos) return "untitled.weave";
  return out;
}

std::string path_to_uri(const std::string& path) {
  std::string out = "file://";
  const std::string abs = fs::path(path).is_absolute() ? path : (fs::current_path() / path).lexically_normal().string();
  for (const unsigned char c : abs) {
    if (ident_char(static_cast<char>(c)) || c == '/' || c == '-' || c == '.' || c == '~') out += static_cast<char>(c);
    else out += fmt::format("%{:02X}", c);
  }
  return out;
}

std::vector<Token> lex(std::string_view text) {
  std::vector<Token> out;
  std::size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '#') {
      while (i < text.size() && text[i] != '\n') ++i;
    } else if (c == ' ' || c == '\t' || c == '\r' || c == '\n') {
      ++i;
    } else if (c == '"') {
      const std::size_t b = i++;
      while (i < text.size() && text[i] != '"' && text[i] != '\n') ++i;
      if (i < text.size() && text[i] == '"') ++i;
      out.push_back({Token::Kind::string, b, i});
    } else if (digit(c) || (c == '-' && i + 1 < text.size() && digit(text[i + 1]))) {
      const std::size_t b = i;
      i = token_end(text, i);
      out.push_back({Token::Kind::number, b, i});
    } else if (ident_char(c)) {
      const std::size_t b = i;
      while (i < text.size() && ident_char(text[i])) ++i;
      out.push_back({Token::Kind::ident, b, i});
    } else {
      out.push_back({Token::Kind::punct, i, i + 1});
      ++i;
    }
  }
  return out;
}

void analyse(Document& doc, const Library& lib) {
  doc.front.clear();
  doc.dirty = false;
  if (doc.text.size() > kMaxAnalysedBytes) {
    doc.front = {diag::Diagnostic::at(
        diag::Severity::warning, diag::Location{doc.path, 1, 0},
        fmt::format("this document is {:.1f} MiB: the language server analyses recipes up to {} MiB as you type; run "
                    "`weave compile` for its diagnostics",
                    static_cast<double>(doc.text.size()) / (1 << 20), kMaxAnalysedBytes >> 20))};
    return;
  }
  try {
    lang::Recipe r = lang::analyze_text(doc.path, doc.text, lib.load);
    doc.front = r.warnings.items();
    doc.recipe = std::make_shared<const lang::Recipe>(std::move(r));
  } catch (const diag::UserError& e) {
    doc.front = e.diagnostics().items();
    if (!doc.recipe) doc.recipe = baseline(doc, lib);
  } catch (const diag::InternalError& e) {
    doc.front = {diag::Diagnostic::at(diag::Severity::error, diag::Location{doc.path, 1, 0},
                                      std::string("internal error (a bug in weave, please report it): ") + e.what())};
  }
}

json lsp_diagnostics(const Document& doc) {
  static const std::regex did_you_mean("did you mean `([^`]+)`\\?");
  const Lines lines(doc.text);
  json out = json::array();
  std::size_t more = 0;
  auto add = [&](const std::vector<diag::Diagnostic>& items, const char* source) {
    for (const diag::Diagnostic& d : items) {
      if (out.size() >= kMaxPublished && (d.severity != diag::Severity::note || more)) {
        more += d.severity != diag::Severity::note;
        continue;
      }
      const bool here = d.where.file == doc.path;
      const Range range = here ? range_at(doc, lines, d.where.line, d.where.column) : Range{};
      json related = {{"location", {{"uri", path_to_uri(d.where.file)},
                                    {"range", to_json(here ? range : range_elsewhere(d.where))}}},
                      {"message", d.message}};
      if (d.severity == diag::Severity::note && !out.empty() && out.back()["source"] == source &&
          out.back()["severity"] != 3) {
        out.back()["relatedInformation"].push_back(related);
        continue;
      }
      if (out.size() >= kMaxPublished) continue;  // a note on its own past the limit
      json j = {{"range", to_json(range)}, {"severity", severity_code(d.severity)}, {"source", source},
                {"message", d.message}, {"relatedInformation", json::array()}};
      if (!here) {
        j["message"] = fmt::format("{}:{}:{}: {}", d.where.file, d.where.line, d.where.column, d.message);
        j["relatedInformation"].push_back(related);
      }
      std::smatch m;
      if (here && std::regex_search(d.message, m, did_you_mean)) j["data"] = {{"replacement", m[1].str()}};
      out.push_back(std::move(j));
    }
  };
  add(doc.front, "weave");
  add(doc.compile, "weave compile");
  if (more)
    out.push_back({{"range", to_json(Range{})}, {"severity", 3}, {"source", "weave"},
                   {"message", fmt::format("{} more diagnostics not shown", more)}});
  for (auto& j : out)
    if (j.contains("relatedInformation") && j["relatedInformation"].empty()) j.erase("relatedInformation");
  return out;
}

json to_json(Position p) { return {{"line", p.line}, {"character", p.character}}; }
json to_json(const Range& r) { return {{"start", to_json(r.start)}, {"end", to_json(r.end)}}; }
Position position_from(const json& j) {
  // A position is two unsigned integers; anything else is the client's mistake (invalid params),
  // and a huge one is clamped, never cast out of range.
  auto field = [&](const char* key) {
    const json& v = j.at(key);
    if (!v.is_number_integer()) throw json::type_error::create(302, std::string("`") + key + "` is not an integer", &v);
    const long long n = v.is_number_unsigned() ? static_cast<long long>(std::min<std::uint64_t>(v.get<std::uint64_t>(), 1u << 30))
                                               : v.get<long long>();
    return static_cast<int>(std::clamp<long long>(n, 0, 1 << 30));
  };
  return {field("line"), field("character")};
}
Range range_from(const json& j) { return {position_from(j.at("start")), position_from(j.at("end"))}; }

}  // namespace weave::lsp
