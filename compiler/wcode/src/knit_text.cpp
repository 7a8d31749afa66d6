// The `.knit` reader and writer.
#include "weave/diag/diagnostics.hpp"
#include "weave/wcode/knit_text.hpp"

#include <algorithm>

#include <fmt/core.h>

#include "bounded.hpp"

namespace weave::wcode {

namespace {

bool is_cell(char c) { return c == '.' || c == '#' || c == '>' || c == '<'; }

std::string_view trim_trailing_blanks(std::string_view s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

}  // namespace

KnitFile parse_knit(diag::SourcePtr source, std::size_t max_errors) {
  WEAVE_ASSERT(source != nullptr, "parse_knit needs a source");
  const diag::SourceFile& src = *source;
  const std::string& text = src.text();
  detail::BoundedDiagnostics diags(src.path(), max_errors);

  // Binary data first: one clear message instead of a screen of bad characters.
  auto bin = std::find_if(text.begin(), text.end(), detail::is_binary_byte);
  if (bin != text.end()) {
    auto [line, col] = src.position(static_cast<std::size_t>(bin - text.begin()));
    diags.error(
        src, line, col,
        fmt::format("not a text file ({} here); a .knit file is text: rows of . # > < cells", detail::show_byte(*bin)));
    throw diag::UserError(diags.finish());
  }

  std::vector<std::string_view> rows;  // top row first, as in the file
  std::vector<int> lines;
  std::size_t width = 0;
  int width_line = 0;
  detail::for_each_line(text, [&](int line, std::string_view l) {
    if (!l.empty() && l.front() == ';') return true;
    std::string_view cells = trim_trailing_blanks(l);
    if (cells.empty()) return true;
    for (std::size_t k = 0; k < cells.size(); ++k) {
      if (is_cell(cells[k])) continue;
      std::string hint = detail::bom_hint(src, line, k);
      if (!hint.empty()) hint = " (" + hint + ")";
      if (cells[k] == ' ' || cells[k] == '\t') hint = " (blanks are only allowed after the last cell)";
      if (cells[k] == '/' || cells[k] == '%') hint = " (comment lines start with ';')";
      diags.error(src, line, static_cast<int>(k) + 1,
                  fmt::format("bad cell {}: a cell is '.' (white), '#' (gray), '>' (stitch left to right) "
                              "or '<' (stitch right to left){}",
                              detail::show_byte(cells[k]), hint));
      break;  // one per line is enough
    }
    if (rows.empty()) {
      width = cells.size();
      width_line = line;
    } else if (cells.size() != width) {
      diags.error(src, line, static_cast<int>(std::min(cells.size(), width)) + 1,
                  fmt::format("ragged row: this row has {} cells but the first row (line {}) has {}; every row "
                              "must have the same width (pad with '.')",
                              cells.size(), width_line, width));
    }
    rows.push_back(cells);
    lines.push_back(line);
    return true;
  });

  if (rows.empty()) {
    diags.error(src, std::max(1, src.line_count()), 0,
                text.empty() ? "empty file: a .knit file needs at least one row of . # > < cells"
                             : "no rows: the file holds only comments or blank lines; a .knit file needs at "
                               "least one row of . # > < cells");
  }
  if (diags.errors() > 0) throw diag::UserError(diags.finish());

  const int n = static_cast<int>(rows.size());
  const int m = static_cast<int>(width);
  KnitFile out;
  out.source = std::move(source);
  out.map = KnitMap(n, m);
  out.row_lines.resize(rows.size());
  for (int k = 0; k < n; ++k) {
    int row = n - k;  // the first row line is the top row N
    out.row_lines[static_cast<std::size_t>(row - 1)] = lines[static_cast<std::size_t>(k)];
    for (int j = 1; j <= m; ++j)
      out.map.set(row, j, static_cast<Cell>(rows[static_cast<std::size_t>(k)][static_cast<std::size_t>(j - 1)]));
  }
  return out;
}

KnitFile load_knit(const std::string& path, std::size_t max_errors) {
  return parse_knit(diag::SourceFile::load(path, diag::InputKind::chart), max_errors);
}

std::string write_knit(const KnitMap& map, std::string_view comment) {
  std::string out;
  if (!comment.empty() && comment.back() == '\n') comment.remove_suffix(1);
  if (!comment.empty()) {
    std::size_t pos = 0;
    while (pos <= comment.size()) {
      std::size_t e = comment.find('\n', pos);
      if (e == std::string_view::npos) e = comment.size();
      std::string_view l = comment.substr(pos, e - pos);
      out += l.empty() ? std::string(";") : "; " + std::string(l);
      out += '\n';
      pos = e + 1;
      if (e == comment.size()) break;
    }
  }
  out.reserve(out.size() + static_cast<std::size_t>(map.rows()) * static_cast<std::size_t>(map.cols() + 1));
  for (int i = map.rows(); i >= 1; --i) {
    for (int j = 1; j <= map.cols(); ++j) out.push_back(static_cast<char>(map.at(i, j)));
    out.push_back('\n');
  }
  return out;
}

}  // namespace weave::wcode
