// `weave fmt` as a library: one canonical layout for a .weave file, comments kept where they were.
#pragma once

#include <string>

#include "weave/diag/diagnostics.hpp"
#include "weave/lang/ast.hpp"

namespace weave::lang {

/// Lines of code are kept within this many columns where a break is allowed (inside
/// `(...)` and `[...]`); trailing comments may run past it.
inline constexpr int kFormatWidth = 100;

/// The file laid out in the style of docs/language.md ("Style"): two-space indents, one
/// statement per line, single spaces around `=` and `by`, `2 mm`, calls and lists on one
/// line when they fit and one element a line when not, trailing comments aligned within a
/// run of lines, one blank line around every block. Every comment is kept, on its own line
/// or at the end of its line as written (a comment after a `,` that begins a line is then
/// alone on its line: the comma moves up). The result parses to the same syntax tree (checked:
/// a difference is an InternalError) and formatting it again gives it back unchanged.
/// Throws diag::UserError with the parser's located diagnostics when the file has a
/// syntax error; the file's text is never touched.
std::string format_recipe(const diag::SourcePtr& src);

/// The syntax tree as indented text with every position left out: what formatting keeps
/// (the formatter's own check, and the tests' for files that do not compile on their own).
std::string syntax_tree_text(const ast::File& file);

}  // namespace weave::lang
