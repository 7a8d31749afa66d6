// Diagnostics: formatting, source line lookup, and the error types.
#include "weave/diag/diagnostics.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include <fmt/core.h>

namespace weave::diag {

SourceFile::SourceFile(std::string path, std::string text) : path_(std::move(path)), text_(std::move(text)) {
  starts_.push_back(0);
  for (std::size_t i = 0; i < text_.size(); ++i)
    if (text_[i] == '\n' && i + 1 < text_.size()) starts_.push_back(i + 1);
  if (text_.empty()) starts_.clear();
}

SourcePtr SourceFile::load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UserError(Diagnostic::at(Severity::error, Location{path, 0, 0},
                                          fmt::format("cannot read file: {}", std::strerror(errno))));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw UserError(Diagnostic::at(Severity::error, Location{path, 0, 0}, "read error"));
  return std::make_shared<const SourceFile>(path, ss.str());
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

// Control bytes and invalid UTF-8 (binary garbage) are shown as '?', one per byte so the
// caret (a byte column) still lines up; tabs are kept.
std::string printable(std::string_view s) {
  std::string out;
  const std::size_t limit = std::min<std::size_t>(s.size(), 200);
  for (std::size_t i = 0; i < limit;) {
    auto u = static_cast<unsigned char>(s[i]);
    std::size_t n = utf8_length(s, i);
    if (n == 1 && ((u < 0x20 && s[i] != '\t') || u == 0x7f)) n = 0;
    if (n == 0) {
      out.push_back('?');
      ++i;
    } else {
      out.append(s.substr(i, n));
      i += n;
    }
  }
  if (s.size() > limit) out += "...";
  return out;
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
    std::string line = printable(d.snippet);
    out += "  " + line + "\n";
    if (d.where.column > 0) {
      std::string caret;
      // One caret cell per shown character before the (byte) column.
      std::string_view raw(d.snippet);
      std::size_t col = std::min<std::size_t>(static_cast<std::size_t>(d.where.column) - 1, raw.size());
      for (std::size_t i = 0; i < col;) {
        std::size_t n = std::max<std::size_t>(utf8_length(raw, i), 1);
        caret.push_back(raw[i] == '\t' ? '\t' : ' ');
        i += n;
      }
      out += "  " + caret + "^\n";
    }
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
