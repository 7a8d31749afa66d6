// Diagnostics shared by every layer: located messages, user errors versus internal errors.
#pragma once

#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "weave/diag/read_input.hpp"

namespace weave::diag {

/// A text file held in memory, with line lookup for carets.
/// `path` is what diagnostics print (as given by the user, not canonicalised).
class SourceFile {
public:
  SourceFile(std::string path, std::string text);
  /// Reads a file through read_input() (type check, `kind`'s size limit); throws UserError
  /// located at the file ("FILE: error: cannot read recipe: reason") when it cannot.
  static std::shared_ptr<const SourceFile> load(const std::string& path, InputKind kind = InputKind::recipe);

  const std::string& path() const { return path_; }
  const std::string& text() const { return text_; }
  /// Number of lines (a final line without '\n' counts).
  int line_count() const { return static_cast<int>(starts_.size()); }
  /// 1-based line text without its end of line; empty when out of range.
  std::string_view line(int line) const;
  /// 1-based line and column (in bytes) of a byte offset.
  std::pair<int, int> position(std::size_t offset) const;

private:
  std::string path_;
  std::string text_;
  std::vector<std::size_t> starts_;
};
using SourcePtr = std::shared_ptr<const SourceFile>;

enum class Severity { error, warning, note };

/// Where a message points. line/column are 1-based; 0 means "not meaningful"
/// (a whole file, or a line without a column).
struct Location {
  std::string file;
  int line = 0;
  int column = 0;
};

/// One message. `snippet` is the offending source line (may be empty); the caret
/// is printed under `column` when both are present.
struct Diagnostic {
  Severity severity = Severity::error;
  Location where;
  std::string message;
  std::string snippet;

  /// A diagnostic at (line, column) of `src`, with the source line as snippet.
  static Diagnostic at(Severity severity, const SourceFile& src, int line, int column,
                       std::string message);
  static Diagnostic at(Severity severity, Location where, std::string message);
};

/// `FILE:LINE:COL: error: message`, then the source line and a caret line.
/// Every line ends with '\n'.
std::string format(const Diagnostic& d);

/// An ordered collection of diagnostics (the REPL and tests read them as values).
class Diagnostics {
public:
  void add(Diagnostic d) { items_.push_back(std::move(d)); }
  void error(const SourceFile& src, int line, int column, std::string message);
  void warning(const SourceFile& src, int line, int column, std::string message);
  void error(Location where, std::string message);
  void warning(Location where, std::string message);
  void note(Location where, std::string message);
  void append(const Diagnostics& other);

  bool has_errors() const;
  std::size_t error_count() const;
  bool empty() const { return items_.empty(); }
  const std::vector<Diagnostic>& items() const { return items_; }
  /// The same without the notes that stand alone (a note right after an error or warning,
  /// or after one of its notes, explains it and stays): what `-q` prints.
  Diagnostics without_notes() const;
  /// All diagnostics formatted, in order.
  std::string str() const;
  void print(std::FILE* out = stderr) const;

private:
  std::vector<Diagnostic> items_;
};

/// Fills in the source line of every diagnostic that has a line but no snippet and points
/// into one of `sources` (matched by path as printed). Later stages (geometry, compiler)
/// only know a Location; this is the one place their diagnostics get a caret.
void add_snippets(Diagnostics& diags, const std::vector<SourcePtr>& sources);

/// Bad input from the user (recipe, mesh, map, W-code, link bytes): exit code 1.
class UserError : public std::runtime_error {
public:
  explicit UserError(Diagnostics diags);
  explicit UserError(Diagnostic d);
  /// A message without a location (e.g. a command-line problem about a file).
  explicit UserError(const std::string& message);
  const Diagnostics& diagnostics() const { return diags_; }

private:
  Diagnostics diags_;
};

/// A broken invariant inside weave: a bug, exit code 3.
class InternalError : public std::logic_error {
public:
  using std::logic_error::logic_error;
};

[[noreturn]] void internal_error(const char* file, int line, const std::string& what);

}  // namespace weave::diag

/// Checks an internal invariant; failure is a bug in weave, never a user error.
#define WEAVE_ASSERT(cond, msg)                                                     \
  do {                                                                             \
    if (!(cond)) ::weave::diag::internal_error(__FILE__, __LINE__,                 \
                                               std::string("assertion `" #cond "` failed: ") + (msg)); \
  } while (0)
