// An open document's text and LSP positions: 0-based lines and UTF-16 code units, as LSP 3.17 counts them.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace weave::lsp {

/// An LSP position: 0-based line and UTF-16 code unit within the line.
struct Position {
  int line = 0;
  int character = 0;
  bool operator==(const Position&) const = default;
};

struct Range {
  Position start;
  Position end;
};

/// The line starts of a text, for many lookups in one version of a document (each lookup is a
/// binary search plus a walk along one line). Holds a view: the text must outlive it.
class Lines {
public:
  explicit Lines(std::string_view text);
  /// As offset_of(), position_of() and position_of_column() below.
  std::size_t offset_of(Position p) const;
  Position position_of(std::size_t offset) const;
  Position position_of_column(int line, int column) const;
  /// The end of the text.
  Position end() const { return position_of(text_.size()); }

private:
  std::string_view text_;
  std::vector<std::size_t> starts_;
};

/// The byte offset of `p` in `text`. A line past the end gives the end of the text; a
/// character past the end of its line gives the line's end (the spec's rule). A position
/// inside a UTF-16 surrogate pair or a multi-byte character lands on that character's start.
/// Invalid UTF-8 counts one code unit per byte.
std::size_t offset_of(std::string_view text, Position p);

/// The LSP position of byte `offset` (clamped to the text).
Position position_of(std::string_view text, std::size_t offset);

/// The LSP position of a diagnostic's 1-based line and 1-based byte column.
Position position_of_column(std::string_view text, int line, int column);

/// Replaces `range` of `text` by `replacement` (an incremental didChange); a range whose end
/// is before its start is taken as empty at its start.
void apply_change(std::string& text, const Range& range, std::string_view replacement);

}  // namespace weave::lsp
