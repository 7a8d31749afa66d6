// Diagnostics: formatting, source line lookup, and the error types.
#include "weave/diag/diagnostics.hpp"

#include <algorithm>

#include <fmt/core.h>

namespace weave::diag {

SourceFile::SourceFile(std::string path, std::string text) : path_(std::move(path)), text_(std::move(text)) {
  starts_.push_back(0);
  for (std::size_t i = 0; i < text_.size(); ++i)
    if (text_[i] == '\n' && i + 1 < text_.size()) starts_.push_back(i + 1);
  if (text_.empty()) starts_.clear();
}

SourcePtr SourceFile::load(const std::string& path, InputKind kind) {
  std::string text = read_input(path, kind);
  return std::make_shared<const SourceFile>(path == "-" ? "<stdin>" : path, std::move(text));
}

std::string_view SourceFile::line(int line) const {
  if (line < 1 || line > line_count()) return {};
  std::size_t b = starts_[static_cast<std::size_t>(line - 1)];
  std::size_t e = text_.find('\n', b);
  if (e == std::string::npos) e = text_.size();
  if (e > b && text_[e - 1] == '\r') --e;
  return std::string_view(text_).substr(b, e - b);
}

std::pair<int, int> SourceFile::position(std::size_t offset) const {
  if (starts_.empty()) return {1, 1};
  auto it = std::upper_bound(starts_.begin(), starts_.end(), offset);
  int line = static_cast<int>(it - starts_.begin());
  return {line, static_cast<int>(offset - starts_[static_cast<std::size_t>(line - 1)]) + 1};
}

Diagnostic Diagnostic::at(Severity severity, const SourceFile& src, int line, int column, std::string message) {
  Diagnostic d;
  d.severity = severity;
  d.where = Location{src.path(), line, column};
  d.message = std::move(message);
  d.snippet = std::string(src.line(line));
  return d;
}

Diagnostic Diagnostic::at(Severity severity, Location where, std::string message) {
  Diagnostic d;
  d.severity = severity;
  d.where = std::move(where);
  d.message = std::move(message);
  return d;
}

namespace {
const char* severity_name(Severity s) {
  switch (s) {
    case Severity::error: return "error";
    case Severity::warning: return "warning";
    case Severity::note: return "note";
  }
  return "error";
}

// Length of the valid UTF-8 sequence starting at s[i], or 0 when it is not one.
std::size_t utf8_length(std::string_view s, std::size_t i) {
  auto u = static_cast<unsigned char>(s[i]);
  std::size_t n = u < 0x80 ? 1 : (u >> 5) == 0x6 ? 2 : (u >> 4) == 0xe ? 3 : (u >> 3) == 0x1e ? 4 : 0;
  if (n == 0 || i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k)
    if ((static_cast<unsigned char>(s[i + k]) >> 6) != 0x2) return 0;
  return n;
}

// The snippet as shown, and the caret line under byte column `column` (0: none). Control
// bytes, C1 controls and invalid UTF-8 are shown escaped (`\x1b`), never raw, so a binary file
// cannot drive the terminal; tabs are kept. A line that is mostly such bytes is not text: it
// is summarised instead of echoed. At most 200 bytes are shown.
std::pair<std::string, std::string> render_snippet(std::string_view s, int column) {
  const std::size_t limit = std::min<std::size_t>(s.size(), 200);
  std::string out, caret;
  std::size_t escaped = 0;
  const std::size_t col = column > 0 ? static_cast<std::size_t>(column) - 1 : std::string_view::npos;
  for (std::size_t i = 0; i < limit;) {
    const auto u = static_cast<unsigned char>(s[i]);
    std::size_t n = utf8_length(s, i);
    const bool control = n == 1 && ((u < 0x20 && s[i] != '\t') || u == 0x7f);
    const bool c1 = n == 2 && u == 0xc2 && static_cast<unsigned char>(s[i + 1]) < 0xa0;
    if (n == 0 || control || c1) {
      const std::size_t bytes = n == 0 ? 1 : n;
      for (std::size_t k = 0; k < bytes; ++k) {
        out += fmt::format("\\x{:02x}", static_cast<unsigned char>(s[i + k]));
        if (i + k < col) caret += "    ";
      }
      escaped += bytes;
      i += bytes;
    } else {
      out.append(s.substr(i, n));
      if (i < col) caret.push_back(s[i] == '\t' ? '\t' : ' ');
      i += n;
    }
  }
  if (s.size() > limit) out += "...";
  if (escaped * 4 > limit && limit >= 8)
    return {fmt::format("({} bytes of binary data, not shown: this is not a text file)", s.size()), std::string()};
  if (column <= 0) return {out, std::string()};
  return {out, caret + "^"};
}
}  // namespace

std::string format(const Diagnostic& d) {
  std::string head = d.where.file.empty() ? std::string("weave") : d.where.file;
  if (d.where.line > 0) {
    head += fmt::format(":{}", d.where.line);
    if (d.where.column > 0) head += fmt::format(":{}", d.where.column);
  }
  std::string out = fmt::format("{}: {}: {}\n", head, severity_name(d.severity), d.message);
  if (!d.snippet.empty()) {
    const auto [line, caret] = render_snippet(d.snippet, d.where.column);
    out += "  " + line + "\n";
    if (!caret.empty()) out += "  " + caret + "\n";
  }
  return out;
}

void Diagnostics::error(const SourceFile& src, int line, int column, std::string message) {
  add(Diagnostic::at(Severity::error, src, line, column, std::move(message)));
}
void Diagnostics::warning(const SourceFile& src, int line, int column, std::string message) {
  add(Diagnostic::at(Severity::warning, src, line, column, std::move(message)));
}
void Diagnostics::error(Location where, std::string message) {
  add(Diagnostic::at(Severity::error, std::move(where), std::move(message)));
}
void Diagnostics::warning(Location where, std::string message) {
  add(Diagnostic::at(Severity::warning, std::move(where), std::move(message)));
}
void Diagnostics::note(Location where, std::string message) {
  add(Diagnostic::at(Severity::note, std::move(where), std::move(message)));
}
void Diagnostics::append(const Diagnostics& other) {
  items_.insert(items_.end(), other.items_.begin(), other.items_.end());
}
void add_snippets(Diagnostics& diags, const std::vector<SourcePtr>& sources) {
  Diagnostics out;
  for (Diagnostic d : diags.items()) {
    if (d.snippet.empty() && d.where.line > 0)
      for (const auto& src : sources)
        if (src && src->path() == d.where.file) {
          d.snippet = std::string(src->line(d.where.line));
          break;
        }
    out.add(std::move(d));
  }
  diags = std::move(out);
}

bool Diagnostics::has_errors() const { return error_count() > 0; }
std::size_t Diagnostics::error_count() const {
  return static_cast<std::size_t>(std::count_if(items_.begin(), items_.end(),
                                                [](const Diagnostic& d) { return d.severity == Severity::error; }));
}
Diagnostics Diagnostics::without_notes() const {
  Diagnostics out;
  bool explains = false;  // the last item kept was an error or warning, or one of its notes
  for (const Diagnostic& d : items_) {
    if (d.severity != Severity::note) explains = true;
    else if (!explains) continue;
    out.add(d);
  }
  return out;
}

std::string Diagnostics::str() const {
  std::string out;
  for (const auto& d : items_) out += format(d);
  return out;
}
void Diagnostics::print(std::FILE* out) const { std::fputs(str().c_str(), out); }

namespace {
std::string first_message(const Diagnostics& d) {
  return d.items().empty() ? std::string("error") : format(d.items().front());
}
Diagnostics single(Diagnostic d) {
  Diagnostics ds;
  ds.add(std::move(d));
  return ds;
}
}  // namespace

UserError::UserError(Diagnostics diags) : std::runtime_error(first_message(diags)), diags_(std::move(diags)) {}
UserError::UserError(Diagnostic d) : UserError(single(std::move(d))) {}
UserError::UserError(const std::string& message) : UserError(Diagnostic::at(Severity::error, Location{}, message)) {}

void internal_error(const char* file, int line, const std::string& what) {
  throw InternalError(fmt::format("internal error (a bug in weave, please report it) at {}:{}: {}", file, line, what));
}

}  // namespace weave::diag
