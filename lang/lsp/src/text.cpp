// UTF-16 position mapping over UTF-8 text, and incremental edits.
#include "weave/lsp/text.hpp"

#include <algorithm>

namespace weave::lsp {

namespace {

// Length in bytes of the UTF-8 sequence starting at `i`, and its UTF-16 length; a byte that
// does not start a valid sequence counts as one byte, one unit.
std::pair<std::size_t, int> sequence(std::string_view text, std::size_t i) {
  const auto c = static_cast<unsigned char>(text[i]);
  const std::size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 1;
  if (i + n > text.size()) return {1, 1};
  for (std::size_t k = 1; k < n; ++k)
    if ((static_cast<unsigned char>(text[i + k]) >> 6) != 0x2) return {1, 1};
  return {n, n == 4 ? 2 : 1};
}

}  // namespace

Lines::Lines(std::string_view text) : text_(text) {
  starts_.push_back(0);
  for (std::size_t i = 0; i < text.size(); ++i)
    if (text[i] == '\n') starts_.push_back(i + 1);
}

std::size_t Lines::offset_of(Position p) const {
  if (p.line < 0) return 0;
  if (static_cast<std::size_t>(p.line) >= starts_.size()) return text_.size();
  std::size_t i = starts_[static_cast<std::size_t>(p.line)];
  int units = 0;
  while (i < text_.size() && text_[i] != '\n' && units < p.character) {
    const auto [bytes, u] = sequence(text_, i);
    if (units + u > p.character) break;
    units += u;
    i += bytes;
  }
  return i;
}

Position Lines::position_of(std::size_t offset) const {
  offset = std::min(offset, text_.size());
  const auto it = std::upper_bound(starts_.begin(), starts_.end(), offset) - 1;
  Position p;
  p.line = static_cast<int>(it - starts_.begin());
  for (std::size_t i = *it; i < offset;) {
    const auto [bytes, u] = sequence(text_, i);
    if (i + bytes > offset) break;
    p.character += u;
    i += bytes;
  }
  return p;
}

Position Lines::position_of_column(int line, int column) const {
  if (line < 1) return {};
  if (static_cast<std::size_t>(line) > starts_.size()) return end();
  const std::size_t start = starts_[static_cast<std::size_t>(line - 1)];
  const std::size_t eol = std::min(text_.find('\n', start), text_.size());
  return position_of(std::min(start + static_cast<std::size_t>(std::max(column - 1, 0)), eol));
}

std::size_t offset_of(std::string_view text, Position p) { return Lines(text).offset_of(p); }
Position position_of(std::string_view text, std::size_t offset) { return Lines(text).position_of(offset); }
Position position_of_column(std::string_view text, int line, int column) { return Lines(text).position_of_column(line, column); }

void apply_change(std::string& text, const Range& range, std::string_view replacement) {
  const Lines lines(text);
  const std::size_t from = lines.offset_of(range.start);
  const std::size_t to = std::max(from, lines.offset_of(range.end));
  text.replace(from, to - from, replacement);
}

}  // namespace weave::lsp
