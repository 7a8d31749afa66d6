// The server's view of one open recipe and of the standard library, and the lexer the features share.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "weave/diag/diagnostics.hpp"
#include "weave/lang/ast.hpp"
#include "weave/lang/front_end.hpp"
#include "weave/lsp/text.hpp"
#include "weave/lsp/transport.hpp"

namespace weave::lsp {

/// At most this many diagnostics are published for a document (then one saying how many more).
inline constexpr std::size_t kMaxPublished = 100;

/// Documents longer than this are not analysed as you type (the front end takes seconds on
/// megabytes of errors, and the server must stay responsive); they get one diagnostic saying so.
/// Real recipes are a few kilobytes.
inline constexpr std::size_t kMaxAnalysedBytes = 1u << 20;

/// What the standard library offers, read once: the prelude's built-in surfaces and sources
/// (their declared parameters), the module names, and a recipe of the prelude alone (its
/// materials and machines) for documents that never analysed cleanly.
struct Library {
  explicit Library(const lang::LoadOptions& load);
  std::string stdlib;
  lang::LoadOptions load;
  std::shared_ptr<const lang::ast::File> prelude;  ///< `builtin surface/source` declarations
  std::vector<std::string> modules;
  const lang::ast::Decl* function(std::string_view name) const;
};

struct Document {
  std::string uri;
  std::string path;  ///< what diagnostics print, and where relative imports resolve
  std::string text;
  long long version = 0;
  bool dirty = true;  ///< changed since it was last analysed
  std::vector<diag::Diagnostic> front;    ///< the front end's diagnostics of the current text
  std::vector<diag::Diagnostic> compile;  ///< the last background compile's, for the saved text
  /// The latest recipe that analysed without errors (or the imports alone analysed), for
  /// hover, completion and definition while the text has errors.
  std::shared_ptr<const lang::Recipe> recipe;
  json published = json::array();  ///< the LSP diagnostics last sent
};

/// file:///a%20b/c.weave <-> /a b/c.weave; another scheme keeps its path part.
std::string uri_to_path(const std::string& uri);
std::string path_to_uri(const std::string& path);

/// A token of recipe text; comments are skipped, strings are one token with their quotes.
struct Token {
  enum class Kind { ident, number, string, punct };
  Kind kind;
  std::size_t begin;
  std::size_t end;
};
std::vector<Token> lex(std::string_view text);

/// Analyses the document's text (front end only), keeping its diagnostics and recipe.
void analyse(Document& doc, const Library& lib);
/// The document's diagnostics (front end, then background compile) as LSP diagnostics.
json lsp_diagnostics(const Document& doc);

/// The features, over the current text of `doc`; each returns the LSP result.
json hover(const Document& doc, const Library& lib, Position at);
json completion(const Document& doc, const Library& lib, Position at);
json definition(const Document& doc, const Library& lib, Position at);
json references(const Document& doc, const Library& lib, Position at, bool include_declaration);
json document_symbols(const Document& doc);
json formatting(const Document& doc);
json code_actions(const Document& doc, Range range);

/// The keywords hover documents (the grammar's kw_* words; tests hold the two lists together).
std::vector<std::string> documented_keywords();

/// JSON for LSP positions and ranges.
json to_json(Position p);
json to_json(const Range& r);
Position position_from(const json& j);  ///< throws json::exception on a wrong shape
Range range_from(const json& j);

}  // namespace weave::lsp
